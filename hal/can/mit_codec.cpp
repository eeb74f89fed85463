// hal/can — MIT-mode codec (see mit_codec.hpp for the protocol and the bit layout).
#include "hal/can/mit_codec.hpp"

#include <cmath>

namespace wbc::hal::can {

const char* toString(DecodeResult r) {
  switch (r) {
    case DecodeResult::kOk:
      return "ok";
    case DecodeResult::kNotForUs:
      return "not_for_us";
    case DecodeResult::kWrongLength:
      return "wrong_length";
    case DecodeResult::kBadFlags:
      return "bad_flags";
    case DecodeResult::kOutOfRange:
      return "out_of_range";
  }
  return "unknown";
}

bool MitRanges::valid() const {
  auto pos = [](double x) { return std::isfinite(x) && x > 0; };
  return pos(p_max) && pos(v_max) && pos(kp_max) && pos(kd_max) && pos(t_max);
}

std::uint32_t mitFloatToUint(double x, double x_min, double x_max, int bits, bool round) {
  const std::uint32_t max_code = (1u << bits) - 1u;
  if (!std::isfinite(x)) x = 0;
  // Saturate first: the (double -> unsigned) conversion of an out-of-range value is UB.
  if (x <= x_min) return 0;
  if (x >= x_max) return max_code;
  const double scaled = (x - x_min) * static_cast<double>(max_code) / (x_max - x_min);
  double c = round ? std::floor(scaled + 0.5) : std::floor(scaled);
  if (c < 0) c = 0;
  if (c > static_cast<double>(max_code)) c = static_cast<double>(max_code);
  return static_cast<std::uint32_t>(c);
}

double mitUintToFloat(std::uint32_t code, double x_min, double x_max, int bits) {
  const std::uint32_t max_code = (1u << bits) - 1u;
  if (code > max_code) code = max_code;
  return static_cast<double>(code) * (x_max - x_min) / static_cast<double>(max_code) + x_min;
}

void mitPackCommand(const MitCommandCodes& c, std::uint8_t out[8]) {
  const unsigned p = c.p & 0xFFFFu, v = c.v & 0xFFFu, kp = c.kp & 0xFFFu, kd = c.kd & 0xFFFu,
                 t = c.t & 0xFFFu;
  out[0] = static_cast<std::uint8_t>(p >> 8);
  out[1] = static_cast<std::uint8_t>(p & 0xFFu);
  out[2] = static_cast<std::uint8_t>(v >> 4);
  out[3] = static_cast<std::uint8_t>(((v & 0xFu) << 4) | (kp >> 8));
  out[4] = static_cast<std::uint8_t>(kp & 0xFFu);
  out[5] = static_cast<std::uint8_t>(kd >> 4);
  out[6] = static_cast<std::uint8_t>(((kd & 0xFu) << 4) | (t >> 8));
  out[7] = static_cast<std::uint8_t>(t & 0xFFu);
}

MitCommandCodes mitUnpackCommand(const std::uint8_t in[8]) {
  MitCommandCodes c;
  c.p = static_cast<std::uint16_t>((in[0] << 8) | in[1]);
  c.v = static_cast<std::uint16_t>((in[2] << 4) | (in[3] >> 4));
  c.kp = static_cast<std::uint16_t>(((in[3] & 0xF) << 8) | in[4]);
  c.kd = static_cast<std::uint16_t>((in[5] << 4) | (in[6] >> 4));
  c.t = static_cast<std::uint16_t>(((in[6] & 0xF) << 8) | in[7]);
  return c;
}

void mitPackReply(const MitReplyCodes& c, std::uint8_t out[6]) {
  const unsigned p = c.p & 0xFFFFu, v = c.v & 0xFFFu, t = c.t & 0xFFFu;
  out[0] = c.id;
  out[1] = static_cast<std::uint8_t>(p >> 8);
  out[2] = static_cast<std::uint8_t>(p & 0xFFu);
  out[3] = static_cast<std::uint8_t>(v >> 4);
  out[4] = static_cast<std::uint8_t>(((v & 0xFu) << 4) | (t >> 8));
  out[5] = static_cast<std::uint8_t>(t & 0xFFu);
}

MitReplyCodes mitUnpackReply(const std::uint8_t in[6]) {
  MitReplyCodes c;
  c.id = in[0];
  c.p = static_cast<std::uint16_t>((in[1] << 8) | in[2]);
  c.v = static_cast<std::uint16_t>((in[3] << 4) | (in[4] >> 4));
  c.t = static_cast<std::uint16_t>(((in[4] & 0xF) << 8) | in[5]);
  return c;
}

namespace {

void clearFrame(CanFrame& f, std::uint32_t id, std::uint8_t len) {
  f = CanFrame{};
  f.id = id;
  f.len = len;
}

bool finiteCmd(const MotorCommand& c) {
  return std::isfinite(c.p_des) && std::isfinite(c.v_des) && std::isfinite(c.kp) &&
         std::isfinite(c.kd) && std::isfinite(c.t_ff);
}

}  // namespace

bool MitCodec::encodeControl(ControlFrame c, int index, std::uint8_t motor_id,
                             CanFrame& out) const {
  if (index != 0) return false;
  clearFrame(out, motor_id, kMitCommandLen);
  for (int i = 0; i < 7; ++i) out.data[static_cast<std::size_t>(i)] = 0xFF;
  switch (c) {
    case ControlFrame::kEnable:
      out.data[7] = 0xFC;
      return true;
    case ControlFrame::kDisable:
      out.data[7] = 0xFD;
      return true;
    case ControlFrame::kSetZero:
      out.data[7] = 0xFE;
      return true;
  }
  return false;
}

bool MitCodec::encodeCommand(std::uint8_t motor_id, const MotorCommand& cmd, CanFrame& out) const {
  const bool finite = finiteCmd(cmd);
  MotorCommand c = cmd;
  if (!finite) c = MotorCommand{};  // never send garbage: zero gains, zero torque
  MitCommandCodes k;
  k.p = static_cast<std::uint16_t>(mitFloatToUint(c.p_des, -r_.p_max, r_.p_max, kMitPosBits, true));
  k.v = static_cast<std::uint16_t>(mitFloatToUint(c.v_des, -r_.v_max, r_.v_max, kMitVelBits, true));
  k.kp = static_cast<std::uint16_t>(mitFloatToUint(c.kp, 0, r_.kp_max, kMitGainBits, true));
  k.kd = static_cast<std::uint16_t>(mitFloatToUint(c.kd, 0, r_.kd_max, kMitGainBits, true));
  k.t =
      static_cast<std::uint16_t>(mitFloatToUint(c.t_ff, -r_.t_max, r_.t_max, kMitTorqueBits, true));
  clearFrame(out, motor_id, kMitCommandLen);
  mitPackCommand(k, out.data.data());
  // The command must never be mistaken for a special frame (FF..FC/FD/FE): that needs
  // p = 0xFFFF, v = kp = kd = 0xFFF, t >= 0xFFC, i.e. everything saturated high at once.
  // Pull the torque one code down then (a 0.1% change of a saturated torque).
  if (k.p == 0xFFFF && k.v == 0xFFF && k.kp == 0xFFF && k.kd == 0xFFF && k.t >= 0xFFC) {
    k.t = 0xFFB;
    mitPackCommand(k, out.data.data());
  }
  return finite;
}

DecodeResult MitCodec::decodeReply(const CanFrame& f, MotorReply& out) const {
  if (f.error || f.rtr || f.fd || f.extended) return DecodeResult::kBadFlags;
  if (f.id != reply_id_) return DecodeResult::kNotForUs;
  if (f.len != kMitReplyLen) return DecodeResult::kWrongLength;
  const MitReplyCodes c = mitUnpackReply(f.data.data());
  out.motor_id = c.id;
  out.p = mitUintToFloat(c.p, -r_.p_max, r_.p_max, kMitPosBits);
  out.v = mitUintToFloat(c.v, -r_.v_max, r_.v_max, kMitVelBits);
  out.t = mitUintToFloat(c.t, -r_.t_max, r_.t_max, kMitTorqueBits);
  out.p_saturated = c.p == 0 || c.p == 0xFFFF;
  out.v_saturated = c.v == 0 || c.v == 0xFFF;
  out.t_saturated = c.t == 0 || c.t == 0xFFF;
  // A position or velocity at the end of its code range is not a measurement (the true
  // value may be anywhere beyond); a saturated torque is (the driver clips its current).
  if (out.p_saturated || out.v_saturated) return DecodeResult::kOutOfRange;
  return DecodeResult::kOk;
}

MitCodec::DriverFrame MitCodec::decodeCommandDriver(const CanFrame& f, MotorCommand& out) const {
  if (f.error || f.rtr || f.fd || f.extended || f.len != kMitCommandLen)
    return DriverFrame::kInvalid;
  bool special = true;
  for (int i = 0; i < 7; ++i) special = special && f.data[static_cast<std::size_t>(i)] == 0xFF;
  if (special && f.data[7] == 0xFC) return DriverFrame::kEnter;
  if (special && f.data[7] == 0xFD) return DriverFrame::kExit;
  if (special && f.data[7] == 0xFE) return DriverFrame::kZero;
  const MitCommandCodes c = mitUnpackCommand(f.data.data());
  out.p_des = mitUintToFloat(c.p, -r_.p_max, r_.p_max, kMitPosBits);
  out.v_des = mitUintToFloat(c.v, -r_.v_max, r_.v_max, kMitVelBits);
  out.kp = mitUintToFloat(c.kp, 0, r_.kp_max, kMitGainBits);
  out.kd = mitUintToFloat(c.kd, 0, r_.kd_max, kMitGainBits);
  out.t_ff = mitUintToFloat(c.t, -r_.t_max, r_.t_max, kMitTorqueBits);
  return DriverFrame::kCommand;
}

void MitCodec::encodeReplyDriver(std::uint8_t motor_id, double p, double v, double t,
                                 CanFrame& out) const {
  MitReplyCodes c;
  c.id = motor_id;
  c.p = static_cast<std::uint16_t>(mitFloatToUint(p, -r_.p_max, r_.p_max, kMitPosBits, false));
  c.v = static_cast<std::uint16_t>(mitFloatToUint(v, -r_.v_max, r_.v_max, kMitVelBits, false));
  c.t = static_cast<std::uint16_t>(mitFloatToUint(t, -r_.t_max, r_.t_max, kMitTorqueBits, false));
  clearFrame(out, reply_id_, kMitReplyLen);
  mitPackReply(c, out.data.data());
}

}  // namespace wbc::hal::can
