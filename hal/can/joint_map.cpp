// hal/can — joint map checks and the bus-load computation (see joint_map.hpp).
#include "hal/can/joint_map.hpp"

#include <cmath>

namespace wbc::hal::can {

int canFrameBitsWorstCase(int data_len, bool extended) {
  // Stuffable part: SOF(1) + arbitration/control (standard: 11 id + RTR + IDE + r0 + 4 DLC
  // = 18; extended: 29 id + SRR + IDE + RTR + r1 + r0 + 4 DLC = 38) + data + CRC(15).
  const int stuffable = 1 + (extended ? 38 : 18) + 8 * data_len + 15;
  // Worst case: a stuff bit after the first 5 equal bits, then after every 4 more.
  const int stuff = (stuffable - 1) / 4;
  // Not stuffed: CRC delimiter(1) + ACK slot and delimiter(2) + EOF(7) + intermission(3).
  return stuffable + stuff + 13;
}

ConfigCheck checkConfig(const CanHalConfig& cfg) {
  ConfigCheck r;
  auto fail = [&r](int joint, int bus, const char* what) {
    r.ok = false;
    r.joint = joint;
    r.bus = bus;
    r.what = what;
    return r;
  };
  if (cfg.n_buses < 1 || cfg.n_buses > kMaxBuses)
    return fail(-1, -1, "number of buses out of [1, 8]");
  for (int b = 0; b < cfg.n_buses; ++b) {
    const BusConfig& bc = cfg.buses[static_cast<std::size_t>(b)];
    if (!(bc.bitrate >= 10e3 && bc.bitrate <= 1e6))
      return fail(-1, b, "bitrate out of [10 kbit/s, 1 Mbit/s]");
    if (bc.reply_id > 0x7FF) return fail(-1, b, "reply id is not an 11-bit id");
  }
  if (!(cfg.kd_damp >= 0) || !std::isfinite(cfg.kd_damp))
    return fail(-1, -1, "kd_damp must be >= 0");
  if (!(cfg.reply_deadline > 0) || !(cfg.max_reply_age > 0) || !(cfg.startup_timeout > 0))
    return fail(-1, -1, "reply deadline, reply age and start-up timeout must be > 0");
  if (!(cfg.loop_rate > 0) || !(cfg.max_bus_load > 0 && cfg.max_bus_load <= 1))
    return fail(-1, -1, "loop rate must be > 0 and the bus load limit in (0, 1]");
  for (int i = 0; i < kNj; ++i) {
    const JointMapEntry& m = cfg.joints[static_cast<std::size_t>(i)];
    if (m.bus < 0 || m.bus >= cfg.n_buses) return fail(i, m.bus, "bus index out of range");
    if (m.motor_id == 0 || m.motor_id == cfg.buses[static_cast<std::size_t>(m.bus)].reply_id)
      return fail(i, m.bus, "motor id must be > 0 and differ from the bus's reply id");
    if (m.direction != 1 && m.direction != -1) return fail(i, m.bus, "direction must be +1 or -1");
    if (!(m.gear > 0) || !std::isfinite(m.gear)) return fail(i, m.bus, "gear ratio must be > 0");
    if (!std::isfinite(m.offset)) return fail(i, m.bus, "offset must be finite");
    if (!m.ranges.valid()) return fail(i, m.bus, "actuator model ranges must be finite and > 0");
    if (!(m.tau_max > 0)) return fail(i, m.bus, "joint effort limit must be > 0");
    if (m.tau_max > m.ranges.t_max * m.gear * (1 + 1e-9))
      return fail(i, m.bus,
                  "joint effort limit exceeds what the actuator model can carry (t_max * gear)");
    if (!(m.q_min < m.q_max)) return fail(i, m.bus, "joint range empty");
    // The joint range must be representable in the position field.
    const double p1 = std::abs(motorFromJointPos(m, m.q_min));
    const double p2 = std::abs(motorFromJointPos(m, m.q_max));
    if (std::isfinite(p1) && std::isfinite(p2) && (p1 >= m.ranges.p_max || p2 >= m.ranges.p_max))
      return fail(i, m.bus, "joint range does not fit the actuator model's position range (p_max)");
    for (int k = 0; k < i; ++k) {
      const JointMapEntry& o = cfg.joints[static_cast<std::size_t>(k)];
      if (o.bus == m.bus && o.motor_id == m.motor_id)
        return fail(i, m.bus, "motor id used twice on one bus");
    }
  }
  if (cfg.imu.enabled) {
    if (cfg.imu.bus < 0 || cfg.imu.bus >= cfg.n_buses)
      return fail(-1, cfg.imu.bus, "IMU bus index out of range");
    if (cfg.imu.base_id + 2 > 0x7FF) return fail(-1, cfg.imu.bus, "IMU ids are not 11-bit ids");
    for (int i = 0; i < kNj; ++i) {
      const JointMapEntry& m = cfg.joints[static_cast<std::size_t>(i)];
      if (m.bus == cfg.imu.bus && m.motor_id >= cfg.imu.base_id &&
          m.motor_id <= cfg.imu.base_id + 2)
        return fail(i, m.bus, "motor id collides with the IMU's ids");
    }
  }
  // Bus load: per tick one command (8 bytes) and one reply (6 bytes) per driver, plus the
  // IMU's three 8-byte frames on its bus.
  const int cmd_bits = canFrameBitsWorstCase(kMitCommandLen, false);
  const int rep_bits = canFrameBitsWorstCase(kMitReplyLen, false);
  const int imu_bits = canFrameBitsWorstCase(8, false);
  for (int i = 0; i < kNj; ++i) {
    BusLoad& l = r.loads[static_cast<std::size_t>(cfg.joints[static_cast<std::size_t>(i)].bus)];
    ++l.commands;
    ++l.replies;
    l.bits_per_tick += cmd_bits + rep_bits;
  }
  if (cfg.imu.enabled) {
    BusLoad& l = r.loads[static_cast<std::size_t>(cfg.imu.bus)];
    l.other += 3;
    l.bits_per_tick += 3 * imu_bits;
  }
  for (int b = 0; b < cfg.n_buses; ++b) {
    BusLoad& l = r.loads[static_cast<std::size_t>(b)];
    l.time_per_tick = l.bits_per_tick / cfg.buses[static_cast<std::size_t>(b)].bitrate;
    l.load = l.time_per_tick * cfg.loop_rate;
  }
  for (int b = 0; b < cfg.n_buses; ++b) {
    if (r.loads[static_cast<std::size_t>(b)].load > cfg.max_bus_load) {
      ConfigCheck keep = r;
      keep.ok = false;
      keep.bus = b;
      keep.what = "bus cannot carry the traffic at the loop rate";
      return keep;
    }
  }
  return r;
}

}  // namespace wbc::hal::can
