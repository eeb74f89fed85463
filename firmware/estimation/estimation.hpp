// firmware/estimation — what the controller knows about its own state (paper §2.4).
//
// Room: firmware core (tick path). Only measured quantities come in: the IMU
// orientation and gyro, joint encoders (through the model kinematics) and joint
// torques. There is no base position or velocity estimate, by design (§2.4.1).
#pragma once

#include <array>

#include "common/types.hpp"
#include "model/robot_model.hpp"

namespace wbc {

/// Base orientation, horizontal frame and base height (§2.4.1, eq. 16-17).
struct BaseState {
  Mat3 W_R_B = Mat3::Identity();  ///< base orientation from the IMU
  Quat W_q_B = Quat::Identity();  ///< same, as a quaternion (w, x, y, z)
  Vec3 rpy = Vec3::Zero();        ///< roll, pitch, yaw of W_R_B [rad]
  Scalar yaw = 0;                 ///< yaw of H (base heading) [rad]
  Mat3 W_R_H = Mat3::Identity();  ///< H -> W, a rotation about z by yaw
  Mat3 H_R_B = Mat3::Identity();  ///< B -> H, roll and pitch only
  Vec3 W_omega_B = Vec3::Zero();  ///< base angular velocity in W [rad/s]
  Vec3 B_omega_B = Vec3::Zero();  ///< base angular velocity in B (gyro) [rad/s]
  std::array<Vec3, kNFeet> H_p_foot =
      zeroArray<Vec3, kNFeet>();  ///< feet in H from the base origin, eq. 16 [m]
  Scalar height = 0;              ///< base height above the stance feet, eq. 17 [m]
  /// Base velocity in H from the stance legs' kinematics, -(W_R_B J_leg qd + omega x p_foot)
  /// averaged over the stance feet [m/s]. Instantaneous (no integration, no drift); used only
  /// by the foothold velocity correction, never as a CoM or base-velocity task.
  Vec3 H_v_kin = Vec3::Zero();
  bool height_valid = false;  ///< false when no foot was in stance
};

/// Orientation and angular velocity from the IMU, and the base height of eq. 17
/// from the feet in `stance` (kinematics must be computed at the IMU orientation).
/// Keeps the previous height when no foot is in stance.
void updateBaseState(const Quat& W_q_B_imu, const Vec3& B_omega_gyro, const ModelKinematics& kin,
                     const std::array<bool, kNFeet>& stance, BaseState& state);

/// Fills state.H_v_kin from the joint rates `qd` [rad/s] (state and kin as above).
void updateKinematicVelocity(const ModelKinematics& kin, const VecJ& qd,
                             const std::array<bool, kNFeet>& stance, BaseState& state);

/// Contact estimation from joint torques (eq. 18) with a threshold along the
/// terrain normal (§2.4.3, §4.3).
struct ContactEstimate {
  std::array<Vec3, kNFeet> W_F_foot =
      zeroArray<Vec3, kNFeet>();  ///< estimated ground reaction force on each foot, in W [N]
  std::array<Scalar, kNFeet> normal_force{};  ///< W_F_foot . n [N]
  std::array<bool, kNFeet> contact{};         ///< normal_force > threshold
};

/// F_i = -J_i^-T (tau_i - h_i) (eq. 18): J_i is the leg's 3x3 block of the foot
/// Jacobian in W, h_i the leg's rows of the bias h; acceleration terms are neglected
/// as the paper does (footnote 12), unless `vdot` is given: then the leg's rows of eq. 3
/// keep their inertial term, F_i = -J_i^-T (tau_i - h_i - M_i vdot) with M_i the leg's rows
/// of M (MeasuredAcceleration below). A leg whose Jacobian is singular reports zero force.
/// `W_n_terrain` is the unit terrain normal in W; `threshold` in N.
void estimateContacts(const ModelDynamics& dyn, const VecJ& tau_measured, const Vec3& W_n_terrain,
                      Scalar threshold, ContactEstimate& out, const VecV* vdot = nullptr);

/// Generalized acceleration (W_a_B, W_omegadot_B, qdd) from measurements only, for eq. 18's
/// inertial term: the joint and base angular accelerations by differencing the joint rates
/// and the gyro over `window` ticks, the base linear acceleration from the accelerometer
/// (specific force rotated into W, plus gravity; the IMU's offset from the base origin is
/// neglected) averaged over the same ticks. Fixed ring, no allocation.
class MeasuredAcceleration {
 public:
  static constexpr int kMaxWindow = 8;  ///< longest differencing window [ticks]

  void reset() { count_ = 0; }
  /// Pushes this tick's sample; `vdot` [m/s^2, rad/s^2] is valid (returns true) once
  /// `window` (1..kMaxWindow) earlier samples are held.
  bool update(const VecJ& qd, const Vec3& W_omega_B, const Vec3& W_a_B, int window, Scalar dt,
              VecV& vdot);

 private:
  std::array<VecV, kMaxWindow + 1> hist_ = zeroArray<VecV, kMaxWindow + 1>();
  int head_ = 0;   ///< index of the newest sample
  int count_ = 0;  ///< samples held [-]
};

}  // namespace wbc
