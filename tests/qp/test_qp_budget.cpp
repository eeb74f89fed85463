// tests/qp — the per-solve GI step budget (Settings::step_budget, issue 7): a named status
// distinct from the hard iteration limit, the GI iterate it returns, and the continuation
// across solves (the next solve's hot start resumes from the working set reached), judged
// by the independent KKT check (qp_test_util) and against an unbounded cold solve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

constexpr int kN = 30, kE = 6, kI = 16;
using Ws = Workspace<kN, kE, kI>;

/// Max |A_eq x - b_eq| relative to max(1, |b|, sum |a_j x_j|), computed here from the data.
double equalityViolation(const io::DenseQp& qp, const Eigen::VectorXd& x) {
  double worst = 0;
  for (int i = 0; i < qp.n_eq; ++i) {
    double ax = 0, s = std::fabs(qp.b_eq[i]);
    for (int j = 0; j < qp.n; ++j) {
      ax += qp.A_eq[i * qp.n + j] * x(j);
      s += std::fabs(qp.A_eq[i * qp.n + j] * x(j));
    }
    worst = std::max(worst, std::fabs(ax - qp.b_eq[i]) / std::max(1.0, s));
  }
  return worst;
}

/// Random 30x6x16 QPs whose optimum has many active rows and bounds (large f).
io::DenseQp heavyQp(std::mt19937_64& rng) {
  io::DenseQp qp = randomQp(rng, {kN, kE, kI, 0.9, 0.1, 0.2, 3.0});
  for (double& v : qp.f) v *= 50.0;
  return qp;
}

Settings budget(int steps) {
  Settings s;
  s.step_budget = steps;
  return s;
}

TEST(QpBudget, BudgetReachedIsNamedAndDistinctFromTheIterationLimit) {
  std::mt19937_64 rng(21);
  int cases = 0;
  for (int k = 0; k < 200 && cases < 30; ++k) {
    const io::DenseQp qp = heavyQp(rng);
    Ws cold;
    const auto full = solveDense<kN, kE, kI>(qp, cold);
    ASSERT_EQ(full.res.status, Status::kOptimal) << k << " " << full.res.message;
    if (full.res.iterations < 16) continue;
    ++cases;
    Ws ws;
    const auto cut = solveDense<kN, kE, kI>(qp, ws, budget(10));
    EXPECT_EQ(cut.res.status, Status::kBudgetReached) << k;
    EXPECT_STREQ(statusName(cut.res.status), "budget_reached");
    EXPECT_LT(cut.res.iterations, full.res.iterations) << k;
    // The GI iterate: every equality holds (they enter first), x is finite.
    EXPECT_LE(equalityViolation(qp, cut.res.x.head(qp.n)), 1e-9) << k;
    EXPECT_TRUE(cut.res.x.allFinite());
    // ... and it is not a solution: some inequality or bound is violated.
    EXPECT_GT(cut.kkt.primal, 1e-9) << k;
    // The hard limit stays a failure, and wins when it comes first.
    Ws ws2;
    Settings hard = budget(10);
    hard.max_iterations = 5;
    const auto lim = solveDense<kN, kE, kI>(qp, ws2, hard);
    EXPECT_EQ(lim.res.status, Status::kIterationLimit) << k;
  }
  EXPECT_GE(cases, 20);  // enough QPs really need more than the budget
}

TEST(QpBudget, ZeroBudgetIsUnbounded) {
  std::mt19937_64 rng(22);
  for (int k = 0; k < 50; ++k) {
    const io::DenseQp qp = heavyQp(rng);
    Ws a, b;
    const auto x = solveDense<kN, kE, kI>(qp, a);
    const auto y = solveDense<kN, kE, kI>(qp, b, budget(0));
    ASSERT_EQ(x.res.status, Status::kOptimal);
    ASSERT_EQ(y.res.status, Status::kOptimal);
    EXPECT_EQ(x.res.iterations, y.res.iterations);
    EXPECT_EQ(std::memcmp(x.res.x.data(), y.res.x.data(), sizeof(double) * kN), 0);
  }
}

TEST(QpBudget, ContinuationAcrossSolvesReachesTheUnboundedOptimum) {
  // The same QP solved again and again on one workspace with a small budget: each solve
  // continues from the working set the previous one reached, so it must end optimal, at
  // the optimum of an unbounded cold solve, passing the independent KKT check.
  std::mt19937_64 rng(23);
  int multi = 0, three_or_more = 0;
  for (int k = 0; k < 300; ++k) {
    const io::DenseQp qp = heavyQp(rng);
    Ws cold;
    Settings cold_st;
    cold_st.warm_start = false;
    const auto ref = solveDense<kN, kE, kI>(qp, cold, cold_st);
    ASSERT_EQ(ref.res.status, Status::kOptimal) << k;
    Ws ws;
    int solves = 0;
    Solved<kN, kE, kI> s;
    for (; solves < 40; ++solves) {
      s = solveDense<kN, kE, kI>(qp, ws, budget(10));
      if (s.res.status != Status::kBudgetReached) break;
      EXPECT_LE(equalityViolation(qp, s.res.x.head(qp.n)), 1e-9) << k;
    }
    ASSERT_EQ(s.res.status, Status::kOptimal) << k << " after " << solves << " solves";
    EXPECT_NEAR(s.res.objective, ref.res.objective,
                1e-9 * std::max(1.0, std::fabs(ref.res.objective)))
        << k;
    EXPECT_LE(s.kkt.worst(), 1e-8) << k;
    multi += solves >= 1;
    three_or_more += solves >= 2;
  }
  EXPECT_GT(multi, 30);  // the budget really cut many of them
  EXPECT_GT(three_or_more, 5);
}

}  // namespace
}  // namespace wbc::qp::test
