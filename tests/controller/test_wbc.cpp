// Whole-body QP on the generated HyQ/ANYmal models: static stance checks against
// Newton's laws (independent of the QP), the priority property of S3 vs S1, and the
// joint-position-aware qdd bounds (addition to eq. 12) checked by integrating the motion,
// and the torque rows (addition: eq. 3's actuated rows bounded in the QP).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <type_traits>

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
    // These tests check the exact optimum of one cold solve; the QP step budget (issue 7)
    // spreads a solve over ticks, tested in TorqueRowsInfeasibleWithABudgetConvergeOverTicks.
    params.qp_step_budget = 0;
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

/// §6's minimum load (WbcInput::min_load from the WPG, test_stability_margins.cpp) is a lower
/// F_z bound in the QP: standing on four feet, LF asked for 0.4 m g (its static share is
/// about a quarter) carries it, and the feet still carry m g (Newton) with the moments
/// balanced by the others; the minimum never exceeds the upper bound (f_max_z).
TEST_P(WbcStatic, MinimumLoadRaisesTheNormalForceBound) {
  Fixture f(GetParam());
  const RobotConstants& rc = *f.model->constants;
  const Scalar mg = rc.total_mass * rc.gravity;
  const auto solve = [&](Scalar lf_min) {
    f.wi.min_load = {lf_min, 0, 0, 0};
    f.build({true, true, true, true});
    WbcStack stack;
    VecX x = VecX::Zero();
    WbcSolveInfo info;
    stack.solveS1(f.tasks, f.params, x, info);
    EXPECT_EQ(info.status, WbcStatus::kOk);
    return x;
  };
  const VecX free = solve(0);
  EXPECT_LT(free[kNv + 2], 0.3 * mg);  // LF's share without the minimum
  const VecX held = solve(0.4 * mg);
  // the solver's tolerance on an active bound (float builds: single precision)
  const double tol = std::is_same_v<Scalar, float> ? 1e-3 : 1e-6;
  EXPECT_GE(held[kNv + 2], 0.4 * mg - tol * mg);
  Scalar Fz = 0;
  for (int i = 0; i < 4; ++i) Fz += held[kNv + 3 * i + 2];
  EXPECT_NEAR(Fz, mg, 1e-3 * mg);
  // Above f_max_z the bound is the upper one (a feasible box).
  f.wi.min_load = {2 * f.params.f_max_z, 0, 0, 0};
  f.build({true, true, true, true});
  EXPECT_LE(f.tasks.lb[kNv + 2], f.tasks.ub[kNv + 2]);
  EXPECT_EQ(f.tasks.lb[kNv + 2], f.params.f_max_z);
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

// ---- joint-limit-aware eq. 12 (jointQddBounds) ----

/// Where a joint ends after T at constant acceleration a, by explicit steps in double
/// (1000 of them; an independent reference for the closed form q + qd T + a T^2 / 2).
double integrateJoint(double q, double qd, double a, double T) {
  constexpr int kSteps = 1000;
  const double h = T / kSteps;
  for (int k = 0; k < kSteps; ++k) {
    q += h * (qd + 0.5 * h * a);
    qd += h * a;
  }
  return q;
}

/// Position tolerance [rad] and relative tolerance [-] of the bound checks: the float build
/// (WBC_USE_FLOAT) computes the bounds and the QP output in float.
constexpr double kPosTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-9;
constexpr double kRelTol = std::is_same_v<Scalar, float> ? 1e-4 : 1e-9;

TEST(JointQddBounds, FarFromTheLimitsThePlainBox) {
  // The box is untouched where even qdd_max for T stays inside: distance to q_max - m
  // of at least qd T + qdd_max T^2 / 2 (here 0.025 + 0.625 < 0.98).
  Scalar lb = 0, ub = 0;
  jointQddBounds(0.0, 0.5, -1.0, 1.0, 500, 0.02, 0.05, lb, ub);
  EXPECT_EQ(lb, -500);
  EXPECT_EQ(ub, 500);
  jointQddBounds(0.9, 5.0, -1.0, 1.0, 500, 0.02, 0.0, lb, ub);  // T = 0: off
  EXPECT_EQ(lb, -500);
  EXPECT_EQ(ub, 500);
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  jointQddBounds(3.0, 10.0, -inf, inf, 500, 0.02, 0.1, lb, ub);  // no limits
  EXPECT_EQ(lb, -500);
  EXPECT_EQ(ub, 500);
}

TEST(JointQddBounds, NearALimitTheJointEndsInsideTheMargin) {
  const Scalar q_min = -0.3, q_max = 1.22, m = 0.02, T = 0.05, qdd_max = 500;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uq(q_min - 0.06, q_max + 0.06), uv(-8, 8);
  int tightened = 0;
  for (int k = 0; k < 2000; ++k) {
    const Scalar q = uq(rng), qd = uv(rng);
    Scalar lb = 0, ub = 0;
    jointQddBounds(q, qd, q_min, q_max, qdd_max, m, T, lb, ub);
    ASSERT_LE(lb, ub) << "q " << q << " qd " << qd;  // the QP stays feasible
    ASSERT_GE(lb, -qdd_max);
    ASSERT_LE(ub, qdd_max);
    // Wherever ub is not clamped at -qdd_max, accelerating at ub ends exactly at
    // q_max - m after T (and anything below ub ends inside); likewise lb at q_min + m.
    if (ub > -qdd_max && ub < qdd_max) {
      ++tightened;
      EXPECT_NEAR(integrateJoint(q, qd, ub, T), q_max - m, kPosTol);
    }
    if (ub == qdd_max) {
      EXPECT_LE(integrateJoint(q, qd, qdd_max, T), q_max - m + kPosTol);
    }
    if (lb < qdd_max && lb > -qdd_max) {
      EXPECT_NEAR(integrateJoint(q, qd, lb, T), q_min + m, kPosTol);
    }
    if (lb == -qdd_max) {
      EXPECT_GE(integrateJoint(q, qd, -qdd_max, T), q_min + m - kPosTol);
    }
  }
  EXPECT_GT(tightened, 100);
  // At rest 1 cm short of q_max - m: ub = 2 * 0.01 / T^2 = 8 rad/s^2.
  Scalar lb = 0, ub = 0;
  jointQddBounds(q_max - m - 0.01, 0, q_min, q_max, qdd_max, m, T, lb, ub);
  EXPECT_NEAR(ub, 8.0, 1e3 * kPosTol);
  EXPECT_EQ(lb, -qdd_max);
  // Past the limit and still moving out: ub < 0 (pushed back), lb <= ub.
  jointQddBounds(q_max + 0.03, 1.0, q_min, q_max, qdd_max, m, T, lb, ub);
  EXPECT_LT(ub, 0);
  EXPECT_LE(lb, ub);
  // A range narrower than 2 m: lb = ub, aiming at the middle.
  jointQddBounds(0.0, 0.0, -0.01, 0.01, qdd_max, m, T, lb, ub);
  EXPECT_EQ(lb, ub);
  EXPECT_NEAR(ub, 0, 1e3 * kPosTol);
}

/// In the QP: a joint driven by the posture task past its limit stops at the bound, the
/// QP stays optimal in swing and in stance, and far from the limits the solution is the
/// same as without the bounds (bit for bit).
TEST_P(WbcStatic, QddBoundsHoldAJointAtItsLimitAndChangeNothingElsewhere) {
  Fixture f(GetParam());
  ASSERT_NE(f.model, nullptr);
  const RobotConstants& rc = *f.model->constants;
  ASSERT_GT(f.params.qdd_limit_horizon, 0);
  ASSERT_GT(f.params.qdd_limit_margin, 0);
  for (int j = 0; j < kNj; ++j) {
    f.wi.q_min[j] = rc.q_min[j];
    f.wi.q_max[j] = rc.q_max[j];
  }
  const std::array<std::array<bool, 4>, 2> stances = {
      {{false, true, true, true}, {true, true, true, true}}};
  for (const auto& stance : stances) {
    for (int j = 0; j < 3; ++j) {  // the LF leg's HAA, HFE, KFE
      // The limit nearer the nominal posture, 0.01 rad inside the margin band, moving
      // towards it at 1 rad/s; the posture reference 0.3 rad beyond it.
      const Scalar q0 = f.params.q_nominal[j];
      const bool up = rc.q_max[j] - q0 < q0 - rc.q_min[j];
      const Scalar sgn = up ? 1 : -1;
      const Scalar lim = up ? rc.q_max[j] : rc.q_min[j];
      f.in.q = f.params.q_nominal;
      f.in.qd.setZero();
      f.in.q[j] = lim - sgn * (f.params.qdd_limit_margin + 0.01);
      f.in.qd[j] = sgn * 1.0;
      f.build(stance);
      f.wi.q_des[j] = lim + sgn * 0.3;
      buildTasks(f.wi, f.params, f.tasks);
      const Scalar lb = f.tasks.lb[6 + j], ub = f.tasks.ub[6 + j];
      ASSERT_LE(lb, ub);
      const Scalar bound = up ? ub : lb;
      EXPECT_LT(sgn * bound, 0) << "joint " << j;  // must decelerate: 0.1 rad of drift > 0.01
      WbcStack stack;
      VecX x = VecX::Zero();
      WbcSolveInfo info;
      stack.solveS1(f.tasks, f.params, x, info);
      ASSERT_EQ(info.status, WbcStatus::kOk) << "joint " << j << " stance " << stance[0];
      const Scalar qdd = x[6 + j];
      EXPECT_LE(qdd, ub + kRelTol * (1 + std::abs(ub)));
      EXPECT_GE(qdd, lb - kRelTol * (1 + std::abs(lb)));
      // Then the joint ends no further than q_lim - m after T (integrated, not the formula).
      const Scalar q_T = integrateJoint(f.in.q[j], f.in.qd[j], qdd, f.params.qdd_limit_horizon);
      EXPECT_LE(sgn * (q_T - (lim - sgn * f.params.qdd_limit_margin)), kPosTol) << "joint " << j;
      if (!stance[0]) {
        // The swing joint pulled past its limit sits on the tightened bound, and the
        // telemetry's flag says which one.
        EXPECT_EQ(qddAtBound(f.tasks, x)[static_cast<std::size_t>(j)], up ? 1 : -1)
            << "joint " << j;
        // Without the limits the swing joint accelerates towards the reference (past it).
        ControllerParams off = f.params;
        off.qdd_limit_horizon = 0;
        buildTasks(f.wi, off, f.tasks);
        WbcStack s_off;
        VecX x_off = VecX::Zero();
        s_off.solveS1(f.tasks, off, x_off, info);
        ASSERT_EQ(info.status, WbcStatus::kOk);
        EXPECT_GT(sgn * x_off[6 + j], 0) << "joint " << j;
      }
    }
  }
  // Far from the limits (near the nominal posture, moderate rates): wherever a joint is
  // further from q_lim - m than qd T + qdd_max T^2 / 2 its box is the plain one, and the
  // QP solution equals the one without the bounds (none of them is active).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Scalar T = f.params.qdd_limit_horizon, m = f.params.qdd_limit_margin;
  int plain = 0;
  for (int k = 0; k < 10; ++k) {
    f.in.q = f.params.q_nominal;
    for (int j = 0; j < kNj; ++j) f.in.q[j] += 0.05 * u(rng);
    for (int j = 0; j < kNj; ++j) f.in.qd[j] = 0.5 * u(rng);
    f.build(k % 2 ? std::array<bool, 4>{true, false, false, true}
                  : std::array<bool, 4>{true, true, true, true});
    for (int j = 0; j < kNj; ++j) {
      const Scalar reach = std::abs(f.in.qd[j]) * T + Scalar(0.5) * f.params.qdd_max * T * T;
      if (rc.q_max[j] - m - f.in.q[j] >= reach && f.in.q[j] - (rc.q_min[j] + m) >= reach) {
        ++plain;
        EXPECT_EQ(f.tasks.lb[6 + j], -f.params.qdd_max);
        EXPECT_EQ(f.tasks.ub[6 + j], f.params.qdd_max);
      }
    }
    WbcStack s_on, s_off;
    VecX x_on = VecX::Zero(), x_off = VecX::Zero();
    WbcSolveInfo i_on, i_off;
    s_on.solveS1(f.tasks, f.params, x_on, i_on);
    ControllerParams off = f.params;
    off.qdd_limit_horizon = 0;
    WbcTasks t_off;
    buildTasks(f.wi, off, t_off);
    s_off.solveS1(t_off, off, x_off, i_off);
    ASSERT_EQ(i_on.status, WbcStatus::kOk);
    ASSERT_EQ(i_off.status, WbcStatus::kOk);
    EXPECT_LT((x_on - x_off).norm(), kRelTol * (1 + x_off.norm())) << "state " << k;
  }
  EXPECT_GT(plain, 10);  // the check above ran (knees, mostly)
}

TEST(QddAtBound, NamesTheBoundEachJointSitsOn) {
  WbcTasks t;
  VecX x = VecX::Zero();
  for (int j = 0; j < kNj; ++j) {
    t.lb[6 + j] = -500;
    t.ub[6 + j] = 500;
  }
  x[6 + 0] = 499.9;               // inside
  x[6 + 1] = 500;                 // on the upper bound
  x[6 + 2] = -500 - 1e-9;         // on the lower bound, past it by round-off
  x[6 + 3] = -499.99;             // 0.01 inside: not on it
  t.lb[6 + 4] = t.ub[6 + 4] = 8;  // zero-width box (a range narrower than two margins)
  x[6 + 4] = 8;
  t.lb[6 + 5] = -80;  // tightened near a limit
  x[6 + 5] = -80;
  const auto at = qddAtBound(t, x);
  const std::array<int, kNj> want = {0, 1, -1, 0, 1, -1, 0, 0, 0, 0, 0, 0};
  for (std::size_t j = 0; j < at.size(); ++j) EXPECT_EQ(int(at[j]), want[j]) << "joint " << j;
}

// ---- torque rows (addition to eq. 4/10-12: the actuated rows of eq. 3 bounded inside the QP) ----

/// The rows are eq. 3's actuated rows: C_tau x + h_a equals tau = M_a qdd + h_a - J_a^T F
/// formed here from the model's full matrices, for random x on a perturbed state.
TEST_P(WbcStatic, TorqueRowsAreTheActuatedRowsOfEq3) {
  Fixture f(GetParam());
  ASSERT_NE(f.model, nullptr);
  const RobotConstants& rc = *f.model->constants;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  f.params.torque_limit_fraction = 0.9;
  for (int j = 0; j < kNj; ++j) f.wi.tau_max[j] = rc.tau_max[j];
  for (int k = 0; k < 5; ++k) {
    f.in.q = f.params.q_nominal;
    for (int j = 0; j < kNj; ++j) f.in.q[j] += 0.2 * u(rng);
    for (int j = 0; j < kNj; ++j) f.in.qd[j] = u(rng);
    f.build({true, true, true, true});
    ASSERT_EQ(f.tasks.n_tau_rows, kNtau);
    VecX x;
    for (int i = 0; i < kNx; ++i) x[i] = 10 * u(rng);
    VecJ tau_ref = f.dyn.M.block<kNj, kNv>(6, 0) * x.head<kNv>() + f.dyn.h.segment<kNj>(6);
    for (int i = 0; i < kNFeet; ++i)
      tau_ref -= f.dyn.W_J_foot[i].block<3, kNj>(0, 6).transpose() * x.segment<3>(kNv + 3 * i);
    const VecJ row = f.tasks.C_tau * x;
    const VecJ h_a = f.dyn.h.segment<kNj>(6);
    EXPECT_LT((row + h_a - tau_ref).norm(), kRelTol * (1 + tau_ref.norm())) << "state " << k;
    for (int j = 0; j < kNj; ++j) {  // bounds: +-0.9 tau_max - h_a
      EXPECT_NEAR(f.tasks.tau_hi[j] + h_a[j], 0.9 * rc.tau_max[j], kRelTol * rc.tau_max[j]);
      EXPECT_NEAR(f.tasks.tau_lo[j] + h_a[j], -0.9 * rc.tau_max[j], kRelTol * rc.tau_max[j]);
    }
  }
  // Off (fraction 0) or without effort limits (+inf, the WbcInput default): no rows.
  f.params.torque_limit_fraction = 0;
  f.build({true, true, true, true});
  EXPECT_EQ(f.tasks.n_tau_rows, 0);
  f.params.torque_limit_fraction = 0.9;
  f.wi.tau_max.setConstant(std::numeric_limits<Scalar>::infinity());
  f.build({true, true, true, true});
  EXPECT_EQ(f.tasks.n_tau_rows, 0);
}

/// A trot stance asked for a large postural motion: without the rows the inverse-dynamics
/// torques exceed the effort limit (the drives would clip them and eq. 4 would no longer
/// hold); with them every torque is within +-fraction tau_max, eq. 4 still holds and
/// the forces stay in the friction pyramids.
TEST_P(WbcStatic, TorqueRowsKeepTheCommandedTorquesWithinTheLimit) {
  Fixture f(GetParam());
  ASSERT_NE(f.model, nullptr);
  const RobotConstants& rc = *f.model->constants;
  const Scalar frac = 0.95;
  const std::array<bool, 4> stance = {true, false, false, true};
  f.build(stance);
  for (int i = 0; i < kNFeet; ++i)  // stance legs asked to fold 0.5 rad, swing legs to swing
    for (int a = 1; a < 3; ++a) f.wi.q_des[3 * i + a] += (stance[i] ? 0.5 : -0.8);
  ControllerParams off = f.params;
  off.torque_limit_fraction = 0;
  buildTasks(f.wi, off, f.tasks);
  WbcStack s_off;
  VecX x_off = VecX::Zero();
  WbcSolveInfo info;
  s_off.solveS1(f.tasks, off, x_off, info);
  ASSERT_EQ(info.status, WbcStatus::kOk);
  EXPECT_FALSE(info.torque_rows);
  const VecJ tau_off = inverseDynamicsTorques(f.dyn, x_off);
  int over = 0;
  for (int j = 0; j < kNj; ++j) over += std::abs(tau_off[j]) > frac * rc.tau_max[j] ? 1 : 0;
  ASSERT_GT(over, 0) << "the case must exceed the limit without the rows";

  f.params.torque_limit_fraction = frac;
  for (int j = 0; j < kNj; ++j) f.wi.tau_max[j] = rc.tau_max[j];
  buildTasks(f.wi, f.params, f.tasks);
  WbcStack s_on;
  VecX x = VecX::Zero();
  s_on.solveS1(f.tasks, f.params, x, info);
  ASSERT_EQ(info.status, WbcStatus::kOk);
  EXPECT_TRUE(info.torque_rows);
  EXPECT_FALSE(info.torque_rows_dropped);
  const VecJ tau = inverseDynamicsTorques(f.dyn, x);
  // The solver works in double; x is rounded to Scalar on the way out, so the float build
  // meets each bound to its own rounding (~1e-7 relative), the double build to 1e-6.
  const double rel = std::max(1e-6, 64.0 * std::numeric_limits<Scalar>::epsilon());
  for (int j = 0; j < kNj; ++j)
    EXPECT_LE(std::abs(tau[j]), frac * rc.tau_max[j] * (1 + rel) + rel) << "joint " << j;
  const Eigen::Matrix<Scalar, kNeqDyn, 1> r_dyn = f.tasks.A_dyn * x - f.tasks.b_dyn;
  EXPECT_LT(r_dyn.norm(), 1e-6 * (1 + f.tasks.b_dyn.norm()));  // eq. 4
  for (int i = 0; i < kNFeet; ++i) {
    const Vec3 F = x.segment<3>(kNv + 3 * i);
    if (!stance[i]) {
      EXPECT_EQ(F.norm(), 0);
      continue;
    }
    EXPECT_GE(F.z(), f.params.f_min_z - rel * (1 + F.z()));
    const double cone = 0.7071067811865476 * f.params.friction_mu * F.z();  // eq. 10
    EXPECT_LE(std::abs(F.x()), cone + rel * (1 + F.z()));
    EXPECT_LE(std::abs(F.y()), cone + rel * (1 + F.z()));
  }
  // S3 keeps the same bound.
  WbcStack s3;
  VecX x3 = VecX::Zero();
  s3.solveS3(f.tasks, f.params, x3, info);
  ASSERT_NE(info.status, WbcStatus::kFailed);
  EXPECT_TRUE(info.torque_rows);
  const VecJ tau3 = inverseDynamicsTorques(f.dyn, x3);
  for (int j = 0; j < kNj; ++j)
    EXPECT_LE(std::abs(tau3[j]), frac * rc.tau_max[j] * (1 + rel) + rel) << "S3 joint " << j;
}

/// Near the nominal stance nothing approaches the limit: the rows change nothing.
TEST_P(WbcStatic, TorqueRowsInactiveChangeNothing) {
  Fixture f(GetParam());
  ASSERT_NE(f.model, nullptr);
  const RobotConstants& rc = *f.model->constants;
  for (const auto& stance : {std::array<bool, 4>{true, true, true, true},
                             std::array<bool, 4>{true, false, false, true}}) {
    f.params.torque_limit_fraction = 0;
    f.build(stance);
    WbcStack s_off, s_on;
    VecX x_off = VecX::Zero(), x_on = VecX::Zero();
    WbcSolveInfo info;
    s_off.solveS1(f.tasks, f.params, x_off, info);
    ASSERT_EQ(info.status, WbcStatus::kOk);
    f.params.torque_limit_fraction = 0.95;
    for (int j = 0; j < kNj; ++j) f.wi.tau_max[j] = rc.tau_max[j];
    buildTasks(f.wi, f.params, f.tasks);
    s_on.solveS1(f.tasks, f.params, x_on, info);
    ASSERT_EQ(info.status, WbcStatus::kOk);
    EXPECT_TRUE(info.torque_rows);
    EXPECT_LT((x_on - x_off).norm(), kRelTol * (1 + x_off.norm()));
    f.wi.tau_max.setConstant(std::numeric_limits<Scalar>::infinity());
  }
}

/// Effort limits no solution can meet (1e-3 N m with every joint's qdd pinned): the QP
/// with the rows is infeasible, the solver falls back to the paper's problem and says so.
TEST_P(WbcStatic, TorqueRowsInfeasibleFallBackToThePaperQp) {
  Fixture f(GetParam());
  ASSERT_NE(f.model, nullptr);
  f.params.torque_limit_fraction = 1.0;
  for (int j = 0; j < kNj; ++j) {
    f.wi.q_min[j] = f.in.q[j];  // range 0 < 2 margin: qdd pinned (lb = ub)
    f.wi.q_max[j] = f.in.q[j];
  }
  f.wi.tau_max.setConstant(1e-3);
  f.build({true, true, true, true});
  WbcStack s_on, s_ref;
  VecX x = VecX::Zero(), x_ref = VecX::Zero();
  WbcSolveInfo info, info_ref;
  s_on.solveS1(f.tasks, f.params, x, info);
  ASSERT_EQ(info.status, WbcStatus::kOk);
  EXPECT_TRUE(info.torque_rows);
  EXPECT_TRUE(info.torque_rows_dropped);
  ControllerParams off = f.params;
  off.torque_limit_fraction = 0;
  WbcTasks t_off;
  buildTasks(f.wi, off, t_off);
  s_ref.solveS1(t_off, off, x_ref, info_ref);
  ASSERT_EQ(info_ref.status, WbcStatus::kOk);
  EXPECT_LT((x - x_ref).norm(), kRelTol * (1 + x_ref.norm()));
  WbcStack s3;
  s3.solveS3(f.tasks, f.params, x, info);
  EXPECT_NE(info.status, WbcStatus::kFailed);
  EXPECT_TRUE(info.torque_rows_dropped);
}

TEST_P(WbcStatic, TorqueRowsInfeasibleWithABudgetConvergeOverTicks) {
  // A step budget (14, the one measured in tests/timing/README.md "Deterministic figures") on the
  // same static problem: the first solves are budget-limited (kPartial), the continuation across
  // solves must reach the infeasibility of the torque rows and the paper QP's optimum, as the
  // unbounded solve does in one go.
  Fixture f(GetParam());
  ASSERT_NE(f.model, nullptr);
  f.params.torque_limit_fraction = 1.0;
  for (int j = 0; j < kNj; ++j) {
    f.wi.q_min[j] = f.in.q[j];
    f.wi.q_max[j] = f.in.q[j];
  }
  f.wi.tau_max.setConstant(1e-3);
  f.build({true, true, true, true});
  WbcStack s_ref, s_budget;
  VecX x_ref = VecX::Zero(), x = VecX::Zero();
  WbcSolveInfo info_ref, info;
  s_ref.solveS1(f.tasks, f.params, x_ref, info_ref);
  ASSERT_EQ(info_ref.status, WbcStatus::kOk);
  ControllerParams p = f.params;
  p.qp_step_budget = 14;
  int partial = 0;
  for (int tick = 0; tick < 20; ++tick) {
    s_budget.solveS1(f.tasks, p, x, info);
    if (info.status != WbcStatus::kPartial) break;
    ++partial;
  }
  EXPECT_GT(partial, 0);  // the budget really cut the solve
  ASSERT_EQ(info.status, WbcStatus::kOk) << "after " << partial << " budget-limited solves";
  EXPECT_TRUE(info.torque_rows_dropped);
  EXPECT_LT((x - x_ref).norm(), kRelTol * (1 + x_ref.norm()));
}

INSTANTIATE_TEST_SUITE_P(Robots, WbcStatic, ::testing::Values("hyq", "anymal"));

}  // namespace
}  // namespace wbc
