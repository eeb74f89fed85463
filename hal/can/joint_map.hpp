// hal/can — joint <-> CAN driver mapping and the bus-load check of a CAN Hal config.
//
// Room: hal (reached by the tick for the unit conversions; the load check runs at
// start-up). std only: no heap, no exceptions, fixed-size.
//
// Mapping of joint i (project's URDF convention, hal.hpp) to its driver (motor side):
//   q_joint   = direction * p_motor / gear + offset       [rad]
//   qd_joint  = direction * v_motor / gear                [rad/s]
//   tau_joint = direction * t_motor * gear                [N m] (ideal, lossless gearbox)
//   kp_motor  = kp_joint / gear^2,  kd_motor = kd_joint / gear^2
// (direction = +-1; gear >= 1 is the reduction between the driver's output and the joint;
// drivers with an internal gearbox, e.g. AK80-9, already report output-shaft values).
#pragma once

#include <array>
#include <cstdint>

#include "common/types.hpp"
#include "hal/can/can_iface.hpp"
#include "hal/can/mit_codec.hpp"

namespace wbc::hal::can {

inline constexpr int kMaxBuses = 8;

/// Where a joint's driver sits and how its units map to the joint's.
struct JointMapEntry {
  int bus = 0;                ///< index into CanHalConfig::buses
  std::uint8_t motor_id = 1;  ///< driver CAN id (1..0x7FF usable; MIT ids are 1 byte)
  int direction = 1;          ///< +1 or -1
  double offset = 0;          ///< joint angle at motor position 0 [rad]
  double gear = 1;            ///< reduction driver output -> joint [-], > 0
  MitRanges ranges{};         ///< the driver model's value ranges (motor side)
  double tau_max = 0;         ///< joint effort limit [N m] (commands are clamped to it)
  double q_min = -1e9;        ///< plausible joint range [rad]: a reply outside is out of range
  double q_max = 1e9;
};

/// One CAN bus of the robot.
struct BusConfig {
  double bitrate = 1e6;        ///< nominal bit rate [bit/s]
  std::uint32_t reply_id = 0;  ///< CAN id the MIT drivers reply on (the host's master id)
};

/// The IMU as a CAN device (the emulator's route; frames in hal/can/can_hal_imu.hpp).
struct ImuBusConfig {
  bool enabled = false;
  int bus = 0;                    ///< bus index
  std::uint32_t base_id = 0x7A0;  ///< frames base_id (quaternion), +1 (gyro), +2 (accel)
};

/// Everything the CAN Hal needs. Plain data, filled at start-up (firmware/app).
struct CanHalConfig {
  int n_buses = 0;
  std::array<BusConfig, kMaxBuses> buses{};
  std::array<JointMapEntry, kNj> joints{};
  ImuBusConfig imu{};
  double kd_damp = 4.0;           ///< damping gain of the safe state, joint side [N m s/rad]
  double reply_deadline = 0.002;  ///< a joint whose newest sample is older than this is
                                  ///< flagged kCommError (with kStale if this tick's reply
                                  ///< is missing) [s]
  double max_reply_age = 0.003;   ///< an answer whose receive stamp is older than this when
                                  ///< read() sees it is counted as a late read (still used,
                                  ///< with that stamp) [s]
  double startup_timeout = 0.5;   ///< activate(): every driver must answer within this [s]
  double loop_rate = 1000;        ///< control rate the buses must carry [Hz]
  double max_bus_load = 0.8;      ///< largest accepted fraction of a bus's bit time [-]
};

/// Worst-case length of a classic CAN data frame on the wire [bits]: SOF, id, RTR/IDE/r0,
/// DLC, data, CRC (the stuffed part, with the worst-case one stuff bit per 4 after the
/// first 5), CRC delimiter, ACK, EOF and the 3-bit intermission.
int canFrameBitsWorstCase(int data_len, bool extended);

/// Load of one bus at the loop rate.
struct BusLoad {
  int commands = 0, replies = 0, other = 0;  ///< frames per tick
  double bits_per_tick = 0;                  ///< worst case [bit]
  double time_per_tick = 0;                  ///< at the bus bit rate [s]
  double load = 0;                           ///< time_per_tick * loop_rate [-]
};

/// Result of checkConfig(): first problem found.
struct ConfigCheck {
  bool ok = true;
  int joint = -1;         ///< offending joint, or -1
  int bus = -1;           ///< offending bus, or -1
  const char* what = "";  ///< static message
  std::array<BusLoad, kMaxBuses> loads{};
};

/// Checks the mapping (buses in range, ids unique per bus, directions, gears, ranges,
/// limits that the protocol can carry) and the bus loads at cfg.loop_rate.
ConfigCheck checkConfig(const CanHalConfig& cfg);

// ---- unit conversions (inline: the tick calls them 12 times) ----
inline double motorFromJointPos(const JointMapEntry& m, double q) {
  return m.direction * (q - m.offset) * m.gear;
}
inline double jointFromMotorPos(const JointMapEntry& m, double p) {
  return m.direction * p / m.gear + m.offset;
}
inline double motorFromJointVel(const JointMapEntry& m, double qd) {
  return m.direction * qd * m.gear;
}
inline double jointFromMotorVel(const JointMapEntry& m, double v) {
  return m.direction * v / m.gear;
}
inline double motorFromJointTorque(const JointMapEntry& m, double tau) {
  return m.direction * tau / m.gear;
}
inline double jointFromMotorTorque(const JointMapEntry& m, double t) {
  return m.direction * t * m.gear;
}
inline double motorFromJointGain(const JointMapEntry& m, double k) { return k / (m.gear * m.gear); }

}  // namespace wbc::hal::can
