// hal/ — the hardware boundary between the controller and a robot (real or simulated).
//
// Room: hal (reached by the tick). Eigen + std only: no MuJoCo, no urdfdom, no
// heap, no exceptions, no RTTI; cross-compiles bare. Every struct is fixed-size.
//
// Conventions (../shared/DESIGN.md, firmware/common/types.hpp):
//  - SI units, angles in rad, time in s.
//  - Joints ordered leg by leg LF, RF, LH, RH; per leg HAA, HFE, KFE
//    (index = 3 * leg + joint, wbc::jointIndex()).
//  - Joint angles in the project's URDF convention (zero = legs straight down,
//    see robots/make_urdfs.py); a backend maps its encoders to it.
//  - B: base (trunk) frame, x forward, y left, z up. W: inertial frame, z up.
//    The IMU data is expressed in B: a backend whose IMU is mounted rotated
//    rotates it into B before handing it out.
//  - Quaternions (w, x, y, z).
//
// Lifecycle (in the spirit of ros2_control's SystemInterface, fixed-size):
//
//   kUnconfigured --configure()--> kInactive --activate()--> kActive
//        ^                            |  ^                       |
//        +------- (reconfigure) ------+  +-----deactivate()------+
//   any state --fault--> kFault  (recover: deactivate() then configure())
//
//   read() and write() are legal in kActive only, once per control tick,
//   non-blocking, allocation-free. On activate() the joints start in
//   kDamping; on deactivate() they go to kDamping and then kDisabled.
//
// Joint modes and the torque a backend applies (tau_max = joint effort limit):
//   kDisabled: tau = 0 (motor off, joint free).
//   kDamping:  tau = -kd_damp * qd, kd_damp [N m s/rad] from the BACKEND's
//              configuration (never from the command, so a corrupted command
//              cannot make the safe state unsafe). This is the safe state.
//   kTorque:   tau = clamp(tau_ff + kp * (q_ref - q) + kd * (qd_ref - qd), ±tau_max)
//              (the PD part runs in the driver on hardware that has one, at its
//              own rate; kp = kd = 0 gives pure torque control).
// An ActuatorCommand that fails validate() is not applied: write() returns
// kInvalidCommand and puts every joint in kDamping.
#pragma once

#include <array>
#include <cstdint>

#include "common/types.hpp"

namespace wbc::hal {

/// Named result codes of every Hal call. Never an exception.
enum class HalResult : std::uint8_t {
  kOk = 0,
  kWrongState,      ///< call not legal in the current lifecycle state
  kInvalidCommand,  ///< command rejected by validate(); joints put in damping
  kConfigError,     ///< configure(): the backend's configuration is invalid
  kTimeout,         ///< no fresh data within the backend's deadline (data flagged stale)
  kHardwareFault,   ///< driver/bus/IMU reports a fault (state -> kFault)
  kNotSupported,    ///< the backend cannot do what was asked
};

/// Human-readable name of a result code ("ok", "wrong_state", ...). Static storage.
const char* toString(HalResult r);

/// Lifecycle state of a Hal.
enum class HalState : std::uint8_t { kUnconfigured = 0, kInactive, kActive, kFault };

/// Human-readable name of a lifecycle state. Static storage.
const char* toString(HalState s);

/// How a joint driver is asked to act (see the header comment for the torque law).
enum class JointMode : std::uint8_t { kDisabled = 0, kDamping = 1, kTorque = 2 };

/// Per-joint and IMU status bits (0 = healthy, fresh). OR-ed together.
namespace status {
inline constexpr std::uint16_t kOk = 0;
inline constexpr std::uint16_t kStale =
    1u << 0;  ///< no fresh sample this tick (value is the last one)
inline constexpr std::uint16_t kCommError =
    1u
    << 1;  ///< frame missing/corrupt on the bus, or the newest sample older than the Hal's deadline
inline constexpr std::uint16_t kOutOfRange = 1u << 2;  ///< value outside the sensor's range
inline constexpr std::uint16_t kDriverFault =
    1u << 3;  ///< driver reports a fault (over-current, temp)
inline constexpr std::uint16_t kNotEnabled = 1u << 4;  ///< driver not in an active mode
inline constexpr std::uint16_t kOverTemp = 1u << 5;    ///< temperature warning
}  // namespace status

/// IMU sample, expressed in the base frame B.
struct ImuData {
  Quat W_q_B = Quat::Identity();  ///< base orientation, B -> W (w, x, y, z) [-]
  Vec3 B_omega = Vec3::Zero();    ///< base angular velocity in B (gyro) [rad/s]
  Vec3 B_acc = Vec3::Zero();      ///< specific force in B (accelerometer; +g up at rest) [m/s^2]
  double stamp = 0;               ///< time of the sample [s] (HAL clock)
  std::uint16_t status = status::kOk;  ///< status bits, wbc::hal::status
};

/// Everything the controller may know about the robot in one tick: what a real
/// robot measures (encoders, joint torque sensing, IMU). Never ground truth.
struct SensorData {
  double stamp = 0;         ///< time of this reading [s] (HAL clock, monotonic)
  std::uint32_t seq = 0;    ///< read() counter since activate() [-]
  VecJ q = VecJ::Zero();    ///< joint angles [rad]
  VecJ qd = VecJ::Zero();   ///< joint rates [rad/s]
  VecJ tau = VecJ::Zero();  ///< measured joint torques [N m]
  std::array<std::uint16_t, kNj> joint_status{};  ///< per-joint status bits, wbc::hal::status
  std::array<double, kNj> joint_stamp{};          ///< time of each joint's last fresh sample [s]
  ImuData imu{};

