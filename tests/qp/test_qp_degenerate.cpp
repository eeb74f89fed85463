// tests/qp — hand-built degenerate, infeasible and invalid cases, each with the status it
// must return (issue 3, "How it is checked").
#include <gtest/gtest.h>

#include <cmath>

#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

constexpr int kN = 8, kE = 6, kI = 6;
using Ws = Workspace<kN, kE, kI>;

Status statusOf(const io::DenseQp& qp, Ws& ws) { return solveDense<kN, kE, kI>(qp, ws).res.status; }

double& H(io::DenseQp& qp, int i, int j) { return qp.H[i * qp.n + j]; }
double& Aeq(io::DenseQp& qp, int r, int j) { return qp.A_eq[r * qp.n + j]; }
double& C(io::DenseQp& qp, int r, int j) { return qp.C[r * qp.n + j]; }

void expectKkt(const Kkt& k, double tol = 1e-8) {
  EXPECT_LE(k.stationarity, tol);
  EXPECT_LE(k.primal, tol);
  EXPECT_LE(k.dual_sign, tol);
  EXPECT_LE(k.complementarity, tol);
}

io::DenseQp baseQp() {
  io::DenseQp qp = emptyQp(4, 0, 0);
  for (int i = 0; i < 4; ++i) qp.f[i] = -1.0 - i;  // unconstrained x* = (1, 2, 3, 4)
  return qp;
}

TEST(QpDegenerate, DuplicateAndScaledEqualitiesAreDropped) {
  io::DenseQp qp = baseQp();
  qp.n_eq = 4;
  qp.A_eq.assign(4 * 4, 0.0);
  qp.b_eq = {1.0, 1.0, -3.0, 2.0};
  Aeq(qp, 0, 0) = 1;
  Aeq(qp, 0, 1) = 1;  // x0 + x1 = 1
  Aeq(qp, 1, 0) = 1;
  Aeq(qp, 1, 1) = 1;  // duplicate
  Aeq(qp, 2, 0) = -3;
  Aeq(qp, 2, 1) = -3;  // scaled copy
  Aeq(qp, 3, 2) = 1;
  Aeq(qp, 3, 0) = 1;
  Aeq(qp, 3, 1) = 1;  // x2 + (x0 + x1) = 2: independent
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  EXPECT_EQ(s.res.n_eq_dropped, 2);
  expectKkt(s.kkt);
  EXPECT_NEAR(s.res.x(0) + s.res.x(1), 1.0, 1e-12);
  EXPECT_NEAR(s.res.x(2), 1.0, 1e-12);
}

TEST(QpDegenerate, LinearCombinationEqualityIsRedundant) {
  io::DenseQp qp = baseQp();
  qp.n_eq = 3;
  qp.A_eq.assign(3 * 4, 0.0);
  Aeq(qp, 0, 0) = 1;
  Aeq(qp, 0, 2) = 2;
  Aeq(qp, 1, 1) = 1;
  Aeq(qp, 1, 3) = -1;
  for (int j = 0; j < 4; ++j) Aeq(qp, 2, j) = 2 * Aeq(qp, 0, j) - 0.5 * Aeq(qp, 1, j);
  qp.b_eq = {0.5, -0.25, 2 * 0.5 - 0.5 * -0.25};
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  EXPECT_EQ(s.res.n_eq_dropped, 1);
  expectKkt(s.kkt);
}

TEST(QpDegenerate, InconsistentEqualitiesAreInfeasible) {
  io::DenseQp qp = baseQp();
  qp.n_eq = 2;
  qp.A_eq.assign(2 * 4, 0.0);
  Aeq(qp, 0, 0) = 1;
  Aeq(qp, 0, 1) = 1;
  Aeq(qp, 1, 0) = 2;
  Aeq(qp, 1, 1) = 2;
  qp.b_eq = {1.0, 2.5};  // 2 (x0 + x1) = 2.5 contradicts x0 + x1 = 1
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  EXPECT_EQ(s.res.status, Status::kInfeasible);
  EXPECT_LE(s.res.iterations, Settings{}.max_iterations);
}

