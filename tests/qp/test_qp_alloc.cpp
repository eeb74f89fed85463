// tests/qp — zero heap allocations inside solve(): malloc / calloc / realloc and every
// operator new are interposed in this test binary and counted while a solve runs.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "qp/qp_shapes.hpp"
#include "qp_test_util.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocs{0};
void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1);
}
}  // namespace

extern "C" void* malloc(size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(size_t n) {
  note();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  note();
  return __libc_malloc(n ? n : 1);
}
void* operator new[](size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }

namespace wbc::qp::test {
namespace {

struct Counting {
  Counting() {
    g_allocs = 0;
    g_counting = true;
  }
  ~Counting() { g_counting = false; }
};

TEST(QpAlloc, InterposerSeesAllocations) {
  // Guards the test itself: if the interposer were not active, the test below could not fail.
  long seen;
  {
    Counting c;
    int* volatile p = new int(3);
    void* volatile q = std::malloc(16);
    seen = g_allocs.load();
    delete p;
    std::free(q);
  }
  EXPECT_GE(seen, 2);
}

TEST(QpAlloc, SolveNeverAllocates) {
  const auto trot = s1Sequence(true, 300, 2);
  static std::vector<S1Problem> problems;  // built before counting starts
  problems.resize(trot.size());
  for (size_t k = 0; k < trot.size(); ++k) ASSERT_TRUE(io::toProblem(trot[k], problems[k]));
  static S1Problem bad;
  bad = problems[0];
  bad.f(3) = std::numeric_limits<double>::quiet_NaN();
  static S1Problem infeasible;
  infeasible = problems[0];
  infeasible.ub.head<18>().setConstant(0.1);
  infeasible.lb.head<18>().setConstant(-0.1);
  for (int leg = 0; leg < 4; ++leg) infeasible.ub(18 + 3 * leg + 2) = 30;
  static S1Workspace ws;
  static S1Result res;
  Settings warm, cold, reuse;
  cold.warm_start = false;
  reuse.reuse_factorization = true;
  long allocs;
  int optimal = 0;
  {
    Counting c;
    for (const auto& p : problems) optimal += solve(p, warm, ws, res) == Status::kOptimal;
    for (const auto& p : problems) optimal += solve(p, cold, ws, res) == Status::kOptimal;
    optimal += solve(problems[5], reuse, ws, res) == Status::kOptimal;
    solve(bad, warm, ws, res);
    solve(infeasible, warm, ws, res);
    allocs = g_allocs.load();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(optimal, 2 * static_cast<int>(problems.size()) + 1);
  EXPECT_EQ(solve(bad, warm, ws, res), Status::kInvalidInput);
  EXPECT_EQ(solve(infeasible, warm, ws, res), Status::kInfeasible);
}

}  // namespace
}  // namespace wbc::qp::test
