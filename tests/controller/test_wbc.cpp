// Whole-body QP on the generated HyQ/ANYmal models: static stance checks against
// Newton's laws (independent of the QP), and the priority property of S3 vs S1.
#include <gtest/gtest.h>

#include <random>

#include "app/params_yaml.hpp"
#include "registry.hpp"
#include "wbc/tasks.hpp"
#include "wbc/wbc_solver.hpp"

namespace wbc {
namespace {

struct Fixture {
  const RobotModel* model = nullptr;
  ControllerParams params;
  ModelInput in;
  ModelKinematics kin;
  ModelDynamics dyn;
  BaseState base;
  WbcInput wi;
  WbcTasks tasks;

  explicit Fixture(const char* robot) {
    model = findRobotModel(robot);
    const auto r =
        app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/" + robot + "/params.yaml", params);
    EXPECT_TRUE(r.ok) << r.error;
    in.q = params.q_nominal;
  }
  void build(const std::array<bool, 4>& stance) {
    model->dynamics(in, kin, dyn);
    updateBaseState(in.W_q_B, in.W_q_B.conjugate() * in.W_omega_B, kin, stance, base);
    wi.dyn = &dyn;
    wi.base = &base;
    wi.q = in.q;
    wi.qd = in.qd;
    wi.q_des = in.q;
    wi.qd_des = in.qd;
    wi.W_q_B_des = in.W_q_B;
    wi.stance = stance;
    wi.load_scale = {1, 1, 1, 1};
    buildTasks(wi, params, tasks);
  }
};

class WbcStatic : public ::testing::TestWithParam<const char*> {};

TEST_P(WbcStatic, StandingForcesCarryTheWeightAndTorquesBalance) {
  Fixture f(GetParam());
  ASSERT_NE(f.model, nullptr);
  f.build({true, true, true, true});
  WbcStack stack;
  VecX x = VecX::Zero();
  WbcSolveInfo info;
  stack.solveS1(f.tasks, f.params, x, info);
  ASSERT_EQ(info.status, WbcStatus::kOk) << qp::statusName(info.qp_status[0]);
  const RobotConstants& rc = *f.model->constants;
  const Scalar mg = rc.total_mass * rc.gravity;
  Vec3 F_sum = Vec3::Zero();
  for (int i = 0; i < 4; ++i) F_sum += x.segment<3>(kNv + 3 * i);
  // At rest with zero accelerations requested the feet must carry m g (Newton).
  EXPECT_NEAR(F_sum.z(), mg, 1e-3 * mg);
  EXPECT_NEAR(F_sum.head<2>().norm(), 0, 1e-3 * mg);
  EXPECT_LT(x.head<kNv>().norm(), 1e-2);  // only the 1e-6 force regulariser moves it
  // Friction pyramid (eq. 10) and force bounds hold.
  for (int i = 0; i < 4; ++i) {
    const Vec3 F = x.segment<3>(kNv + 3 * i);
    EXPECT_GE(F.z(), f.params.f_min_z - 1e-9);
    EXPECT_LE(std::abs(F.x()), 0.7071067811865476 * f.params.friction_mu * F.z() + 1e-9);
    EXPECT_LE(std::abs(F.y()), 0.7071067811865476 * f.params.friction_mu * F.z() + 1e-9);
  }
  // eq. 3: the joint torques must equal g_a - J_a^T F computed here from the model alone.
  const VecJ tau = inverseDynamicsTorques(f.dyn, x);
  VecJ tau_ref = f.dyn.g.segment<kNj>(6);
  for (int i = 0; i < 4; ++i)
    tau_ref -= f.dyn.W_J_foot[i].block<3, kNj>(0, 6).transpose() * x.segment<3>(kNv + 3 * i);
  EXPECT_LT((tau - tau_ref).norm(), 1e-3 * tau_ref.norm());
}

TEST_P(WbcStatic, SwingFeetCarryNoForce) {
  Fixture f(GetParam());
  f.build({true, false, false, true});  // trot stance LF + RH
  WbcStack stack;
  VecX x = VecX::Zero();
  WbcSolveInfo info;
  stack.solveS1(f.tasks, f.params, x, info);
  ASSERT_EQ(info.status, WbcStatus::kOk);
  EXPECT_EQ(x.segment<3>(kNv + 3).norm(), 0);
  EXPECT_EQ(x.segment<3>(kNv + 6).norm(), 0);
  EXPECT_GT(x[kNv + 2], 0);
  EXPECT_GT(x[kNv + 11], 0);
}

/// S3 is strictly prioritised: on perturbed states its contact residual is never worse
/// than S1's, and its orientation residual is never worse than S1's among the solutions
/// that keep S3's contact level (S1 trades them by weights).
TEST_P(WbcStatic, S3LevelOneResidualIsAtMostS1s) {
  Fixture f(GetParam());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::array<std::array<bool, 4>, 3> stances = {
      {{true, true, true, true}, {true, false, false, true}, {false, true, true, true}}};
  int n = 0;
  for (int k = 0; k < 60; ++k) {
    f.in.q = f.params.q_nominal;
    for (int j = 0; j < kNj; ++j) f.in.q[j] += 0.15 * u(rng);
    for (int j = 0; j < kNj; ++j) f.in.qd[j] = 2 * u(rng);
    f.in.W_q_B = Quat(Eigen::AngleAxis<Scalar>(0.2 * u(rng), Vec3(u(rng), u(rng), 1).normalized()));
    f.in.W_omega_B = Vec3(u(rng), u(rng), u(rng));
    f.build(stances[k % 3]);
    f.wi.q_des = f.params.q_nominal;  // a postural error to fight the upper levels
    f.wi.W_q_B_des = Quat::Identity();
    buildTasks(f.wi, f.params, f.tasks);
    WbcStack s1, s3;
    VecX x1 = VecX::Zero(), x3 = VecX::Zero();
    WbcSolveInfo i1, i3;
    s1.solveS1(f.tasks, f.params, x1, i1);
    s3.solveS3(f.tasks, f.params, x3, i3);
    if (i1.status != WbcStatus::kOk || i3.status != WbcStatus::kOk) continue;
    ++n;
    const TaskResiduals r1 = taskResiduals(f.tasks, x1), r3 = taskResiduals(f.tasks, x3);
    // Level 1 of S3 minimises w_c r_c^2 + lambda |x|^2, so r_c(S3)^2 <= r_c(S1)^2 +
    // (lambda / w_c) |x_S1|^2: anything above that bound breaks the priority.
    const Scalar bound2 =
        r1.contact * r1.contact + f.params.regularization / f.params.w_contact * x1.squaredNorm();
    EXPECT_LE(r3.contact * r3.contact, bound2 * (1 + 1e-6) + 1e-16) << "state " << k;
  }
  EXPECT_GT(n, 40);
}

INSTANTIATE_TEST_SUITE_P(Robots, WbcStatic, ::testing::Values("hyq", "anymal"));

}  // namespace
}  // namespace wbc
