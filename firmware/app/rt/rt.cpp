// firmware/app/rt — see rt.hpp. Linux system calls only; no heap, no exceptions.
#include "app/rt/rt.hpp"

#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace wbc::rt {

namespace {

constexpr std::int64_t kNsPerS = 1000000000;

/// Fills r as a failure of `call` with errno `e`, plus a hint for the usual cause.
void fail(RtResult& r, const char* what, const char* call, int e, const char* hint) {
  r.ok = false;
  r.err = e;
  r.what = what;
  char buf[96];
  const char* msg = strerror_r(e, buf, sizeof buf);  // GNU variant: returns the text
  std::snprintf(r.reason, sizeof r.reason, "%s: %s (errno %d)%s%s", call, msg, e,
                hint[0] != '\0' ? "; " : "", hint);
}

RtResult okResult(const char* what) {
  RtResult r;
  r.ok = true;
  r.what = what;
  return r;
}

timespec toTimespec(std::int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / kNsPerS);
  t.tv_nsec = static_cast<long>(ns % kNsPerS);
  return t;
}

}  // namespace

RtResult lockMemory() {
  RtResult r = okResult("mlockall");
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int e = errno;
    fail(r, "mlockall", "mlockall(MCL_CURRENT|MCL_FUTURE)", e,
         e == ENOMEM || e == EPERM ? "needs CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK (ulimit -l)"
                                   : "");
  }
  return r;
}

void prefaultStack(std::uint32_t bytes) {
  // A VLA would be non-standard; a fixed 256 KiB cap keeps the frame bounded.
  constexpr std::uint32_t kMax = 256u * 1024u;
  unsigned char buf[kMax];
  volatile unsigned char* touch = buf;  // volatile stores: not optimised away
  const std::uint32_t n = bytes < kMax ? bytes : kMax;
  const long page = sysconf(_SC_PAGESIZE) > 0 ? sysconf(_SC_PAGESIZE) : 4096;
  for (std::uint32_t i = 0; i < n; i += static_cast<std::uint32_t>(page)) touch[i] = 0;
  if (n > 0) touch[n - 1] = 0;
}

RtResult setFifoPriority(int priority) {
  RtResult r = okResult("sched_fifo");
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    r.ok = false;
    r.err = EINVAL;
    std::snprintf(r.reason, sizeof r.reason, "SCHED_FIFO priority %d outside [%d, %d]", priority,
                  lo, hi);
    return r;
  }
  sched_param sp{};
  sp.sched_priority = priority;
  const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);  // returns the errno
  if (e != 0)
    fail(r, "sched_fifo", "pthread_setschedparam(SCHED_FIFO)", e,
         e == EPERM ? "needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO >= the priority (ulimit -r)"
                    : "");
  return r;
}

RtResult pinToCpu(int cpu) {
  RtResult r = okResult("affinity");
  if (cpu < 0 || cpu >= CPU_SETSIZE) {
    r.ok = false;
    r.err = EINVAL;
    std::snprintf(r.reason, sizeof r.reason, "CPU %d outside [0, %d)", cpu, CPU_SETSIZE);
    return r;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  if (e != 0)
    fail(r, "affinity", "pthread_setaffinity_np", e,
         e == EINVAL ? "CPU not online or not in this process's cpuset" : "");
  return r;
}

int onlineCpus() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n >= 1 ? static_cast<int>(n) : 1;
}

const char* currentPolicyName(int* priority) {
  int policy = 0;
  sched_param sp{};
  if (pthread_getschedparam(pthread_self(), &policy, &sp) != 0) return "unknown";
  if (priority != nullptr) *priority = sp.sched_priority;
  switch (policy) {
    case SCHED_FIFO:
      return "SCHED_FIFO";
    case SCHED_RR:
      return "SCHED_RR";
    case SCHED_OTHER:
      return "SCHED_OTHER";
#ifdef SCHED_BATCH
    case SCHED_BATCH:
      return "SCHED_BATCH";
#endif
#ifdef SCHED_IDLE
    case SCHED_IDLE:
      return "SCHED_IDLE";
#endif
    default:
      return "unknown";
  }
}

std::int64_t monotonicNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec;
}

bool PeriodicClock::start(std::int64_t period_ns, RtResult* r) {
  if (period_ns <= 0) {
    if (r != nullptr) {
      r->ok = false;
      r->err = EINVAL;
      r->what = "periodic";
      std::snprintf(r->reason, sizeof r->reason, "period %lld ns must be > 0",
                    static_cast<long long>(period_ns));
    }
    return false;
  }
  period_ns_ = period_ns;
  next_ns_ = monotonicNs() + period_ns;
  missed_total_ = 0;
  if (r != nullptr) *r = okResult("periodic");
  return true;
}

PeriodicClock::Wake PeriodicClock::wait() {
  Wake w;
  std::int64_t now = monotonicNs();
  if (now > next_ns_) {  // overran: skip to the first deadline still ahead (no burst)
    const std::int64_t passed = (now - next_ns_) / period_ns_ + 1;
    w.missed = static_cast<std::uint32_t>(passed);
    next_ns_ += passed * period_ns_;
  }
  w.deadline_ns = next_ns_;
  const timespec ts = toTimespec(next_ns_);
  int e = 0;
  do {
    e = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);  // returns the errno
  } while (e == EINTR);
  now = monotonicNs();
  if (e != 0)
    w.err = e;
  else
    w.latency_ns = now - next_ns_;
  missed_total_ += w.missed;
  next_ns_ += period_ns_;
  return w;
}

}  // namespace wbc::rt
