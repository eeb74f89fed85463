// firmware/controller — one control tick of the locomotion framework (DESIGN.md
// "One control tick"): estimation, model, walking pattern generator, whole-body
// QP (S1 or S3), torques, safety and the mode machine.
//
// Room: firmware core (tick path). Only what a robot measures comes in
// (hal::SensorData: encoders, joint torques, IMU) plus the operator command; a
// hal::ActuatorCommand goes out. No heap, no exceptions, bounded work per tick:
// every loop has a compile-time bound and the QP an iteration limit.
//
// Modes:  kIdle --StandUp--> kStandUp --(ramp done)--> kActive --StandDown--> kStandDown
//         --(ramp done)--> kDamping.  Any fault -> kDamping (latched; leaving it is an
//         explicit StandUp request once the fault is gone). Damp request -> kDamping.
#pragma once

#include <array>
#include <cstdint>

#include "common/command.hpp"
#include "controller/command_shaper.hpp"
#include "controller/params.hpp"
#include "controller/qp_health.hpp"
#include "estimation/estimation.hpp"
#include "estimation/terrain_estimator.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "hal/hal.hpp"
#include "model/robot_model.hpp"
#include "stand/stand_controller.hpp"
#include "wbc/tasks.hpp"
#include "wbc/wbc_solver.hpp"

namespace wbc {

enum class Mode : std::uint8_t { kIdle = 0, kStandUp, kActive, kStandDown, kDamping };
const char* toString(Mode m);

/// Fault bits (latched until the next StandUp request clears them).
namespace fault {
inline constexpr std::uint32_t kNone = 0;
inline constexpr std::uint32_t kSensorNotFinite = 1u << 0;  ///< NaN/inf in joint or IMU data
inline constexpr std::uint32_t kSensorStale = 1u << 1;      ///< joint/IMU data too old or flagged
inline constexpr std::uint32_t kQpFailure = 1u << 2;  ///< QP failed / unconverged (qp_health.hpp)
inline constexpr std::uint32_t kOutputNotFinite = 1u << 3;  ///< NaN in the torques
inline constexpr std::uint32_t kJointLimit = 1u << 4;       ///< joint beyond limit + margin
inline constexpr std::uint32_t kTorqueLimit = 1u << 5;  ///< torques clipped for torque_limit_time
inline constexpr std::uint32_t kTilt = 1u << 6;         ///< trunk tilt past tilt_limit
inline constexpr std::uint32_t kCommandTimeout = 1u << 7;  ///< operator silent (stand down)
inline constexpr std::uint32_t kNotConfigured = 1u << 8;   ///< tick before configure()
}  // namespace fault

/// Per-stage CPU time of the last tick [ns] (DESIGN.md stages). Zeroed at the start
/// of every tick: a stage that did not run reads 0 (not the last tick that ran it).
struct StageTimes {
  std::int64_t estimation = 0, model = 0, gait = 0, qp_build = 0, qp_solve = 0, torques = 0,
               total = 0;
  bool wbc = false;  ///< the whole-body path (gait, QP build/solve, torques) ran this tick
};

/// Everything worth logging about one tick. Plain data.
struct ControllerTelemetry {
  Mode mode = Mode::kIdle;
  std::uint32_t faults = 0;
  Gait gait = Gait::kStand;
  Scalar phase = 0;
  std::array<LegState, kNFeet> leg_state{};
  std::array<bool, kNFeet> stance{};
  std::array<bool, kNFeet> contact{};                           ///< haptic estimate (eq. 18)
  std::array<Scalar, kNFeet> normal_force{};                    ///< estimated [N]
  std::array<Vec3, kNFeet> W_F_qp = zeroArray<Vec3, kNFeet>();  ///< QP contact forces [N]
  VecJ qdd_qp = VecJ::Zero();  ///< the applied QP solution's joint accelerations [rad/s^2]
  /// Each of qdd_qp on its eq. 12 box of this tick (wbc::qddAtBound): -1 lower, +1 upper, 0
  /// inside. On a tick whose QP result is not used (failed, partial) qdd_qp is the held
  /// solution of an earlier tick, read against this tick's box.
  std::array<std::int8_t, kNj> qdd_at_bound{};
  std::array<Vec3, kNFeet> W_p_foot_des =
      zeroArray<Vec3, kNFeet>();  ///< foot references rel. to the base, in W [m]
  std::array<Vec3, kNFeet> W_p_foot =
      zeroArray<Vec3, kNFeet>();  ///< measured feet rel. to the base, in W [m]
  Vec3 rpy = Vec3::Zero();        ///< measured base roll/pitch/yaw [rad]
  Vec3 rpy_des = Vec3::Zero();    ///< references [rad]
  Scalar height = 0;              ///< estimated base height, eq. 17 [m]
  Scalar height_des = 0;          ///< [m]
  Vec2 H_v_cmd = Vec2::Zero();    ///< shaped velocity command [m/s]
  Scalar wz_cmd = 0;              ///< shaped yaw-rate command [rad/s]
  VecJ q_des = VecJ::Zero();      ///< postural reference [rad]
  VecJ tau = VecJ::Zero();        ///< torque sent [N m]
  WbcSolveInfo qp{};
  TaskResiduals residuals{};
  TerrainEstimate terrain{};           ///< terrain estimator output (flat when disabled)
  int torque_saturations = 0;          ///< joints clipped this tick
  Scalar roughness = 0;                ///< WPG's terrain roughness (touch-down height error) [m]
  Scalar trot_frequency = 0;           ///< trot swing frequency in use (rough-terrain timing) [Hz]
  Vec2 support_offset = Vec2::Zero();  ///< trot: CoM to the next support line, H xy [m]
  bool trot_hold = false;              ///< trot: a lift-off waits for that offset
  Scalar v_scale = 1;                  ///< trailing-leg governor's share of v_d [-]
  Vec2 speed_boost = Vec2::Zero();     ///< speed loop's addition to v_d, H xy [m/s]
  /// Swing reflex: eq. 18's force against the travel direction of each leg's current or
  /// last swing [N], and the reflexes of that swing.
  std::array<Scalar, kNFeet> swing_back_force{};
  std::array<int, kNFeet> reflexes{};
  /// Apex of each leg's current or last swing above its lift-off [m] (step-up adaptation).
  std::array<Scalar, kNFeet> swing_height{};
  StageTimes times{};
};

class Controller {
 public:
  /// Binds the robot model and parameters (both must outlive the controller).
  /// Returns false (and stays unconfigured) if they are inconsistent.
  bool configure(const RobotModel& model, const ControllerParams& params, Scalar control_period);
  /// Back to kIdle, faults cleared, warm starts forgotten.
  void reset();
  /// One tick: sensors + operator command -> actuation. Never throws, never allocates.
  void tick(const hal::SensorData& sensors, const OperatorCommand& command,
            hal::ActuatorCommand& out);

