// hal/can — the "MIT mode" CAN protocol of the Mini Cheetah / CubeMars AK actuator family.
//
// Room: hal (reached by the tick). std only: no heap, no exceptions, no RTTI.
//
// Protocol (Ben Katz's motorcontrol firmware, CAN_com.cpp, and the CubeMars AK manual's
// "MIT mode"; classic CAN, 11-bit ids, 1 Mbit/s):
//  - host -> driver, CAN id = driver id, 8 bytes:
//      special frames FF FF FF FF FF FF FF FC (enter motor mode), ..FD (exit), ..FE (zero);
//      otherwise the packed command, big-endian bit fields:
//        p_des 16 bit | v_des 12 bit | kp 12 bit | kd 12 bit | t_ff 12 bit
//        byte 0 = p[15:8], 1 = p[7:0], 2 = v[11:4], 3 = v[3:0] kp[11:8], 4 = kp[7:0],
//        5 = kd[11:4], 6 = kd[3:0] t[11:8], 7 = t[7:0].
//  - driver -> host, CAN id = the host's (master) id, 6 bytes:
//        byte 0 = driver id, 1 = p[15:8], 2 = p[7:0], 3 = v[11:4], 4 = v[3:0] t[11:8],
//        5 = t[7:0]   (t: torque from the q-axis current, times the torque constant).
//  - values map linearly: code = (x - x_min) (2^bits - 1) / (x_max - x_min) after
//    saturation to [x_min, x_max]; x = code (x_max - x_min) / (2^bits - 1) + x_min.
//    Ranges per actuator model (p in [-p_max, p_max], v in [-v_max, v_max], kp in
//    [0, kp_max], kd in [0, kd_max], t in [-t_max, t_max]) come from the hardware config.
//  Rounding: the driver firmware truncates (float_to_uint casts to int); the host side
//  here rounds to nearest (the driver's decoder is the same linear map, so the host's
//  command error is at most half a code instead of a whole code, and an exact 0 is not
//  biased by half a code). The driver-side functions (encodeReplyDriver,
//  decodeCommandDriver, used by the emulator and the tests) truncate as the firmware does.
#pragma once

#include <cstdint>

#include "hal/can/joint_codec.hpp"

namespace wbc::hal::can {

/// Value ranges of one actuator model (symmetric p, v, t; gains from 0). Motor side.
struct MitRanges {
  double p_max = 12.5;  ///< [rad]
  double v_max = 65.0;  ///< [rad/s]
  double kp_max = 500;  ///< [N m/rad]
  double kd_max = 5;    ///< [N m s/rad]
  double t_max = 18;    ///< [N m]

  /// All finite and > 0.
  bool valid() const;
};

/// Bit widths of the fields.
inline constexpr int kMitPosBits = 16;
inline constexpr int kMitVelBits = 12;
inline constexpr int kMitGainBits = 12;
inline constexpr int kMitTorqueBits = 12;
inline constexpr std::uint8_t kMitCommandLen = 8;
inline constexpr std::uint8_t kMitReplyLen = 6;

/// Linear float -> code map with saturation; round-to-nearest (host) or truncation
/// (driver firmware). Non-finite x gives the code of 0 clamped into the range.
std::uint32_t mitFloatToUint(double x, double x_min, double x_max, int bits, bool round);
/// Code -> float (both sides).
double mitUintToFloat(std::uint32_t code, double x_min, double x_max, int bits);

/// Raw codes of a command / reply (the bit layout, independent of ranges).
struct MitCommandCodes {
  std::uint16_t p = 0, v = 0, kp = 0, kd = 0, t = 0;
};
struct MitReplyCodes {
  std::uint8_t id = 0;
  std::uint16_t p = 0, v = 0, t = 0;
};
/// Bit packing alone (8 / 6 bytes). Codes wider than their field are masked.
void mitPackCommand(const MitCommandCodes& c, std::uint8_t out[8]);
MitCommandCodes mitUnpackCommand(const std::uint8_t in[8]);
void mitPackReply(const MitReplyCodes& c, std::uint8_t out[6]);
MitReplyCodes mitUnpackReply(const std::uint8_t in[6]);

class MitCodec final : public JointCodec {
 public:
  MitCodec() = default;
  /// `reply_id`: CAN id the drivers reply on (the host's master id; 0 in the reference
  /// firmware).
  MitCodec(const MitRanges& ranges, std::uint32_t reply_id) : r_(ranges), reply_id_(reply_id) {}

  const MitRanges& ranges() const { return r_; }
  std::uint32_t replyId() const { return reply_id_; }

  int controlFrameCount(ControlFrame) const override { return 1; }
  bool encodeControl(ControlFrame c, int index, std::uint8_t motor_id,
                     CanFrame& out) const override;
  bool encodeCommand(std::uint8_t motor_id, const MotorCommand& cmd, CanFrame& out) const override;
  DecodeResult decodeReply(const CanFrame& frame, MotorReply& out) const override;
  double torqueLimit() const override { return r_.t_max; }
  double kpLimit() const override { return r_.kp_max; }
  double kdLimit() const override { return r_.kd_max; }
  int commandLength() const override { return kMitCommandLen; }
  int replyLength() const override { return kMitReplyLen; }

  // ---- driver side (the emulator, tests): what the actuator firmware does ----
  /// Kind of a frame a driver receives.
  enum class DriverFrame : std::uint8_t { kCommand, kEnter, kExit, kZero, kInvalid };
  /// Classifies and decodes a frame received by a driver (kInvalid: not 8 bytes / flags).
  DriverFrame decodeCommandDriver(const CanFrame& frame, MotorCommand& out) const;
  /// The reply frame of driver `motor_id` (truncating, as the firmware's float_to_uint).
  void encodeReplyDriver(std::uint8_t motor_id, double p, double v, double t, CanFrame& out) const;

 private:
  MitRanges r_{};
  std::uint32_t reply_id_ = 0;
};

}  // namespace wbc::hal::can
