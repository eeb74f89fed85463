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
