// tests/timing — firmware/app/rt (wbc_rt): every step returns a named result with
// errno and a reason; the periodic clock sleeps to absolute deadlines on a fixed
// grid and skips (counts) the deadlines an overrun let pass. No timing is asserted
// beyond "not before the deadline" and the grid arithmetic.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "app/rt/rt.hpp"

namespace wbc::rt {
namespace {

void busyFor(std::int64_t ns) {
  const std::int64_t t0 = monotonicNs();
  while (monotonicNs() - t0 < ns) {
  }
}

TEST(Rt, PeriodicClockRejectsNonPositivePeriod) {
  PeriodicClock c;
  RtResult r;
  EXPECT_FALSE(c.start(0, &r));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.err, EINVAL);
  EXPECT_STREQ(r.what, "periodic");
  EXPECT_NE(std::string(r.reason).find("must be > 0"), std::string::npos) << r.reason;
}

TEST(Rt, PeriodicClockWakesOnTheGridNeverEarly) {
  PeriodicClock c;
  constexpr std::int64_t kPeriod = 1000000;  // 1 ms
  const std::int64_t t0 = monotonicNs();
  ASSERT_TRUE(c.start(kPeriod));
  std::int64_t prev = 0;
  for (int k = 0; k < 50; ++k) {
    const PeriodicClock::Wake w = c.wait();
    const std::int64_t woke = monotonicNs();
    ASSERT_EQ(w.err, 0);
    EXPECT_GE(woke, w.deadline_ns);  // TIMER_ABSTIME never returns early
    EXPECT_GE(w.latency_ns, 0);
    if (k == 0) {
      EXPECT_GE(w.deadline_ns, t0 + kPeriod);
    } else if (w.missed == 0) {
      EXPECT_EQ(w.deadline_ns - prev, kPeriod);  // absolute grid: no drift
    } else {
      EXPECT_EQ(w.deadline_ns - prev, kPeriod * (1 + w.missed));
    }
    prev = w.deadline_ns;
  }
}

TEST(Rt, OverrunSkipsThePassedDeadlines) {
  PeriodicClock c;
  constexpr std::int64_t kPeriod = 2000000;  // 2 ms
  ASSERT_TRUE(c.start(kPeriod));
  const PeriodicClock::Wake w0 = c.wait();
  ASSERT_EQ(w0.err, 0);
  // The "tick" overruns by 5.5 periods (measured from the deadline): deadlines
  // d0 + 1P .. d0 + 5P pass; the next wait goes to d0 + 6P (or later if preempted).
  busyFor(w0.deadline_ns + 11 * kPeriod / 2 - monotonicNs());
  const PeriodicClock::Wake w1 = c.wait();
  ASSERT_EQ(w1.err, 0);
  EXPECT_GE(w1.missed, 5u);
  EXPECT_EQ(w1.deadline_ns, w0.deadline_ns + kPeriod * (1 + w1.missed));
  EXPECT_GE(c.missedTotal(), 5u);
}

TEST(Rt, FifoPriorityOutOfRangeIsNamed) {
  const RtResult r = setFifoPriority(1000);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.err, EINVAL);
  EXPECT_STREQ(r.what, "sched_fifo");
  EXPECT_NE(std::string(r.reason).find("1000"), std::string::npos) << r.reason;
}

TEST(Rt, FifoPriorityEitherAppliesOrSaysWhy) {
  const RtResult r = setFifoPriority(10);
  int prio = -1;
  const std::string policy = currentPolicyName(&prio);
  if (r.ok) {
    EXPECT_EQ(policy, "SCHED_FIFO");
    EXPECT_EQ(prio, 10);
    sched_param sp{};  // back to normal for the other tests
    EXPECT_EQ(pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp), 0);
  } else {
    EXPECT_NE(r.err, 0);
    EXPECT_NE(std::string(r.reason).find("pthread_setschedparam"), std::string::npos) << r.reason;
    EXPECT_EQ(policy, "SCHED_OTHER");
  }
}

TEST(Rt, AffinityPinsOrRejectsByName) {
  const RtResult bad = pinToCpu(-1);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.err, EINVAL);
  EXPECT_STREQ(bad.what, "affinity");
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof before, &before), 0);
  int cpu = -1;
  for (int i = 0; i < CPU_SETSIZE && cpu < 0; ++i)
    if (CPU_ISSET(i, &before)) cpu = i;
  ASSERT_GE(cpu, 0);
  const RtResult r = pinToCpu(cpu);
  ASSERT_TRUE(r.ok) << r.reason;
  cpu_set_t now;
  ASSERT_EQ(sched_getaffinity(0, sizeof now, &now), 0);
  EXPECT_EQ(CPU_COUNT(&now), 1);
  EXPECT_TRUE(CPU_ISSET(cpu, &now));
  EXPECT_EQ(sched_setaffinity(0, sizeof before, &before), 0);
  EXPECT_GE(onlineCpus(), 1);
}

TEST(Rt, LockMemoryEitherLocksOrSaysWhy) {
  const RtResult r = lockMemory();
  EXPECT_STREQ(r.what, "mlockall");
  if (r.ok) {
    prefaultStack(64 * 1024);
    EXPECT_EQ(munlockall(), 0);
  } else {
    EXPECT_NE(r.err, 0);
    EXPECT_NE(std::string(r.reason).find("mlockall"), std::string::npos) << r.reason;
  }
}

}  // namespace
}  // namespace wbc::rt
