// tests/qp — S1-shaped instances (paper eq. 15, cond(H) ~ 1e12): 1000-tick trot and stand
// sequences with contact switches, warm-started like the controller; the recorded
// instances in tests/data/qp replayed through the loader.
#include <gtest/gtest.h>

#include <filesystem>

#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

void runSequence(const std::vector<io::DenseQp>& seq, int min_max_active = 1) {
  Workspace<30, 6, 16> warm, cold;
  Settings cold_st;
  cold_st.warm_start = false;
  int max_active = 0;
  for (const auto& qp : seq) {
    const auto w = solveDense<30, 6, 16>(qp, warm);
    ASSERT_EQ(w.res.status, Status::kOptimal) << qp.name << ": " << w.res.message;
    // Issue 3 bar: violation <= 1e-9 relative to the row scale, KKT to 1e-8.
    EXPECT_LE(w.kkt.primal, 1e-9) << qp.name;
    EXPECT_LE(w.kkt.stationarity, 1e-8) << qp.name;
    EXPECT_LE(w.kkt.dual_sign, 1e-8) << qp.name;
    EXPECT_LE(w.kkt.complementarity, 1e-8) << qp.name;
    // The solver's own residuals agree with the independent ones (honest reporting).
    EXPECT_LE(w.res.primal_residual, 1e-9) << qp.name;
    const auto c = solveDense<30, 6, 16>(qp, cold, cold_st);
    ASSERT_EQ(c.res.status, Status::kOptimal) << qp.name;
    EXPECT_NEAR(w.res.objective, c.res.objective, 1e-10 * std::fabs(c.res.objective)) << qp.name;
    max_active = std::max(max_active, w.res.n_active);
  }
  // The sequence must exercise inequality constraints (friction rows / bounds), else the
  // test says nothing about the active-set logic.
  EXPECT_GE(max_active, min_max_active);
}

TEST(QpS1, TrotSequence1000WithContactSwitches) { runSequence(s1Sequence(true, 1000, 1)); }
TEST(QpS1, StandSequence1000) { runSequence(s1Sequence(false, 1000, 1)); }

#ifdef WBC_QP_HAVE_HYQ
// Same schedules, M / h / Jacobians / Jdot v from the generated HyQ model.
TEST(QpS1Hyq, TrotSequence1000WithContactSwitches) { runSequence(s1SequenceHyq(true, 1000, 1)); }
// Standing HyQ in its nominal posture never touches a friction row or bound (realistic);
// the sequence still checks accuracy on the real model's conditioning.
TEST(QpS1Hyq, StandSequence1000) { runSequence(s1SequenceHyq(false, 1000, 1), 0); }
TEST(QpS1Hyq, AgreesWithAlglib) {
  for (bool trot : {true, false}) {
    const auto seq = s1SequenceHyq(trot, 1000, 4);
    Workspace<30, 6, 16> ws;
    for (size_t k = 0; k < seq.size(); k += 50) {
      const auto s = solveDense<30, 6, 16>(seq[k], ws);
      ASSERT_EQ(s.res.status, Status::kOptimal) << seq[k].name;
      const AlglibResult ref = solveAlglib(seq[k], "ipm", 1e-10);
      ASSERT_TRUE(ref.ok) << seq[k].name;
      EXPECT_NEAR(s.res.objective, ref.objective, 1e-7 * std::fabs(ref.objective)) << seq[k].name;
    }
  }
}
#endif

TEST(QpS1, IllConditioningIsAsInTheIssue) {
  const auto seq = s1Sequence(false, 1, 1);
  Eigen::MatrixXd H(30, 30);
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) H(i, j) = seq[0].H[i * 30 + j];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  const double cond = es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
  EXPECT_GT(cond, 1e11);
  EXPECT_LT(cond, 1e14);
}

TEST(QpS1, RecordedInstancesFromFiles) {
  const std::filesystem::path dir(WBC_QP_DATA_DIR);
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".qp") continue;
    io::DenseQp qp;
    std::string err;
    ASSERT_TRUE(io::loadQp(e.path().string(), qp, err)) << err;
    Workspace<30, 21, 16> ws;
    const auto s = solveDense<30, 21, 16>(qp, ws);
    ASSERT_TRUE(s.fits) << e.path();
    ASSERT_FALSE(qp.expect_status.empty()) << e.path() << " has no expect_status";
    EXPECT_EQ(statusName(s.res.status), qp.expect_status) << e.path() << ": " << s.res.message;
    if (s.res.status == Status::kOptimal) {
      EXPECT_LE(s.kkt.worst(), 1e-8) << e.path();
      if (!std::isnan(qp.expect_objective)) {
        EXPECT_NEAR(s.res.objective, qp.expect_objective, 1e-7 * std::fabs(qp.expect_objective))
            << e.path();
      }
    }
    ++count;
  }
  EXPECT_GE(count, 4);
}

}  // namespace
}  // namespace wbc::qp::test
