#include "wbc/tasks.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "common/rotation.hpp"

namespace wbc {

void jointQddBounds(Scalar q, Scalar qd, Scalar q_min, Scalar q_max, Scalar qdd_max, Scalar margin,
                    Scalar T, Scalar& lb, Scalar& ub) {
  lb = -qdd_max;
  ub = qdd_max;
  if (!(T > 0)) return;
  const Scalar lo = q_min + margin, hi = q_max - margin;
  const Scalar k = Scalar(2) / (T * T);
  const Scalar drift = q + qd * T;  // where the joint is after T at qdd = 0
  const auto clamp = [qdd_max](Scalar a) { return std::fmin(qdd_max, std::fmax(-qdd_max, a)); };
  if (lo > hi) {  // range narrower than 2 margin: aim at its middle
    lb = ub = clamp(k * (Scalar(0.5) * (lo + hi) - drift));
    return;
  }
  // +-inf limits give +-inf here and the plain box after the clamp. hi - drift >=
  // lo - drift and the clamp is monotone, so lb <= ub.
  ub = clamp(k * (hi - drift));
  lb = clamp(k * (lo - drift));
}

std::array<std::int8_t, kNj> qddAtBound(const WbcTasks& t, const VecX& x) {
  std::array<std::int8_t, kNj> at{};
  for (int j = 0; j < kNj; ++j) {
    const Scalar v = x[6 + j], lo = t.lb[6 + j], hi = t.ub[6 + j];
    const Scalar tol_lo = Scalar(1e-6) * (1 + std::abs(lo));
    const Scalar tol_hi = Scalar(1e-6) * (1 + std::abs(hi));
    at[static_cast<std::size_t>(j)] = v >= hi - tol_hi ? 1 : (v <= lo + tol_lo ? -1 : 0);
  }
  return at;
}

namespace {

void buildTorqueRows(const ModelDynamics& d, const VecJ& tau_max, Scalar fraction, WbcTasks& t) {
  t.n_tau_rows = 0;
  if (!(fraction > 0) || !tau_max.allFinite()) return;
  // tau = M_a qdd + h_a - sum_i J_i,a^T F_i (eq. 3, actuated rows), as rows of x = [qdd; F].
  // J_i,a^T has non-zeros only in leg i's three joint rows, so the F block is 3 x 3 per leg;
  // the other F blocks are zero from WbcTasks' construction and never written.
  t.C_tau.template leftCols<kNv>() = d.M.template block<kNj, kNv>(6, 0);
  for (int i = 0; i < kNFeet; ++i)
    t.C_tau.template block<3, 3>(3 * i, kNv + 3 * i) =
        -d.W_J_foot[i].template block<3, 3>(0, 6 + 3 * i).transpose();
  const VecJ h_a = d.h.template segment<kNj>(6);
  t.tau_hi = fraction * tau_max - h_a;
  t.tau_lo = -fraction * tau_max - h_a;
  t.n_tau_rows = kNtau;
}

}  // namespace

void buildTasks(const WbcInput& in, const ControllerParams& p, WbcTasks& t) {
  const ModelDynamics& d = *in.dyn;
  const BaseState& base = *in.base;
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

  // ---- contact tasks, eq. 7: xdd_r = -Jdot v (zero foot acceleration, no feedback) ----
  t.A_contact.setZero();
  t.n_contact_rows = 0;
  for (int i = 0; i < kNFeet; ++i) {
    if (!in.stance[i]) continue;
    t.A_contact.template block<3, kNv>(t.n_contact_rows, 0) = d.W_J_foot[i];
    t.b_contact.template segment<3>(t.n_contact_rows) = -d.W_Jdv_foot[i];
    t.n_contact_rows += 3;
  }

  // ---- trunk orientation task, eq. 8 with the error of footnote 8 ----
  // J_bl = [0 I 0] is constant for v in W axes, so Jdot_bl v = 0.
  t.e_orientation = quaternionError(base.W_q_B, in.W_q_B_des);
  t.b_orientation = in.W_omegadot_des - p.kp_orientation.cwiseProduct(t.e_orientation) +
                    p.kd_orientation.cwiseProduct(in.W_omega_des - base.W_omega_B);

  // ---- postural task, eq. 9, gains scheduled on swing/stance (§5) ----
  // The paper prints "- K_D (qd_d - qd)"; the damping must oppose the rate error, so +.
  for (int i = 0; i < kNFeet; ++i) {
    const LegGains& g = in.stance[i] ? p.stance_gains : p.swing_gains;
    const Vec3 e = in.q_des.template segment<3>(3 * i) - in.q.template segment<3>(3 * i);
    const Vec3 ed = in.qd_des.template segment<3>(3 * i) - in.qd.template segment<3>(3 * i);
    Vec3 a = g.kp.cwiseProduct(e) + g.kd.cwiseProduct(ed);
    if (p.posture_inertia_scaling && !in.stance[i]) {
      // App. A (A3) for the swing legs (§4.1, §5): qdd_r = M_leg^-1 tau_r, so the swing
      // gains act as joint stiffness [N m/rad] and damping [N m s/rad].
      const Mat3 M_leg = d.M.template block<3, 3>(6 + 3 * i, 6 + 3 * i);
      a = M_leg.llt().solve(a);
    }
    t.b_posture.template segment<3>(3 * i) = a;
  }

  // ---- C_fb, eq. 4: M_fb qdd - J_c,fb^T F = -h_fb ----
  t.A_dyn.template block<6, kNv>(0, 0) = d.M.template block<6, kNv>(0, 0);
  for (int i = 0; i < kNFeet; ++i)
    t.A_dyn.template block<6, 3>(0, kNv + 3 * i) =
        -d.W_J_foot[i].template block<3, 6>(0, 0).transpose();
  t.b_dyn = -d.h.template head<6>();

  // ---- C_fc, eq. 10: |F_t| <= (sqrt(2)/2) mu F_n, as a 4-sided pyramid ----
  const Vec3 n = in.W_n_terrain.normalized();
  Vec3 t1 = Vec3::UnitX() - n.x() * n;  // tangent closest to x of W
  if (t1.norm() < Scalar(1e-6)) t1 = Vec3::UnitY() - n.y() * n;
  t1.normalize();
  const Vec3 t2 = n.cross(t1);
  const Scalar mu_p = Scalar(0.7071067811865476) * in.friction_mu;
  t.C_fric.setZero();
  for (int i = 0; i < kNFeet; ++i) {
    const int r = 4 * i, c = kNv + 3 * i;
    t.C_fric.template block<1, 3>(r + 0, c) = (t1 - mu_p * n).transpose();
    t.C_fric.template block<1, 3>(r + 1, c) = (-t1 - mu_p * n).transpose();
    t.C_fric.template block<1, 3>(r + 2, c) = (t2 - mu_p * n).transpose();
    t.C_fric.template block<1, 3>(r + 3, c) = (-t2 - mu_p * n).transpose();
    // Rows of an unloaded foot (F fixed at 0) are dropped (+-inf): they would be
    // 0 <= 0, degenerate and useless.
    const bool loaded = in.stance[i] && in.load_scale[i] > 0;
    for (int k = 0; k < 4; ++k) {
      t.c_lo[r + k] = -kInf;
      t.c_hi[r + k] = loaded ? Scalar(0) : kInf;
    }
  }

  // ---- C_qdd (eq. 12) and C_Fc (eq. 11), with the loading ramp of §4.2 ----
  t.lb.template head<6>().setConstant(-p.base_acc_max);
  t.ub.template head<6>().setConstant(p.base_acc_max);
  // Eq. 12 per joint, tightened near the joint limits (jointQddBounds: an addition to the
  // paper, whose QP knows nothing of joint ranges, so a stance leg stretched by a late
  // touch-down would run into its limit and trip the safety into damping). The limits are
  // in.q_min / q_max: the URDF's, the knees kept off the straight leg (gait/joint_range.hpp).
  for (int j = 0; j < kNj; ++j)
    jointQddBounds(in.q[j], in.qd[j], in.q_min[j], in.q_max[j], p.qdd_max, p.qdd_limit_margin,
                   p.qdd_limit_horizon, t.lb[6 + j], t.ub[6 + j]);
  for (int i = 0; i < kNFeet; ++i) {
    const int c = kNv + 3 * i;
    const Scalar s =
        in.stance[i] ? std::fmax(Scalar(0), std::fmin(Scalar(1), in.load_scale[i])) : Scalar(0);
    const Scalar fxy = s > 0 ? p.f_max_xy : Scalar(0);
    t.lb[c + 0] = -fxy;
    t.ub[c + 0] = fxy;
    t.lb[c + 1] = -fxy;
    t.ub[c + 1] = fxy;
    // §6: a minimum load kept on a leg whose diagonal partner is swinging drives the CoM
    // away from the edge of the support triangle (never above the upper bound).
    t.ub[c + 2] = std::fmax(s * p.f_min_z, s * p.f_max_z);
    t.lb[c + 2] = std::fmin(t.ub[c + 2], std::fmax(s * p.f_min_z, in.min_load[i]));
  }

  // ---- torque limits (addition to eq. 4/10-12; the paper's QP has no torque rows) ----
  // Without them the drives clip an unconstrained solution (40 N m ANYmal drives on rough
  // ground: 4-6 joints at once), and the clipped torques no longer satisfy eq. 4.
  buildTorqueRows(d, in.tau_max, p.torque_limit_fraction, t);
}

VecJ inverseDynamicsTorques(const ModelDynamics& d, const VecX& x) {
  VecJ tau =
      d.M.template block<kNj, kNv>(6, 0) * x.template head<kNv>() + d.h.template segment<kNj>(6);
  for (int i = 0; i < kNFeet; ++i)
    tau -=
        d.W_J_foot[i].template block<3, kNj>(0, 6).transpose() * x.template segment<3>(kNv + 3 * i);
  return tau;
}

TaskResiduals taskResiduals(const WbcTasks& t, const VecX& x) {
  TaskResiduals r;
  const auto qdd = x.template head<kNv>();
  if (t.n_contact_rows > 0) {
    const Eigen::Matrix<Scalar, 3 * kNFeet, 1> e = t.A_contact * qdd - t.b_contact;
    Scalar sq = 0;
    for (int k = 0; k < t.n_contact_rows; ++k) sq += e[k] * e[k];
    r.contact = std::sqrt(sq);
  }
  r.orientation = (qdd.template segment<3>(3) - t.b_orientation).norm();
  r.posture = (qdd.template segment<kNj>(6) - t.b_posture).norm();
  return r;
}

}  // namespace wbc
