// hal/can — the joint-driver protocol codec interface (one frame <-> one command/reply).
//
// Room: hal (reached by the tick). std only: no heap, no exceptions, no RTTI, fixed-size
// frames. A codec turns a motor command into a CanFrame and a received CanFrame into a
// motor reply; it never sees a socket (the CAN Hal owns the buses, hal/can/can_hal.hpp).
// The MIT-mode codec (Mini Cheetah / CubeMars AK) is hal/can/mit_codec.hpp; a CiA 402
// codec would implement the same interface (its enable sequence is several frames, hence
// the indexed control frames).
//
// Units: everything here is on the MOTOR side (output shaft of the driver): rad, rad/s,
// N m, N m/rad, N m s/rad. Direction, offset and gear ratio to the joint are the CAN
// Hal's business (hal/can/joint_map.hpp).
#pragma once

#include <cstdint>

#include "hal/can/can_iface.hpp"

namespace wbc::hal::can {

/// What a driver is asked to do in one tick (the driver's own PD + feed-forward law:
/// tau = t_ff + kp (p_des - p) + kd (v_des - v)), motor side.
struct MotorCommand {
  double p_des = 0;  ///< position reference [rad]
  double v_des = 0;  ///< velocity reference [rad/s]
  double kp = 0;     ///< position gain [N m/rad], >= 0
  double kd = 0;     ///< velocity gain [N m s/rad], >= 0
  double t_ff = 0;   ///< feed-forward torque [N m]
};

/// What a driver reports, motor side.
struct MotorReply {
  std::uint8_t motor_id = 0;  ///< driver id the reply comes from
  double p = 0;               ///< position [rad]
  double v = 0;               ///< velocity [rad/s]
  double t = 0;               ///< torque (from the current) [N m]
  bool p_saturated = false;   ///< position code at the end of its range (value may be beyond)
  bool v_saturated = false;   ///< velocity code at the end of its range
  bool t_saturated = false;   ///< torque code at the end of its range
};

/// Result of decoding one received frame.
enum class DecodeResult : std::uint8_t {
  kOk = 0,
  kNotForUs,     ///< CAN id is not this protocol's reply id (another device's frame)
  kWrongLength,  ///< reply id, but the data length is not the protocol's
  kBadFlags,     ///< extended / RTR / FD / error frame where a classic data frame is expected
  kOutOfRange,   ///< decoded, but a value code is at the end of its range (flagged)
};

/// Human-readable name ("ok", "wrong_length", ...). Static storage.
const char* toString(DecodeResult r);

/// Control frames every driver protocol has in some form.
enum class ControlFrame : std::uint8_t {
  kEnable = 0,  ///< enter the active (torque) mode
  kDisable,     ///< leave it (motor free)
  kSetZero,     ///< take the present position as zero
};

/// A joint-driver protocol. Stateless per call; an implementation holds its ranges.
class JointCodec {
 public:
  virtual ~JointCodec() = default;
  JointCodec() = default;
  JointCodec(const JointCodec&) = default;
  JointCodec& operator=(const JointCodec&) = default;

  /// Number of frames of control sequence `c` (MIT: 1 each).
  virtual int controlFrameCount(ControlFrame c) const = 0;
  /// Frame `index` of control sequence `c` to driver `motor_id`. false if out of range.
  virtual bool encodeControl(ControlFrame c, int index, std::uint8_t motor_id,
                             CanFrame& out) const = 0;
  /// The command frame for driver `motor_id`; values outside the protocol's ranges are
  /// saturated (never wrapped). Non-finite values are replaced by 0 (and reported false).
  virtual bool encodeCommand(std::uint8_t motor_id, const MotorCommand& cmd,
                             CanFrame& out) const = 0;
  /// Decodes a received frame. `out` is written only for kOk and kOutOfRange.
  virtual DecodeResult decodeReply(const CanFrame& frame, MotorReply& out) const = 0;
  /// Largest |torque| the protocol can carry [N m] (for the start-up check of the limits).
  virtual double torqueLimit() const = 0;
  /// Largest kp / kd the protocol can carry [N m/rad], [N m s/rad].
  virtual double kpLimit() const = 0;
  virtual double kdLimit() const = 0;
  /// Size of the command / reply payloads [bytes] (for the bus-load check).
  virtual int commandLength() const = 0;
  virtual int replyLength() const = 0;
};

}  // namespace wbc::hal::can