TEST(QpDegenerate, EqualityOnFixedVariablesOnly) {
  io::DenseQp qp = baseQp();
  qp.n_eq = 1;
  qp.A_eq.assign(4, 0.0);
  Aeq(qp, 0, 3) = 2.0;
  qp.lb[3] = qp.ub[3] = 1.5;
  qp.b_eq = {3.0};  // consistent: 2 * 1.5 = 3
  Ws ws;
  auto s = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  EXPECT_EQ(s.res.n_eq_dropped, 1);
  EXPECT_EQ(s.res.x(3), 1.5);
  expectKkt(s.kkt);
  qp.b_eq = {3.1};
  s = solveDense<kN, kE, kI>(qp, ws);
  EXPECT_EQ(s.res.status, Status::kInfeasible);
}

TEST(QpDegenerate, RankDeficientHessianConvexOnlyByRegulariser) {
  // H = J^T J + 1e-6 I with J 2x6 (rank 2): four directions carry only 1e-6 (Table 2).
  io::DenseQp qp = emptyQp(6, 1, 2);
  const double J[2][6] = {{1, 2, 0, -1, 0.5, 0}, {0, 1, 1, 0, -2, 1}};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      H(qp, i, j) = 1e3 * (J[0][i] * J[0][j] + J[1][i] * J[1][j]) + (i == j ? 1e-6 : 0.0);
  for (int i = 0; i < 6; ++i) qp.f[i] = -1e3 * (J[0][i] * 2.0 - J[1][i] * 1.0);
  for (int j = 0; j < 6; ++j) Aeq(qp, 0, j) = 1.0;
  qp.b_eq = {1.0};
  C(qp, 0, 0) = 1;
  C(qp, 0, 3) = -1;
  qp.c_lo[0] = -0.5;
  qp.c_hi[0] = 0.5;
  C(qp, 1, 2) = 1;
  C(qp, 1, 5) = 1;
  qp.c_hi[1] = 0.2;
  for (int j = 0; j < 6; ++j) {
    qp.lb[j] = -100;
    qp.ub[j] = 100;
  }
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  expectKkt(s.kkt);
  const auto ref = solveAlglib(qp, "ipm", 1e-10);
  ASSERT_TRUE(ref.ok);
  // Flat directions (curvature 1e-6) make the objective, not x, the comparable quantity.
  EXPECT_NEAR(s.res.objective, ref.objective, 1e-7 * std::max(1.0, std::fabs(ref.objective)));
}

TEST(QpDegenerate, FixedVariablesSwingFootForcesAtZero) {
  // Like S1 with one foot in swing: its three forces have lb = ub = 0 and its friction
  // rows then have no free variable left.
  io::DenseQp qp = emptyQp(6, 1, 4);
  for (int i = 0; i < 6; ++i) H(qp, i, i) = 1e-6;
  for (int j = 0; j < 6; ++j) Aeq(qp, 0, j) = (j % 3 == 2) ? 1.0 : 0.0;  // sum of f_z = weight
  qp.b_eq = {800.0};
  const double k = std::sqrt(2.0) / 2.0 * 0.8;
  for (int foot = 0; foot < 2; ++foot) {
    C(qp, 2 * foot, 3 * foot) = 1;
    C(qp, 2 * foot, 3 * foot + 2) = -k;
    C(qp, 2 * foot + 1, 3 * foot) = -1;
    C(qp, 2 * foot + 1, 3 * foot + 2) = -k;
    qp.c_hi[2 * foot] = qp.c_hi[2 * foot + 1] = 0;
  }
  qp.f[0] = -1e-3;  // asks for some tangential force on foot 0
  for (int j = 3; j < 6; ++j) qp.lb[j] = qp.ub[j] = 0.0;  // foot 1 in swing
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  expectKkt(s.kkt);
  EXPECT_EQ(s.res.n_free, 3);  // 3 of 6 fixed; the 2 padding variables of kN = 8 are fixed too
  for (int j = 3; j < 6; ++j) EXPECT_EQ(s.res.x(j), 0.0);
  EXPECT_NEAR(s.res.x(2), 800.0, 1e-9 * 800);
}