  /// True if every joint and the IMU report kOk.
  bool allOk() const;
};

/// Per-joint actuation request for one tick (torque law in the header comment).
struct ActuatorCommand {
  double stamp = 0;                   ///< time the command was computed [s] (HAL clock)
  VecJ tau_ff = VecJ::Zero();         ///< feed-forward torque [N m]
  VecJ q_ref = VecJ::Zero();          ///< joint position reference [rad]
  VecJ qd_ref = VecJ::Zero();         ///< joint rate reference [rad/s]
  VecJ kp = VecJ::Zero();             ///< position gain [N m/rad], >= 0
  VecJ kd = VecJ::Zero();             ///< rate gain [N m s/rad], >= 0
  std::array<JointMode, kNj> mode{};  ///< per-joint mode (default kDisabled)

  /// Puts every joint in `m` with zero references and gains.
  void setAll(JointMode m);
};

/// True if `cmd` is applicable: all numbers finite, gains >= 0, modes valid.
/// `bad_joint` (if non-null) receives the first offending joint index, or -1.
bool validate(const ActuatorCommand& cmd, int* bad_joint = nullptr);

/// Torque a backend applies for joint `i` of `cmd` given the measured q, qd
/// [rad, rad/s], the backend's damping gain kd_damp [N m s/rad] and the joint's
/// effort limit tau_max [N m]. The one definition of the torque law above, for
/// backends and drivers that compute it on the host (the simulator, emulators).
Scalar jointTorque(const ActuatorCommand& cmd, int i, Scalar q, Scalar qd, Scalar kd_damp,
                   Scalar tau_max);

/// The hardware interface. Non-virtual public calls enforce the lifecycle; a
/// backend implements the protected on*() hooks. Virtual dispatch only (no RTTI).
class Hal {
 public:
  virtual ~Hal() = default;
  Hal() = default;
  Hal(const Hal&) = delete;
  Hal& operator=(const Hal&) = delete;

  /// kUnconfigured/kInactive -> kInactive: check configuration, open resources.
  HalResult configure();
  /// kInactive -> kActive: enable drivers in kDamping; starts the HAL clock's read counter.
  HalResult activate();
  /// kActive: fills `out` with the newest measurements (non-blocking).
  HalResult read(SensorData& out);
  /// kActive: sends `cmd` (invalid command -> every joint in damping, kInvalidCommand).
  HalResult write(const ActuatorCommand& cmd);
  /// kActive/kFault -> kInactive: joints to damping, then disabled.
  HalResult deactivate();

  HalState state() const { return state_; }
  /// Result of the last call that did not return kOk (kOk if none).
  HalResult lastError() const { return last_error_; }

 protected:
  virtual HalResult onConfigure() = 0;
  virtual HalResult onActivate() = 0;
  virtual HalResult onRead(SensorData& out) = 0;
  virtual HalResult onWrite(const ActuatorCommand& cmd) = 0;
  virtual HalResult onDeactivate() = 0;

 private:
  HalResult finish(HalResult r);
  HalState state_ = HalState::kUnconfigured;
  HalResult last_error_ = HalResult::kOk;
  std::uint32_t seq_ = 0;
  ActuatorCommand damping_{};
};

}  // namespace wbc::hal
