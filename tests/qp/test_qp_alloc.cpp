// tests/qp — zero heap allocations inside solve(): the allocator is interposed in this
// test binary (tests/common/alloc_guard) and counted while a solve runs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "alloc_guard.hpp"
#include "qp/qp_shapes.hpp"
#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

using Counting = wbc::test::CountAllocations;

TEST(QpAlloc, InterposerSeesAllocations) {
  // Guards the test itself: if the interposer were not active, the test below could not fail.
  long seen;
  {
    Counting c;
    int* volatile p = new int(3);
    void* volatile q = std::malloc(16);
    seen = wbc::test::allocations();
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
    allocs = wbc::test::allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(optimal, 2 * static_cast<int>(problems.size()) + 1);
  EXPECT_EQ(solve(bad, warm, ws, res), Status::kInvalidInput);
  EXPECT_EQ(solve(infeasible, warm, ws, res), Status::kInfeasible);
}

}  // namespace
}  // namespace wbc::qp::test