TEST(QpDegenerate, ActiveConstraintWithZeroMultiplier) {
  // Unconstrained minimiser (1, 2, 3, 4) lies exactly on x0 <= 1, on the row x1 + x2 >= 5
  // and on the bound x3 >= 4: active, zero multipliers.
  io::DenseQp qp = baseQp();
  qp.n_ineq = 2;
  qp.C.assign(2 * 4, 0.0);
  qp.c_lo = {-INFINITY, 5.0};
  qp.c_hi = {1.0, INFINITY};
  C(qp, 0, 0) = 1;
  C(qp, 1, 1) = 1;
  C(qp, 1, 2) = 1;
  qp.lb[3] = 4.0;
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  expectKkt(s.kkt);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.res.x(i), 1.0 + i, 1e-12);
  EXPECT_NEAR(s.res.y_ineq(0), 0.0, 1e-12);
  EXPECT_NEAR(s.res.y_bound(3), 0.0, 1e-12);
}

TEST(QpDegenerate, DegenerateVertexManyActiveRows) {
  // Five rows through the same optimal vertex in 2-D (more active rows than variables).
  io::DenseQp qp = emptyQp(2, 0, 5);
  qp.f = {-10.0, -10.0};
  for (int r = 0; r < 5; ++r) {
    const double a = 0.2 + 0.15 * r;
    C(qp, r, 0) = a;
    C(qp, r, 1) = 1 - a;
    qp.c_hi[r] = 1.0;  // all pass through (1, 1)
  }
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  expectKkt(s.kkt);
  EXPECT_NEAR(s.res.x(0), 1.0, 1e-10);
  EXPECT_NEAR(s.res.x(1), 1.0, 1e-10);
}

TEST(QpInfeasible, RowAgainstBounds) {
  io::DenseQp qp = baseQp();
  qp.n_ineq = 1;
  qp.C = {1, 1, 0, 0};
  qp.c_lo = {3.0};
  qp.c_hi = {INFINITY};
  qp.ub = {1.0, 1.0, INFINITY, INFINITY};
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  EXPECT_EQ(s.res.status, Status::kInfeasible);
  EXPECT_LE(s.res.iterations, Settings{}.max_iterations);
}

TEST(QpInfeasible, EqualityAgainstBound) {
  io::DenseQp qp = baseQp();
  qp.n_eq = 1;
  qp.A_eq = {1, 0, 0, 0};
  qp.b_eq = {5.0};
  qp.ub[0] = 1.0;
  Ws ws;
  EXPECT_EQ(statusOf(qp, ws), Status::kInfeasible);
}

TEST(QpInfeasible, ContradictingTwoSidedRows) {
  io::DenseQp qp = baseQp();
  qp.n_ineq = 3;
  qp.C = {1, 1, 0, 0, /**/ 1, -1, 0, 0, /**/ 0, 1, 0, 0};
  qp.c_lo = {4.0, -1.0, -INFINITY};
  qp.c_hi = {5.0, 1.0, 1.0};  // x0 + x1 >= 4, |x0 - x1| <= 1, x1 <= 1 => x0 <= 2: infeasible
  Ws ws;
  Settings st;
  st.max_iterations = 50;
  const auto s = solveDense<kN, kE, kI>(qp, ws, st);
  EXPECT_EQ(s.res.status, Status::kInfeasible);
  EXPECT_LE(s.res.iterations, 50);
}

TEST(QpInfeasible, ConstantRowOnFixedVariables) {
  io::DenseQp qp = baseQp();
  qp.n_ineq = 1;
  qp.C = {0, 0, 0, 1};
  qp.c_lo = {2.0};
  qp.c_hi = {INFINITY};
  qp.lb[3] = qp.ub[3] = 1.0;
  Ws ws;
  EXPECT_EQ(statusOf(qp, ws), Status::kInfeasible);
}

