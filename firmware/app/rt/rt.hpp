// firmware/app/rt — real-time set-up of a Linux control process: memory locking,
// SCHED_FIFO priority, CPU affinity, and a periodic loop on absolute deadlines.
//
// Room: start-up code of the deployment binary (wbc-firmware) and of wbc-timing;
// PeriodicClock::wait() is on the loop path, so the whole library is built like
// the firmware core (no heap, no exceptions, no RTTI, no std::string): every call
// returns an RtResult carrying the failing system call, errno and a printable
// reason in fixed storage. Linux only (POSIX + sched.h / sys/mman.h). Never
// touches the controller.
//
// Why each step (a 1 kHz loop, deadline 1 ms):
//  - mlockall(MCL_CURRENT | MCL_FUTURE) + prefaultStack(): no page fault (tens of
//    us to ms) on the tick path once running.
//  - SCHED_FIFO: the loop preempts every SCHED_OTHER task; needs CAP_SYS_NICE or
//    an RLIMIT_RTPRIO (EPERM otherwise).
//  - affinity: one core, no migration (cache stays warm); ideally an isolcpus core.
//  - clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME): deadlines do not drift with
//    the loop's own run time (a relative sleep would add it every period).
#pragma once

#include <cstdint>

namespace wbc::rt {

/// Outcome of one real-time set-up step. `reason` is always a NUL-terminated text
/// ("ok", or "<call>: <strerror> (errno N)" plus a hint, e.g. how to get EPERM away).
struct RtResult {
  bool ok = false;
  int err = 0;              ///< errno of the failing call (0 if ok or not a syscall failure)
  const char* what = "";    ///< step name: "mlockall", "sched_fifo", "affinity", "periodic"
  char reason[160] = "ok";  ///< printable reason [-]
};

/// Locks all current and future pages (mlockall(MCL_CURRENT | MCL_FUTURE)).
RtResult lockMemory();

/// Touches `bytes` of stack below the caller's frame so those pages are resident
/// (after lockMemory() they stay so). Capped at 256 KiB (typical: 64 KiB, well above the tick's
/// use).
void prefaultStack(std::uint32_t bytes);

/// SCHED_FIFO at `priority` (1..99) for the calling thread (pthread_setschedparam).
RtResult setFifoPriority(int priority);

/// Restricts the calling thread to CPU `cpu` (pthread_setaffinity_np).
RtResult pinToCpu(int cpu);

/// Number of online CPUs (sysconf(_SC_NPROCESSORS_ONLN)), >= 1.
int onlineCpus();

/// The calling thread's policy as text ("SCHED_FIFO", "SCHED_OTHER", ...) and priority.
const char* currentPolicyName(int* priority);

/// CLOCK_MONOTONIC now [ns].
std::int64_t monotonicNs();

/// Periodic loop on absolute CLOCK_MONOTONIC deadlines.
///
///   PeriodicClock clk;  clk.start(1000000);         // 1 kHz
///   for (;;) { PeriodicClock::Wake w = clk.wait();  // sleeps to the next deadline
///              tick(); }
///
/// A deadline already in the past when wait() is called (the loop overran) is not
/// slept for; the deadlines that passed meanwhile are skipped (counted in `missed`),
/// so a late tick is followed by one on the original grid, not by a burst.
class PeriodicClock {
 public:
  struct Wake {
    std::int64_t deadline_ns = 0;  ///< the absolute deadline slept to [ns, CLOCK_MONOTONIC]
    std::int64_t latency_ns = 0;   ///< wake-up time minus deadline [ns] (>= 0 but for clock noise)
    std::uint32_t missed = 0;      ///< deadlines skipped before this one (overrun) [-]
    int err = 0;                   ///< errno of clock_nanosleep if it failed (then latency = 0)
  };

  /// First deadline one period from now. false (result in `*r`) if period_ns <= 0.
  bool start(std::int64_t period_ns, RtResult* r = nullptr);
  /// Sleeps (clock_nanosleep TIMER_ABSTIME, EINTR retried) to the next deadline.
  Wake wait();
  std::int64_t period() const { return period_ns_; }
  std::uint64_t missedTotal() const { return missed_total_; }

 private:
  std::int64_t period_ns_ = 0;
  std::int64_t next_ns_ = 0;
  std::uint64_t missed_total_ = 0;
};

}  // namespace wbc::rt
