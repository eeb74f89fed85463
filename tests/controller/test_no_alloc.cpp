// tests/controller — issue 5, item 5: the controller runs >= 10^4 ticks in the
// simulator with zero heap allocations inside Controller::tick.
//
// This binary links tests/common/alloc_guard, which replaces the C allocator
// (malloc, calloc, realloc, free, aligned_alloc, posix_memalign, memalign,
// valloc) and every replaceable operator new/delete. Each call is counted while
// the guard counts; the test counts only around ctrl.tick(...) (the simulator, the logs and gtest
// allocate freely outside). The world, HAL and controller are driven by hand
// (tests/controller/sim_rig.hpp), not through runSim, so nothing but the tick
// runs while armed. A sanity test proves the interposer sees allocations made
// from this file, from the static firmware libraries' kind of code (Eigen,
// std containers) and from shared libraries (libstdc++, libc).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "sim_rig.hpp"

// ---- the tests -------------------------------------------------------------------------------

namespace wbc::test {
namespace {

void* volatile g_sink = nullptr;  // keeps allocations observable (no elision)

struct alignas(64) Overaligned {
  double v[8];
};

/// The counter is off when disarmed, counts each kind of allocation while armed, and
/// sees allocations made inside shared libraries (libstdc++, libc) too.
TEST(NoAllocInterposer, CountsOnlyWhileArmed) {
  resetAllocCounts();
  {
    std::vector<double> v(100, 1.0);  // not counting: not counted
    g_sink = v.data();
  }
  EXPECT_EQ(allocations(), 0);
  EXPECT_EQ(frees(), 0);

  auto armedCount = [](auto&& fn) {
    long a = 0, f = 0;
    {
      CountAllocations counting;
      fn();
      a = allocations();
      f = frees();
    }
    return std::pair<long, long>(a, f);
  };
  const auto [a_malloc, f_malloc] = armedCount([] {
    void* p = std::malloc(32);
    g_sink = p;
    std::free(p);
  });
  EXPECT_EQ(a_malloc, 1);
  EXPECT_EQ(f_malloc, 1);
  EXPECT_GE(armedCount([] {
              void* p = std::calloc(4, 8);
              p = std::realloc(p, 4096);
              g_sink = p;
              std::free(p);
            }).first,
            2);
  EXPECT_GE(armedCount([] {
              int* p = new int[7];
              g_sink = p;
              delete[] p;
            }).first,
            1);
  EXPECT_GE(armedCount([] {
              auto* p = new Overaligned();
              g_sink = p;
              delete p;
            }).first,
            1);
  EXPECT_GE(armedCount([] {
              std::vector<double> v;
              for (int i = 0; i < 100; ++i) v.push_back(i);
              g_sink = v.data();
            }).first,
            1);
  EXPECT_GE(armedCount([] {
              std::string s(200, 'x');  // libstdc++'s _M_create (shared library)
              s += s;
              g_sink = s.data();
            }).first,
            1);
  EXPECT_GE(armedCount([] {
              Eigen::MatrixXd m = Eigen::MatrixXd::Identity(20, 20);
              g_sink = m.data();
            }).first,
            1);
  EXPECT_GE(armedCount([] {
              char* p = ::strdup("allocated inside libc");
              g_sink = p;
              std::free(p);
            }).first,
            1);
  const auto [a_none, f_none] = armedCount([] {
    Eigen::Matrix<double, 12, 12> m = Eigen::Matrix<double, 12, 12>::Identity();
    g_sink = m.data();
  });
  EXPECT_EQ(a_none, 0) << "fixed-size Eigen must not count";
  EXPECT_EQ(f_none, 0);
}

class NoAlloc : public ::testing::TestWithParam<const char*> {};

/// 12 000 controller ticks in closed loop: stand up, trot 7 s (omnidirectional command),
/// stand, stand down, damping. Zero allocations and frees inside Controller::tick, and
/// every mode (stand up, active trot, stand down, damping) was exercised.
TEST_P(NoAlloc, TwelveThousandTicksWithoutHeap) {
  sim::WorldConfig wc;
  std::string error;
  ASSERT_TRUE(nominalWorldConfig(GetParam(), wc, error)) << error;
  SimRig rig;
  ASSERT_TRUE(rig.init(wc, error)) << error;
  sim::Scenario sc = trotScenario(2.0, 0.2, 0.1, 0.2);
  sim::CommandEvent stand = sc.events.back();
  stand.t = 9.0;
  stand.cmd = OperatorCommand{};
  sc.events.push_back(stand);
  sim::CommandEvent down = stand;
  down.t = 10.0;
  down.cmd.mode = ModeRequest::kStandDown;
  sc.events.push_back(down);

  constexpr long kTicks = 12000;
  long allocs = 0, frees_total = 0, first_bad = -1;
  std::array<long, 5> ticks_in_mode{};
  long trot_ticks = 0;
  for (long k = 0; k < kTicks; ++k) {
    rig.prepare(sc);
    long a = 0, f = 0;
    {
      CountAllocations counting;
      rig.tick();
      a = allocations();
      f = frees();
    }
    if ((a != 0 || f != 0) && first_bad < 0) first_bad = k;
    allocs += a;
    frees_total += f;
    const Mode m = rig.controller().mode();
    ++ticks_in_mode.at(static_cast<std::size_t>(m));
    if (m == Mode::kActive && rig.controller().telemetry().gait == Gait::kTrot) ++trot_ticks;
    rig.advance();
  }
  EXPECT_EQ(allocs, 0) << "first at tick " << first_bad;
  EXPECT_EQ(frees_total, 0) << "first at tick " << first_bad;
  EXPECT_GT(ticks_in_mode[static_cast<std::size_t>(Mode::kStandUp)], 1000);
  EXPECT_GT(trot_ticks, 6000) << "the trot was not exercised";
  EXPECT_GT(ticks_in_mode[static_cast<std::size_t>(Mode::kStandDown)], 1000);
  EXPECT_GT(ticks_in_mode[static_cast<std::size_t>(Mode::kDamping)], 0);
  std::printf(
      "[ %s ] %ld ticks: standup %ld, active %ld (trot %ld), standdown %ld, damping %ld; "
      "allocations %ld, frees %ld in tick\n",
      GetParam(), kTicks, ticks_in_mode[1], ticks_in_mode[2], trot_ticks, ticks_in_mode[3],
      ticks_in_mode[4], allocs, frees_total);
}

INSTANTIATE_TEST_SUITE_P(Robots, NoAlloc, ::testing::Values("hyq", "anymal"),
                         [](const ::testing::TestParamInfo<const char*>& tp) {
                           return std::string(tp.param);
                         });

}  // namespace
}  // namespace wbc::test