TEST(QpInvalid, NaNAndInfInData) {
  Ws ws;
  const io::DenseQp good = baseQp();
  for (int which = 0; which < 6; ++which) {
    io::DenseQp qp = good;
    qp.n_eq = 1;
    qp.A_eq = {1, 0, 0, 0};
    qp.b_eq = {1.0};
    qp.n_ineq = 1;
    qp.C = {0, 1, 0, 0};
    qp.c_lo = {-1};
    qp.c_hi = {1};
    switch (which) {
      case 0:
        H(qp, 1, 2) = H(qp, 2, 1) = NAN;
        break;
      case 1:
        qp.f[2] = INFINITY;
        break;
      case 2:
        qp.A_eq[3] = NAN;
        break;
      case 3:
        qp.b_eq[0] = INFINITY;
        break;
      case 4:
        qp.C[1] = NAN;
        break;
      case 5:
        qp.lb[0] = NAN;
        break;
    }
    const auto s = solveDense<kN, kE, kI>(qp, ws);
    EXPECT_EQ(s.res.status, Status::kInvalidInput) << "case " << which;
    EXPECT_STRNE(s.res.message, "");
  }
}

TEST(QpInvalid, InconsistentBoundsAndShapes) {
  Ws ws;
  io::DenseQp qp = baseQp();
  qp.lb[1] = 2.0;
  qp.ub[1] = 1.0;  // lb > ub
  EXPECT_EQ(statusOf(qp, ws), Status::kInvalidInput);
  qp = baseQp();
  qp.n_ineq = 1;
  qp.C = {1, 0, 0, 0};
  qp.c_lo = {1.0};
  qp.c_hi = {0.0};  // c_lo > c_hi
  EXPECT_EQ(statusOf(qp, ws), Status::kInvalidInput);
  qp = baseQp();
  H(qp, 0, 1) = 0.5;  // not symmetric
  EXPECT_EQ(statusOf(qp, ws), Status::kInvalidInput);
  qp = baseQp();
  H(qp, 2, 2) = -1.0;  // not positive definite
  EXPECT_EQ(statusOf(qp, ws), Status::kInvalidInput);
  // Row counts beyond capacity.
  Problem<kN, kE, kI> p;
  Result<kN, kE, kI> r;
  p.n_eq = kE + 1;
  EXPECT_EQ(solve(p, Settings{}, ws, r), Status::kInvalidInput);
  p.n_eq = 0;
  p.n_ineq = -1;
  EXPECT_EQ(solve(p, Settings{}, ws, r), Status::kInvalidInput);
}

TEST(QpDegenerate, NonPositiveDefiniteOnFixedVariablesIsFine) {
  // H is indefinite only in a fixed variable's row/column: the reduced H is PD.
  io::DenseQp qp = baseQp();
  H(qp, 3, 3) = -5.0;
  qp.lb[3] = qp.ub[3] = 0.25;
  Ws ws;
  const auto s = solveDense<kN, kE, kI>(qp, ws);
  EXPECT_EQ(s.res.status, Status::kOptimal) << s.res.message;
  expectKkt(s.kkt);
}

TEST(QpLimits, IterationLimitIsEnforcedAndNotOptimal) {
  std::mt19937_64 rng(5);
  const io::DenseQp qp = randomQp(rng, {8, 2, 6, 1.0, 0.0, 0.0, 2.0});
  Ws ws;
  const auto full = solveDense<kN, kE, kI>(qp, ws);
  ASSERT_EQ(full.res.status, Status::kOptimal);
  ASSERT_GT(full.res.iterations, 3);
  Settings st;
  st.max_iterations = 3;
  resetWorkspace(ws);
  const auto cut = solveDense<kN, kE, kI>(qp, ws, st);
  EXPECT_EQ(cut.res.status, Status::kIterationLimit);
  EXPECT_LE(cut.res.iterations, 3);
}

TEST(QpLimits, UnreachableToleranceIsNumericalFailureNotOptimal) {
  // Never silently wrong: a tolerance below rounding cannot be certified.
  std::mt19937_64 rng(6);
  const io::DenseQp qp = randomQp(rng, {8, 2, 6, 1.0, 0.0, 0.0, 6.0});
  Ws ws;
  Settings st;
  st.primal_tol = 1e-30;
  st.dual_tol = 1e-30;
  const auto s = solveDense<kN, kE, kI>(qp, ws, st);
  EXPECT_EQ(s.res.status, Status::kNumericalFailure);
}

