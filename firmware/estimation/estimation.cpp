#include "estimation/estimation.hpp"

#include <Eigen/LU>

#include "common/rotation.hpp"

namespace wbc {

void updateBaseState(const Quat& W_q_B_imu, const Vec3& B_omega_gyro, const ModelKinematics& kin,
                     const std::array<bool, kNFeet>& stance, BaseState& s) {
  s.W_q_B = W_q_B_imu.normalized();
  s.W_R_B = s.W_q_B.toRotationMatrix();
  s.rpy = rpyFromRotation(s.W_R_B);
  s.yaw = headingYaw(s.W_R_B);
  s.W_R_H = rotZ(s.yaw);
  s.H_R_B = s.W_R_H.transpose() * s.W_R_B;
  s.B_omega_B = B_omega_gyro;
  s.W_omega_B = s.W_R_B * B_omega_gyro;
  Scalar sum_z = 0;
  int n = 0;
  for (int i = 0; i < kNFeet; ++i) {
    s.H_p_foot[i] = s.H_R_B * kin.B_p_foot[i];  // eq. 16
    if (stance[i]) {
      sum_z += s.H_p_foot[i].z();
      ++n;
    }
  }
  if (n > 0) {
    s.height = -sum_z / Scalar(n);  // eq. 17
    s.height_valid = true;
  }
}

void updateKinematicVelocity(const ModelKinematics& kin, const VecJ& qd,
                             const std::array<bool, kNFeet>& stance, BaseState& s) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (int i = 0; i < kNFeet; ++i) {
    if (!stance[i]) continue;
    // A foot at rest in the world: 0 = v_B + omega x p + W_R_B J_leg qd_leg.
    const Vec3 W_v_rel = s.W_R_B * (kin.B_J_leg[i] * qd.template segment<3>(3 * i));
    sum -= W_v_rel + s.W_omega_B.cross(kin.W_p_foot[i]);
    ++n;
  }
  if (n > 0) s.H_v_kin = s.W_R_H.transpose() * (sum / Scalar(n));
}

void estimateContacts(const ModelDynamics& dyn, const VecJ& tau_measured, const Vec3& W_n_terrain,
                      Scalar threshold, ContactEstimate& out, const VecV* vdot) {
  for (int i = 0; i < kNFeet; ++i) {
    const int c = 6 + kJointsPerLeg * i;
    const Mat3 J = dyn.W_J_foot[i].template block<3, 3>(0, c);
    Vec3 r = tau_measured.template segment<3>(kJointsPerLeg * i) - dyn.h.template segment<3>(c);
    // eq. 18: J^T F = h_i - tau_i, the leg rows of eq. 3 (M vdot + h = S^T tau + J^T F) with
    // vdot neglected (footnote 12), or with M_i vdot kept when the measured vdot is given.
    if (vdot != nullptr) r -= dyn.M.template block<3, kNv>(c, 0) * (*vdot);
    Eigen::PartialPivLU<Mat3> lu(J.transpose());
    const Scalar det = J.determinant();
    Vec3 F = Vec3::Zero();
    if (std::abs(det) > Scalar(1e-9)) F = -lu.solve(r);
    out.W_F_foot[i] = F;
    out.normal_force[i] = F.dot(W_n_terrain);
    out.contact[i] = out.normal_force[i] > threshold;
  }
}

bool MeasuredAcceleration::update(const VecJ& qd, const Vec3& W_omega_B, const Vec3& W_a_B,
                                  int window, Scalar dt, VecV& vdot) {
  head_ = (head_ + 1) % (kMaxWindow + 1);
  VecV& now = hist_[static_cast<std::size_t>(head_)];
  now.head<3>() = W_a_B;
  now.segment<3>(3) = W_omega_B;
  now.tail<kNj>() = qd;
  if (count_ < kMaxWindow + 1) ++count_;
  if (window < 1 || window > kMaxWindow || count_ <= window || dt <= 0) return false;
  const VecV& old =
      hist_[static_cast<std::size_t>((head_ + kMaxWindow + 1 - window) % (kMaxWindow + 1))];
  const Scalar inv_t = Scalar(1) / (Scalar(window) * dt);
  vdot.tail<kNv - 3>() = (now.tail<kNv - 3>() - old.tail<kNv - 3>()) * inv_t;
  Vec3 a = Vec3::Zero();
  for (int k = 0; k < window; ++k)
    a += hist_[static_cast<std::size_t>((head_ + kMaxWindow + 1 - k) % (kMaxWindow + 1))].head<3>();
  vdot.head<3>() = a / Scalar(window);
  return true;
}

}  // namespace wbc
