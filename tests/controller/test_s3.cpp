// Stack S3 (eq. 13-14) against an independent solver: the orientation level of the cascade
// must be optimal given the contact level, checked by solving that two-level problem
// (level 2 with level 1's optimum as equalities) with ALGLIB's dense QP.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "app/params_yaml.hpp"
#include "qp_test_util.hpp"
#include "registry.hpp"
#include "wbc/tasks.hpp"
#include "wbc/wbc_solver.hpp"

namespace wbc {
namespace {

TEST(S3, OrientationLevelIsOptimalGivenTheContactLevel) {
  const RobotModel* model = findRobotModel("hyq");
  ASSERT_NE(model, nullptr);
  ControllerParams p;
  ASSERT_TRUE(app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/hyq/params.yaml", p).ok);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::array<std::array<bool, 4>, 2> stances = {
      {{true, true, true, true}, {true, false, false, true}}};
  int checked = 0, exact = 0;
  for (int k = 0; k < 20; ++k) {
    ModelInput in;
    in.q = p.q_nominal;
    for (int j = 0; j < kNj; ++j) in.q[j] += 0.1 * u(rng);
    for (int j = 0; j < kNj; ++j) in.qd[j] = u(rng);
    in.W_q_B = Quat(Eigen::AngleAxis<Scalar>(0.1 * u(rng), Vec3(u(rng), u(rng), 1).normalized()));
    in.W_omega_B = 0.5 * Vec3(u(rng), u(rng), u(rng));
    ModelKinematics kin;
    ModelDynamics dyn;
    model->dynamics(in, kin, dyn);
    BaseState base;
    const auto& stance = stances[k % 2];
    updateBaseState(in.W_q_B, in.W_q_B.conjugate() * in.W_omega_B, kin, stance, base);
    WbcInput wi;
    wi.dyn = &dyn;
    wi.base = &base;
    wi.q = in.q;
    wi.qd = in.qd;
    wi.q_des = p.q_nominal;
    wi.W_q_B_des = Quat::Identity();
    wi.stance = stance;
    wi.load_scale = {1, 1, 1, 1};
    WbcTasks t;
    buildTasks(wi, p, t);
    WbcStack stack;
    VecX x = VecX::Zero();
    WbcSolveInfo info;
    stack.solveS3(t, p, x, info);
    ASSERT_EQ(info.status, WbcStatus::kOk) << "state " << k;

    // Independent level-2 problem: min ||alpha - b_o||^2 + (lambda / w_o) ||x||^2 subject to
    // eq. 4, 10-12 and A_c x = A_c x1* (x1* = S3's level-1 solution), solved by ALGLIB.
    const auto& x1 = stack.s3LevelSolution(0);
    const int n = kNx;
    qp::io::DenseQp q = qp::test::emptyQp(n, kNeqDyn + t.n_contact_rows, kNfric);
    const double lam = p.regularization / p.w_orientation;
    for (int i = 0; i < n; ++i) q.H[i * n + i] = lam;
    for (int a = 0; a < 3; ++a) {
      q.H[(3 + a) * n + 3 + a] += 1.0;
      q.f[3 + a] = -t.b_orientation[a];
    }
    for (int r = 0; r < kNeqDyn; ++r) {
      for (int c = 0; c < n; ++c) q.A_eq[r * n + c] = t.A_dyn(r, c);
      q.b_eq[r] = t.b_dyn[r];
    }
    // Level 1's optimal set: A_c x = b_c when the contacts are met exactly (the cascade
    // then skips the level-1 QP), else A_c x = A_c x1*.
    for (int r = 0; r < t.n_contact_rows; ++r) {
      double b = 0;
      for (int c = 0; c < kNv; ++c) {
        q.A_eq[(kNeqDyn + r) * n + c] = t.A_contact(r, c);
        b += t.A_contact(r, c) * x1[c];
      }
      q.b_eq[kNeqDyn + r] = info.contact_exact ? double(t.b_contact[r]) : b;
    }
    for (int r = 0; r < kNfric; ++r) {
      for (int c = 0; c < n; ++c) q.C[r * n + c] = t.C_fric(r, c);
      q.c_lo[r] = t.c_lo[r];
      q.c_hi[r] = t.c_hi[r];
    }
    for (int i = 0; i < n; ++i) {
      q.lb[i] = t.lb[i];
      q.ub[i] = t.ub[i];
    }
    const qp::test::AlglibResult ref = qp::test::solveAlglib(q, "ipm", 1e-12);
    ASSERT_TRUE(ref.ok) << "ALGLIB failed, termination " << ref.termination;
    const auto& x2 = stack.s3LevelSolution(1);
    Eigen::VectorXd x2d(n);
    for (int i = 0; i < n; ++i) x2d[i] = x2[i];
    const double f_s3 = qp::test::objectiveOf(q, x2d);
    const double f_ref = ref.objective;
    // S3's level 2 is at least as good as the reference optimum (to solver tolerance) ...
    EXPECT_LE(f_s3, f_ref + 1e-7 * (1 + std::abs(f_ref))) << "state " << k;
    // ... and its orientation residual matches the reference's.
    const double r_s3 = (x2d.segment<3>(3) - t.b_orientation.cast<double>()).norm();
    const double r_ref = (ref.x.segment<3>(3) - t.b_orientation.cast<double>()).norm();
    EXPECT_NEAR(r_s3, r_ref, 1e-5 * (1 + r_ref)) << "state " << k;
    ++checked;
    exact += info.contact_exact ? 1 : 0;
  }
  EXPECT_EQ(checked, 20);
  std::printf("contacts met exactly (level-1 QP skipped) in %d of %d states\n", exact, checked);
}

/// Skipping the level-1 QP when the contacts are met exactly changes nothing but the
/// cost: the three-QP cascade (s3_exact_contact off) reaches the same contact residual
/// (zero up to its regulariser) and the same orientation residual.
TEST(S3, ExactContactShortcutMatchesTheFullCascade) {
  const RobotModel* model = findRobotModel("anymal");
  ASSERT_NE(model, nullptr);
  ControllerParams p;
  ASSERT_TRUE(app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/anymal/params.yaml", p).ok);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    ModelInput in;
    in.q = p.q_nominal;
    for (int j = 0; j < kNj; ++j) in.q[j] += 0.1 * u(rng);
    for (int j = 0; j < kNj; ++j) in.qd[j] = u(rng);
    ModelKinematics kin;
    ModelDynamics dyn;
    model->dynamics(in, kin, dyn);
    BaseState base;
    const std::array<bool, 4> stance = {true, k % 2 == 0, k % 2 == 0, true};
    updateBaseState(in.W_q_B, Vec3::Zero(), kin, stance, base);
    WbcInput wi;
    wi.dyn = &dyn;
    wi.base = &base;
    wi.q = in.q;
    wi.qd = in.qd;
    wi.q_des = p.q_nominal;
    wi.W_q_B_des = Quat(Eigen::AngleAxis<Scalar>(0.1, Vec3::UnitX()));
    wi.stance = stance;
    wi.load_scale = {1, 1, 1, 1};
    WbcTasks t;
    buildTasks(wi, p, t);
    WbcStack fast, full;
    ControllerParams pf = p;
    pf.s3_exact_contact = false;
    VecX xa = VecX::Zero(), xb = VecX::Zero();
    WbcSolveInfo ia, ib;
    fast.solveS3(t, p, xa, ia);
    full.solveS3(t, pf, xb, ib);
    ASSERT_EQ(ia.status, WbcStatus::kOk);
    ASSERT_EQ(ib.status, WbcStatus::kOk);
    EXPECT_TRUE(ia.contact_exact);
    EXPECT_FALSE(ib.contact_exact);
    EXPECT_EQ(ib.levels, 3);
    EXPECT_EQ(ia.levels, 2);
    const TaskResiduals ra = taskResiduals(t, xa), rb = taskResiduals(t, xb);
    // Exact up to the arithmetic of the residual itself (float builds: ~1e-6).
    const double tol = sizeof(Scalar) == 4 ? 1e-4 : 1e-6;
    EXPECT_LE(ra.contact, tol);
    EXPECT_NEAR(ra.contact, rb.contact, 1e-4);
    EXPECT_NEAR(ra.orientation, rb.orientation, 1e-3 * (1 + rb.orientation));
  }
}

/// A level that fails falls back to the solution of the level above, flagged: NaN in the
/// posture reference (level 3) -> the orientation level's solution; NaN in the
/// orientation reference (level 2) -> the contact level's solution. Never garbage.
TEST(S3, FailedLevelFallsBackToTheLevelAbove) {
  const RobotModel* model = findRobotModel("hyq");
  ASSERT_NE(model, nullptr);
  ControllerParams p;
  ASSERT_TRUE(app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/hyq/params.yaml", p).ok);
  ModelInput in;
  in.q = p.q_nominal;
  ModelKinematics kin;
  ModelDynamics dyn;
  model->dynamics(in, kin, dyn);
  BaseState base;
  updateBaseState(in.W_q_B, Vec3::Zero(), kin, {true, true, true, true}, base);
  WbcInput wi;
  wi.dyn = &dyn;
  wi.base = &base;
  wi.q = in.q;
  wi.q_des = p.q_nominal;
  wi.stance = {true, true, true, true};
  wi.load_scale = {1, 1, 1, 1};
  WbcTasks t;
  buildTasks(wi, p, t);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {
    WbcTasks bad = t;
    bad.b_posture[4] = Scalar(nan);
    WbcStack stack;
    VecX x = VecX::Zero();
    WbcSolveInfo info;
    stack.solveS3(bad, p, x, info);
    EXPECT_EQ(info.status, WbcStatus::kFallback);
    EXPECT_EQ(info.qp_status[2], qp::Status::kInvalidInput);
    EXPECT_TRUE(x.allFinite());
    for (int i = 0; i < kNx; ++i) EXPECT_EQ(x[i], Scalar(stack.s3LevelSolution(1)[i]));
  }
  {
    WbcTasks bad = t;
    bad.b_orientation[1] = Scalar(nan);
    WbcStack stack;
    VecX x = VecX::Zero();
    WbcSolveInfo info;
    stack.solveS3(bad, p, x, info);
    EXPECT_EQ(info.status, WbcStatus::kFallback);
    EXPECT_EQ(info.qp_status[0], qp::Status::kOptimal);
    EXPECT_TRUE(x.allFinite());
    for (int i = 0; i < kNx; ++i) EXPECT_EQ(x[i], Scalar(stack.s3LevelSolution(0)[i]));
  }
}

}  // namespace
}  // namespace wbc
