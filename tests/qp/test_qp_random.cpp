// tests/qp — property tests on random strictly convex QPs: KKT checked independently.
#include <gtest/gtest.h>

#include "qp/io/qp_io.hpp"
#include "qp/qp_solver.hpp"
#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

template <int N, int E, int I>
void runRandom(int count, RandomQpOptions o, unsigned seed) {
  std::mt19937_64 rng(seed);
  Workspace<N, E, I> ws;
  int optimal = 0;
  double worst = 0;
  for (int k = 0; k < count; ++k) {
    const io::DenseQp qp = randomQp(rng, o);
    resetWorkspace(ws);
    const auto s = solveDense<N, E, I>(qp, ws);
    // Random instances are feasible by construction (x0 satisfies everything).
    ASSERT_EQ(s.res.status, Status::kOptimal) << "instance " << k << ": " << s.res.message;
    ++optimal;
    worst = std::max(worst, s.kkt.worst());
    EXPECT_LE(s.kkt.stationarity, 1e-8) << k;
    EXPECT_LE(s.kkt.primal, 1e-8) << k;
    EXPECT_LE(s.kkt.dual_sign, 1e-8) << k;
    EXPECT_LE(s.kkt.complementarity, 1e-8) << k;
    EXPECT_NEAR(s.kkt.objective, s.res.objective, 1e-9 * std::max(1.0, std::fabs(s.res.objective)));
  }
  EXPECT_EQ(optimal, count);
  ::testing::Test::RecordProperty("worst_kkt", std::to_string(worst));
}

TEST(QpRandom, Small5x2x4) { runRandom<5, 2, 4>(1000, {5, 2, 4, 0.7, 0.0, 0.3, 1.0}, 11); }
TEST(QpRandom, Medium12x3x10) { runRandom<12, 3, 10>(1000, {12, 3, 10, 0.7, 0.1, 0.3, 3.0}, 12); }
TEST(QpRandom, S1Shape30x6x16) { runRandom<30, 6, 16>(1000, {30, 6, 16, 0.8, 0.2, 0.5, 4.0}, 13); }
TEST(QpRandom, S1ShapeIllConditioned) {
  runRandom<30, 6, 16>(500, {30, 6, 16, 0.8, 0.2, 0.5, 10.0}, 14);
}
TEST(QpRandom, ManyRows20x0x40) { runRandom<20, 1, 40>(500, {20, 0, 40, 0.5, 0.0, 0.2, 2.0}, 15); }

}  // namespace
}  // namespace wbc::qp::test

namespace wbc::qp::test {
namespace {

// Random QPs whose equality block is rank deficient by construction (the S3 situation):
// k independent rows plus m - k exact combinations of them, consistent right-hand side.
TEST(QpRandom, DependentEqualities30x12x16) {
  std::mt19937_64 rng(16);
  std::normal_distribution<double> N01(0, 1);
  std::uniform_int_distribution<int> pick(2, 8);
  Workspace<30, 12, 16> ws;
  for (int inst = 0; inst < 500; ++inst) {
    io::DenseQp qp = randomQp(rng, {30, 0, 16, 0.8, 0.1, 0.5, 6.0});
    const int n = 30, k = pick(rng), m = 12;
    // A point satisfying the inequalities: the solution without equalities.
    Workspace<30, 12, 16> ws0;
    const auto base = solveDense<30, 12, 16>(qp, ws0);
    ASSERT_EQ(base.res.status, Status::kOptimal);
    std::vector<std::vector<double>> rows;
    for (int r = 0; r < m; ++r) {
      std::vector<double> a(n, 0.0);
      if (r < k) {
        for (int j = 0; j < n; ++j) a[j] = N01(rng);
      } else {
        for (int i = 0; i < k; ++i) {
          const double c = N01(rng);
          for (int j = 0; j < n; ++j) a[j] += c * rows[i][j];
        }
      }
      rows.push_back(a);
    }
    // The rows pass through the feasible point base.x, so the QP stays feasible.
    qp.n_eq = m;
    qp.A_eq.clear();
    qp.b_eq.clear();
    for (const auto& a : rows) {
      double b = 0;
      for (int j = 0; j < n; ++j) b += a[j] * base.res.x(j);
      qp.A_eq.insert(qp.A_eq.end(), a.begin(), a.end());
      qp.b_eq.push_back(b);
    }
    const auto s = solveDense<30, 12, 16>(qp, ws);
    ASSERT_EQ(s.res.status, Status::kOptimal) << inst << ": " << s.res.message;
    EXPECT_EQ(s.res.n_eq_dropped, m - k) << inst;
    EXPECT_LE(s.kkt.worst(), 1e-8) << inst;
    // Same problem with only the independent rows: same optimum.
    io::DenseQp indep = qp;
    indep.n_eq = k;
    indep.A_eq.resize(static_cast<size_t>(k) * n);
    indep.b_eq.resize(k);
    Workspace<30, 12, 16> ws2;
    const auto s2 = solveDense<30, 12, 16>(indep, ws2);
    ASSERT_EQ(s2.res.status, Status::kOptimal);
    EXPECT_NEAR(s.res.objective, s2.res.objective,
                1e-9 * std::max(1.0, std::fabs(s2.res.objective)))
        << inst;
    // Inconsistent copy: shift the right-hand side of one dependent row.
    io::DenseQp bad = qp;
    bad.b_eq[m - 1] += 1e-3 * (1.0 + std::fabs(bad.b_eq[m - 1]));
    Workspace<30, 12, 16> ws3;
    const auto sb = solveDense<30, 12, 16>(bad, ws3);
    EXPECT_EQ(sb.res.status, Status::kInfeasible) << inst;
  }
}

}  // namespace
}  // namespace wbc::qp::test
