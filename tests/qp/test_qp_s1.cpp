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

// S3 (eq. 14) as the controller builds it: three QPs sharing eq. 4 / 10-12; level k
// adds the task rows of the levels above at their optimum as equalities (eq. 13).
// Level 0's H is J_c'J_c + 1e-6 I (rank deficient but for lambda).
template <class Make>
void runCascade(Make make, int ticks) {
  std::mt19937_64 rng(9);
  Workspace<30, 21, 16> ws[3];
  int dropped_total = 0;
  for (int k = 0; k < ticks; k += 7) {
    const bool trot = (k / 7) % 2 == 0;
    S1Tasks tasks;
    const io::DenseQp s1 = make(rng, s1Schedule(trot, k % 1000), &tasks);
    io::DenseQp qp = s1;
    const int n = 30;
    Eigen::VectorXd x_prev;
    for (int level = 0; level < 3; ++level) {
      std::fill(qp.H.begin(), qp.H.end(), 0.0);
      std::fill(qp.f.begin(), qp.f.end(), 0.0);
      for (int i = 0; i < n; ++i) qp.H[i * n + i] = 1e-6;
      if (level == 0) {
        for (size_t r = 0; r < tasks.contact_rows.size(); ++r) {
          const auto& a = tasks.contact_rows[r];
          for (int i = 0; i < 18; ++i) {
            for (int j = 0; j < 18; ++j) qp.H[i * n + j] += a(i) * a(j);
            qp.f[i] -= a(i) * tasks.contact_ref[r];
          }
        }
      } else if (level == 1) {
        for (int i = 0; i < 18; ++i) {
          for (int j = 0; j < 18; ++j) qp.H[i * n + j] += tasks.Ja.col(i).dot(tasks.Ja.col(j));
          qp.f[i] -= tasks.Ja.col(i).dot(tasks.a_ref);
        }
      } else {
        for (int j = 0; j < 12; ++j) {
          qp.H[(6 + j) * n + 6 + j] += 1.0;
          qp.f[6 + j] -= tasks.posture_ref(j);
        }
      }
      const auto s = solveDense<30, 21, 16>(qp, ws[level]);
      ASSERT_EQ(s.res.status, Status::kOptimal)
          << "tick " << k << " level " << level << ": " << s.res.message;
      EXPECT_LE(s.kkt.worst(), 1e-8) << "tick " << k << " level " << level;
      dropped_total += s.res.n_eq_dropped;
      x_prev = s.res.x.head(n);
      // eq. 13: keep this level's task at its optimum in the next levels.
      auto addRow = [&](const Eigen::Matrix<double, 18, 1>& a) {
        for (int j = 0; j < n; ++j) qp.A_eq.push_back(j < 18 ? a(j) : 0.0);
        qp.b_eq.push_back(a.dot(x_prev.head(18)));
        ++qp.n_eq;
      };
      if (level == 0)
        for (const auto& a : tasks.contact_rows) addRow(a);
      if (level == 1)
        for (int r = 0; r < 3; ++r) addRow(tasks.Ja.row(r).transpose());
    }
  }
  ::testing::Test::RecordProperty("dropped_equalities", std::to_string(dropped_total));
}

TEST(QpS3, CascadeSynthetic) {
  runCascade([](std::mt19937_64& r, const S1State& st, S1Tasks* t) { return s1Qp(r, st, 7, t); },
             1000);
}
#ifdef WBC_QP_HAVE_HYQ
TEST(QpS3, CascadeHyq) {
  runCascade([](std::mt19937_64& r, const S1State& st, S1Tasks* t) { return s1QpHyq(r, st, t); },
             1000);
}
#endif

// The refinement path: at a tolerance near rounding (1e-14) GI's own iterate misses it on
// part of the sequence (without refinement those must be numerical_failure, never
// optimal); with refinement every instance is certified.
TEST(QpS1, RefinementReachesTightTolerance) {
  const auto seq = s1Sequence(true, 1000, 1);
  Settings tight;
  tight.primal_tol = tight.dual_tol = 1e-14;
  Settings no_refine = tight;
  no_refine.refinement_steps = 0;
  Workspace<30, 6, 16> ws_a, ws_b;
  int failures_without = 0;
  for (const auto& qp : seq) {
    const auto a = solveDense<30, 6, 16>(qp, ws_a, tight);
    ASSERT_EQ(a.res.status, Status::kOptimal) << qp.name << ": " << a.res.message;
    EXPECT_LE(a.kkt.primal, 1e-13) << qp.name;
    EXPECT_LE(a.kkt.stationarity, 1e-13) << qp.name;
    const auto b = solveDense<30, 6, 16>(qp, ws_b, no_refine);
    if (b.res.status != Status::kOptimal) {
      EXPECT_EQ(b.res.status, Status::kNumericalFailure) << qp.name;
      ++failures_without;
    }
  }
  EXPECT_GT(failures_without, 0);  // else this test would not exercise the refinement
}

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