  Mode mode() const { return tel_.mode; }
  std::uint32_t faults() const { return tel_.faults; }
  const ControllerTelemetry& telemetry() const { return tel_; }
  /// The whole-body stack (its last QP problems, for recording and replay).
  const WbcStack& stack() const { return stack_; }
  /// Switch the stack at run time (S1 <-> S3); the next QP warm-starts from scratch.
  void setStack(bool use_s3);

 private:
  std::uint32_t checkSensors(const hal::SensorData& s) const;
  std::uint32_t checkState(const hal::SensorData& s) const;
  void damping(hal::ActuatorCommand& out) const;
  /// Stand-up / stand-down ramp through the stand-in controller (firmware/stand).
  void standTick(stand::StandController& sc, const hal::SensorData& s, hal::ActuatorCommand& out);
  void activeTick(const hal::SensorData& s, const OperatorCommand& c, hal::ActuatorCommand& out);

  const RobotModel* model_ = nullptr;
  ControllerParams params_{};
  Scalar dt_ = 0.001;

  CommandShaper shaper_{};
  WalkingPatternGenerator wpg_{};
  WbcStack stack_{};
  ModelInput model_in_{};
  ModelKinematics kin_{};
  ModelDynamics dyn_{};
  BaseState base_{};
  ContactEstimate contacts_{};
  MeasuredAcceleration measured_acc_{};  ///< eq. 18's inertial term (contact_accel_window)
  VecV vdot_measured_ = VecV::Zero();
  TerrainEstimator terrain_{};
  WpgOutput wpg_out_{};
  WbcInput wbc_in_{};
  WbcTasks tasks_{};
  VecX x_ = VecX::Zero();

  ControllerTelemetry tel_{};
  stand::StandController stand_up_{};    ///< ramp to q_nominal (stand-up phase)
  stand::StandController stand_down_{};  ///< ramp to a crouch (stand-down phase)
  stand::StandOutput stand_out_{};
  Scalar ramp_t_ = 0;
  QpHealth qp_health_{};  ///< consecutive failed / unconverged QP ticks
  int saturated_ticks_ = 0;
  bool configured_ = false;
};

/// The stand-up PD of `p` (firmware/stand): the nominal posture q_nominal, the per-joint
/// stand_kp / stand_kd and the stand-up ramp. The one place that maps the parameter file
/// to the stand-in controller (the controller's stand-up and the simulator's `stand`).
stand::StandParams standUpParams(const ControllerParams& p);

}  // namespace wbc
