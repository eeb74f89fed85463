// hal/can — the IMU as a CAN device: three classic 8-byte frames per sample.
//
// Room: hal (reached by the tick). std only, header-only, no heap, no exceptions.
//
// Why a CAN IMU: the host test has no other device path the unchanged wbc-firmware could
// read, and a CAN IMU (on its own bus in robots/*/hardware.yaml, so that it does not eat
// the joint buses' bit time) is a real product class. Frames (big-endian int16 fields):
//   base_id + 0: W_q_B  w, x, y, z         code = round(value * 32767)           [-]
//   base_id + 1: B_omega x, y, z, seq       code = round(value * 1000)  (+-32.767 rad/s)
//   base_id + 2: B_acc   x, y, z, seq       code = round(value * 500)   (+-65.5 m/s^2)
// seq (uint16) counts samples; the gyro and accel frames of one sample share it. The
// orientation and rates are expressed in B (hal.hpp: a backend rotates a mounted IMU).
#pragma once

#include <cmath>
#include <cstdint>

#include "hal/can/can_iface.hpp"

namespace wbc::hal::can::imu {

inline constexpr double kQuatScale = 32767.0;
inline constexpr double kGyroScale = 1000.0;
inline constexpr double kAccScale = 500.0;

inline std::int16_t toCode(double x, double scale) {
  double c = std::isfinite(x) ? std::round(x * scale) : 0.0;
  if (c > 32767) c = 32767;
  if (c < -32767) c = -32767;
  return static_cast<std::int16_t>(c);
}
inline void put16(CanFrame& f, int at, std::int32_t v) {
  const auto u = static_cast<std::uint16_t>(v & 0xFFFF);
  f.data[static_cast<std::size_t>(at)] = static_cast<std::uint8_t>(u >> 8);
  f.data[static_cast<std::size_t>(at + 1)] = static_cast<std::uint8_t>(u & 0xFF);
}
inline std::int16_t get16(const CanFrame& f, int at) {
  const auto u = static_cast<std::uint16_t>((f.data[static_cast<std::size_t>(at)] << 8) |
                                            f.data[static_cast<std::size_t>(at + 1)]);
  return static_cast<std::int16_t>(u);
}
inline std::uint16_t getU16(const CanFrame& f, int at) {
  return static_cast<std::uint16_t>((f.data[static_cast<std::size_t>(at)] << 8) |
                                    f.data[static_cast<std::size_t>(at + 1)]);
}

/// Encodes one sample (wxyz quaternion, gyro, accel) into three frames.
inline void encode(std::uint32_t base_id, const double q_wxyz[4], const double omega[3],
                   const double acc[3], std::uint16_t seq, CanFrame out[3]) {
  for (int k = 0; k < 3; ++k) {
    out[k] = CanFrame{};
    out[k].id = base_id + static_cast<std::uint32_t>(k);
    out[k].len = 8;
  }
  for (int i = 0; i < 4; ++i) put16(out[0], 2 * i, toCode(q_wxyz[i], kQuatScale));
  for (int i = 0; i < 3; ++i) {
    put16(out[1], 2 * i, toCode(omega[i], kGyroScale));
    put16(out[2], 2 * i, toCode(acc[i], kAccScale));
  }
  put16(out[1], 6, seq);
  put16(out[2], 6, seq);
}

}  // namespace wbc::hal::can::imu
