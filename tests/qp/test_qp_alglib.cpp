// tests/qp — cross-check against ALGLIB's DENSE-IPM (Debian libalglib-dev), an independent
// solver: same objective to 1e-7 relative on the random set and on S1 instances.
#include <gtest/gtest.h>

#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

template <int N, int E, int I>
void crossCheck(int count, RandomQpOptions o, unsigned seed) {
  std::mt19937_64 rng(seed);
  Workspace<N, E, I> ws;
  double worst = 0;
  for (int k = 0; k < count; ++k) {
    const io::DenseQp qp = randomQp(rng, o);
    const auto s = solveDense<N, E, I>(qp, ws);
    ASSERT_EQ(s.res.status, Status::kOptimal) << k << ": " << s.res.message;
    const AlglibResult ref = solveAlglib(qp, "ipm", 1e-10);
    ASSERT_TRUE(ref.ok) << "ALGLIB termination " << ref.termination << " on instance " << k;
    const double rel =
        std::fabs(s.res.objective - ref.objective) / std::max(1.0, std::fabs(ref.objective));
    worst = std::max(worst, rel);
    EXPECT_LE(rel, 1e-7) << "instance " << k << ": ours " << s.res.objective << " ALGLIB "
                         << ref.objective;
  }
  ::testing::Test::RecordProperty("worst_rel_objective_diff", std::to_string(worst));
}

TEST(QpAlglib, Random10x2x8) { crossCheck<10, 2, 8>(500, {10, 2, 8, 0.7, 0.1, 0.3, 2.0}, 21); }
TEST(QpAlglib, RandomS1Shape) { crossCheck<30, 6, 16>(300, {30, 6, 16, 0.8, 0.2, 0.5, 4.0}, 22); }

TEST(QpAlglib, S1TrotAndStandInstances) {
  for (bool trot : {true, false}) {
    const auto seq = s1Sequence(trot, 1000, 3);
    Workspace<30, 6, 16> ws;
    for (size_t k = 0; k < seq.size(); k += 25) {  // 40 per gait, includes switches
      const auto s = solveDense<30, 6, 16>(seq[k], ws);
      ASSERT_EQ(s.res.status, Status::kOptimal) << seq[k].name;
      const AlglibResult ref = solveAlglib(seq[k], "ipm", 1e-10);
      ASSERT_TRUE(ref.ok) << seq[k].name;
      EXPECT_NEAR(s.res.objective, ref.objective, 1e-7 * std::fabs(ref.objective)) << seq[k].name;
      // The solver is at least as good as the reference (it is the exact optimum).
      EXPECT_LE(s.res.objective, ref.objective + 1e-10 * std::fabs(ref.objective)) << seq[k].name;
    }
  }
}

}  // namespace
}  // namespace wbc::qp::test
