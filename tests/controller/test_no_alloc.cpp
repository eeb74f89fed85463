// tests/controller — issue 5, item 5: the controller runs >= 10^4 ticks in the
// simulator with zero heap allocations inside Controller::tick.
//
// This binary replaces the C allocator (malloc, calloc, realloc, free,
// aligned_alloc, posix_memalign, memalign, valloc) and every replaceable
// operator new/delete. Each call is counted while `g_armed` is set; the test
// arms it only around ctrl.tick(...) (the simulator, the logs and gtest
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

#include "sim_rig.hpp"

// ---- the interposer ------------------------------------------------------------------------

extern "C" {
// glibc's own allocator entry points (exported by libc.so.6 for exactly this use).
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t m);
void* __libc_realloc(void* p, std::size_t n);
void __libc_free(void* p);
void* __libc_memalign(std::size_t align, std::size_t n);
}

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocs{0};  ///< malloc-family + operator new calls while armed
std::atomic<long> g_frees{0};   ///< free + operator delete calls (non-null) while armed

inline void countAlloc() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
}
inline void countFree(const void* p) {
  if (p != nullptr && g_armed.load(std::memory_order_relaxed))
    g_frees.fetch_add(1, std::memory_order_relaxed);
}

struct Armed {  // RAII arm/disarm
  Armed() { g_armed.store(true); }
  ~Armed() { g_armed.store(false); }
  Armed(const Armed&) = delete;
  Armed& operator=(const Armed&) = delete;
};
}  // namespace

extern "C" {
void* malloc(std::size_t n) noexcept {
  countAlloc();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) noexcept {
  countAlloc();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) noexcept {
  countAlloc();
  return __libc_realloc(p, n);
}
void free(void* p) noexcept {
  countFree(p);
  __libc_free(p);
}
void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  countAlloc();
  return __libc_memalign(align, n);
}
void* memalign(std::size_t align, std::size_t n) noexcept {
  countAlloc();
  return __libc_memalign(align, n);
}
void* valloc(std::size_t n) noexcept {
  countAlloc();
  return __libc_memalign(4096, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) noexcept {
  countAlloc();
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(align, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace {
void* newImpl(std::size_t n) {
  countAlloc();
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* newAligned(std::size_t n, std::align_val_t a) {
  countAlloc();
  const auto al = std::max(static_cast<std::size_t>(a), sizeof(void*));
  void* p = __libc_memalign(al, n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void deleteImpl(void* p) {
  countFree(p);
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t n) { return newImpl(n); }
void* operator new[](std::size_t n) { return newImpl(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  countAlloc();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  countAlloc();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) { return newAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return newAligned(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  countAlloc();
  return __libc_memalign(std::max(static_cast<std::size_t>(a), sizeof(void*)), n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  countAlloc();
  return __libc_memalign(std::max(static_cast<std::size_t>(a), sizeof(void*)), n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { deleteImpl(p); }
void operator delete[](void* p) noexcept { deleteImpl(p); }
void operator delete(void* p, std::size_t) noexcept { deleteImpl(p); }
void operator delete[](void* p, std::size_t) noexcept { deleteImpl(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { deleteImpl(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { deleteImpl(p); }
void operator delete(void* p, std::align_val_t) noexcept { deleteImpl(p); }
void operator delete[](void* p, std::align_val_t) noexcept { deleteImpl(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { deleteImpl(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { deleteImpl(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { deleteImpl(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { deleteImpl(p); }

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
  g_allocs = 0;
  g_frees = 0;
  {
    std::vector<double> v(100, 1.0);  // disarmed: not counted
    g_sink = v.data();
  }
  EXPECT_EQ(g_allocs.load(), 0);
  EXPECT_EQ(g_frees.load(), 0);

  auto armedCount = [](auto&& fn) {
    g_allocs = 0;
    g_frees = 0;
    {
      Armed a;
      fn();
    }
    return std::pair<long, long>(g_allocs.load(), g_frees.load());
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
  long allocs = 0, frees = 0, first_bad = -1;
  std::array<long, 5> ticks_in_mode{};
  long trot_ticks = 0;
  for (long k = 0; k < kTicks; ++k) {
    rig.prepare(sc);
    g_allocs = 0;
    g_frees = 0;
    {
      Armed armed;
      rig.tick();
    }
    const long a = g_allocs.load(), f = g_frees.load();
    if ((a != 0 || f != 0) && first_bad < 0) first_bad = k;
    allocs += a;
    frees += f;
    const Mode m = rig.controller().mode();
    ++ticks_in_mode.at(static_cast<std::size_t>(m));
    if (m == Mode::kActive && rig.controller().telemetry().gait == Gait::kTrot) ++trot_ticks;
    rig.advance();
  }
  EXPECT_EQ(allocs, 0) << "first at tick " << first_bad;
  EXPECT_EQ(frees, 0) << "first at tick " << first_bad;
  EXPECT_GT(ticks_in_mode[static_cast<std::size_t>(Mode::kStandUp)], 1000);
  EXPECT_GT(trot_ticks, 6000) << "the trot was not exercised";
  EXPECT_GT(ticks_in_mode[static_cast<std::size_t>(Mode::kStandDown)], 1000);
  EXPECT_GT(ticks_in_mode[static_cast<std::size_t>(Mode::kDamping)], 0);
  std::printf(
      "[ %s ] %ld ticks: standup %ld, active %ld (trot %ld), standdown %ld, damping %ld; "
      "allocations %ld, frees %ld in tick\n",
      GetParam(), kTicks, ticks_in_mode[1], ticks_in_mode[2], trot_ticks, ticks_in_mode[3],
      ticks_in_mode[4], allocs, frees);
}

INSTANTIATE_TEST_SUITE_P(Robots, NoAlloc, ::testing::Values("hyq", "anymal"),
                         [](const ::testing::TestParamInfo<const char*>& tp) {
                           return std::string(tp.param);
                         });

}  // namespace
}  // namespace wbc::test