TEST(QpWarmStart, SameSolutionAsColdAlongPerturbedSequence) {
  std::mt19937_64 rng(7);
  io::DenseQp qp = randomQp(rng, {8, 2, 6, 1.0, 0.0, 0.2, 3.0});
  std::normal_distribution<double> N01(0, 1);
  Ws warm, cold;
  Settings cold_st;
  cold_st.warm_start = false;
  for (int k = 0; k < 200; ++k) {
    for (double& v : qp.f) v += 0.05 * N01(rng);
    const auto w = solveDense<kN, kE, kI>(qp, warm);
    const auto c = solveDense<kN, kE, kI>(qp, cold, cold_st);
    ASSERT_EQ(w.res.status, Status::kOptimal) << k;
    ASSERT_EQ(c.res.status, Status::kOptimal) << k;
    EXPECT_NEAR(w.res.objective, c.res.objective,
                1e-10 * std::max(1.0, std::fabs(c.res.objective)));
    expectKkt(w.kkt);
  }
}

TEST(QpWarmStart, WrongPreviousActiveSetStillOptimal) {
  // The hot start puts the previous active set straight into the factors and drops rows
  // whose multiplier comes out negative. Feed it unrelated QPs in turn (and the same QP
  // with f negated, which moves the optimum to the opposite faces), so the inherited set
  // is mostly wrong: every warm solve must still pass the independent KKT check and
  // match a cold solve. Some of these must need drops: warm takes fewer iterations
  // than cold on some instances and more on others.
  std::mt19937_64 rng(11);
  Ws warm, cold;
  Settings cold_st;
  cold_st.warm_start = false;
  int fewer = 0, more = 0;
  for (int k = 0; k < 300; ++k) {
    io::DenseQp qp = randomQp(rng, {8, k % 3, 6, 0.9, 0.0, 0.2, 3.0});
    for (double& v : qp.f) v *= 30.0;  // push the optimum onto many bounds / rows
    for (int flip = 0; flip < 2; ++flip) {
      if (flip == 1)
        for (double& v : qp.f) v = -v;
      const auto w = solveDense<kN, kE, kI>(qp, warm);
      const auto c = solveDense<kN, kE, kI>(qp, cold, cold_st);
      ASSERT_EQ(c.res.status, Status::kOptimal) << k;
      ASSERT_EQ(w.res.status, Status::kOptimal) << k << " " << w.res.message;
      EXPECT_NEAR(w.res.objective, c.res.objective,
                  1e-9 * std::max(1.0, std::fabs(c.res.objective)))
          << k;
      expectKkt(w.kkt);
      fewer += w.res.iterations < c.res.iterations;
      more += w.res.iterations > c.res.iterations;
    }
  }
  EXPECT_GT(fewer, 0);
  EXPECT_GT(more, 0);
}

TEST(QpWarmStart, FactorisationReuseWhenOnlyFChanges) {
  std::mt19937_64 rng(8);
  io::DenseQp qp = randomQp(rng, {8, 2, 6, 0.5, 0.25, 0.2, 4.0});
  Ws reuse, fresh;
  Settings st_reuse;
  st_reuse.reuse_factorization = true;
  std::normal_distribution<double> N01(0, 1);
  for (int k = 0; k < 50; ++k) {
    for (double& v : qp.f) v += 0.3 * N01(rng);
    const auto a = solveDense<kN, kE, kI>(qp, reuse, st_reuse);
    resetWorkspace(fresh);
    const auto b = solveDense<kN, kE, kI>(qp, fresh);
    ASSERT_EQ(a.res.status, Status::kOptimal);
    EXPECT_NEAR(a.res.objective, b.res.objective,
                1e-12 * std::max(1.0, std::fabs(b.res.objective)));
    for (int i = 0; i < qp.n; ++i) EXPECT_NEAR(a.res.x(i), b.res.x(i), 1e-9);
  }
}

}  // namespace
}  // namespace wbc::qp::test
