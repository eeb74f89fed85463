// firmware/stand — the stand-in controller and stand-up phase: joint PD to the
// nominal posture plus the joint torques that hold the trunk's weight on the
// four feet, ramped smoothly from the posture the robot is in.
//
// Room: firmware core (reached by the tick). Eigen + std only, fixed-size, no
// heap, no exceptions. Plain inputs and outputs; the caller owns the I/O.
//
// Weight compensation (all four feet assumed on the ground):
//   at rest the floating-base dynamics reduce to  g(q) = S^T tau + sum_i J_i^T F_i
//   (g: generalized gravity of the generated model, J_i: foot Jacobian in W,
//   F_i: ground force on foot i in W). The 6 base rows give
//   g_b = A F with A = [J_1b^T .. J_4b^T] (6x12); F is the weighted least-norm
//   solution F = W^-1 A^T (A W^-1 A^T)^-1 g_b (tangential components weighted
//   by `tangential_weight` so the weight is carried mostly by normal forces),
//   and the joint rows give tau_wc = g_j - sum_i J_ij^T F_i.
//   Plain g_j would ignore that the legs carry the trunk: it is not enough.
// Output torque law (applied by the joint drivers, hal.hpp):
//   tau = s * tau_wc + kp (q_ref - q) + kd (qd_ref - qd),
//   q_ref = q_start + s (q_nominal - q_start), s = smoothstep((t - t_start) / T_ramp).
#pragma once

#include "common/types.hpp"
#include "model/robot_model.hpp"

namespace wbc::stand {

/// Tunables. Units in each field.
struct StandParams {
  VecJ q_nominal = VecJ::Zero();    ///< nominal joint posture [rad]
  VecJ kp = VecJ::Zero();           ///< joint stiffness [N m/rad], >= 0
  VecJ kd = VecJ::Zero();           ///< joint damping [N m s/rad], >= 0
  Scalar ramp_duration = 2.0;       ///< time to blend from the start posture to nominal [s], > 0
  bool weight_compensation = true;  ///< add the four-feet weight-holding torques
  Scalar tangential_weight = 10.0;  ///< cost weight of tangential vs normal foot force [-], >= 1
};

/// Measurements the controller uses (all from the HAL; no ground truth).
struct StandInput {
  Scalar t = 0;                   ///< time [s]
  VecJ q = VecJ::Zero();          ///< joint angles [rad]
  VecJ qd = VecJ::Zero();         ///< joint rates [rad/s]
  Quat W_q_B = Quat::Identity();  ///< base orientation from the IMU, B -> W
};

/// Per-joint actuation for the drivers (torque law in the header comment).
struct StandOutput {
  VecJ tau_ff = VecJ::Zero();  ///< feed-forward torque (ramped weight compensation) [N m]
  VecJ q_ref = VecJ::Zero();   ///< position reference [rad]
  VecJ qd_ref = VecJ::Zero();  ///< rate reference [rad/s]
  VecJ kp = VecJ::Zero();      ///< [N m/rad]
  VecJ kd = VecJ::Zero();      ///< [N m s/rad]
  Scalar progress = 0;         ///< ramp progress s in [0, 1] [-]
  /// planned ground force on each foot in W [N]
  std::array<Vec3, kNFeet> W_f_foot = zeroArray<Vec3, kNFeet>();
  bool ok = false;  ///< false: non-finite input or model output; outputs zeroed
};

class StandController {
 public:
  /// Checks the parameters; false (and unusable) if any is invalid or non-finite.
  bool configure(const RobotModel& model, const StandParams& params);
  /// Starts a ramp from `q_start` [rad] at time `t_start` [s].
  void reset(const VecJ& q_start, Scalar t_start);
  /// One tick. Allocation-free.
  void update(const StandInput& in, StandOutput& out);

  const StandParams& params() const { return params_; }

 private:
  const RobotModel* model_ = nullptr;
  StandParams params_{};
  VecJ q_start_ = VecJ::Zero();
  Scalar t_start_ = 0;
  ModelInput min_{};
  ModelKinematics kin_{};
  ModelDynamics dyn_{};
};

}  // namespace wbc::stand
