// firmware/app — hardware.yaml loader (see hardware_yaml.hpp).
#include "app/hardware_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace wbc::app {

namespace {

struct HwError {
  std::string key, what;
};

YAML::Node child(const YAML::Node& n, const std::string& key, const std::string& path) {
  if (!n.IsMap()) throw HwError{path, "expected a map"};
  const YAML::Node c = n[key];
  if (!c) throw HwError{path.empty() ? key : path + "." + key, "missing key"};
  return c;
}

double number(const YAML::Node& n, const std::string& key, double lo, double hi) {
  if (!n.IsScalar()) throw HwError{key, "expected a number"};
  double v = 0;
  const std::string& s = n.Scalar();
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw HwError{key, "expected a number, got '" + s + "'"};
  }
  if (!std::isfinite(v) || s == ".nan" || s == "nan") throw HwError{key, "is not finite"};
  if (v < lo || v > hi) {
    std::ostringstream m;
    m << "value " << v << " outside [" << lo << ", " << hi << "]";
    throw HwError{key, m.str()};
  }
  return v;
}

double num(const YAML::Node& parent, const std::string& key, const std::string& path, double lo,
           double hi) {
  return number(child(parent, key, path), path.empty() ? key : path + "." + key, lo, hi);
}

long integer(const YAML::Node& parent, const std::string& key, const std::string& path, long lo,
             long hi) {
  const std::string k = path.empty() ? key : path + "." + key;
  const YAML::Node n = child(parent, key, path);
  if (!n.IsScalar()) throw HwError{k, "expected an integer"};
  long v = 0;
  try {
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    throw HwError{k, "expected an integer, got '" + n.Scalar() + "'"};
  }
  if (v < lo || v > hi) {
    std::ostringstream m;
    m << "value " << v << " outside [" << lo << ", " << hi << "]";
    throw HwError{k, m.str()};
  }
  return v;
}

std::string text(const YAML::Node& parent, const std::string& key, const std::string& path) {
  const std::string k = path.empty() ? key : path + "." + key;
  const YAML::Node n = child(parent, key, path);
  if (!n.IsScalar() || n.Scalar().empty()) throw HwError{k, "expected a non-empty string"};
  return n.Scalar();
}

void parse(const YAML::Node& root, const RobotConstants& rc, HardwareConfig& hw) {
  using namespace hal::can;
  if (!root.IsMap()) throw HwError{"(top level)", "expected a map"};
  hw.robot = text(root, "robot", "");
  CanHalConfig& c = hw.hal;
  c.loop_rate = num(root, "loop_rate", "", 1, 10000);
  c.max_bus_load = num(root, "max_bus_load", "", 0.01, 1.0);

  const YAML::Node hal_n = child(root, "hal", "");
  c.kd_damp = num(hal_n, "kd_damp", "hal", 0, 1000);
  c.reply_deadline = num(hal_n, "reply_deadline", "hal", 1e-5, 1.0);
  c.max_reply_age = num(hal_n, "max_reply_age", "hal", 1e-5, 1.0);
  c.startup_timeout = num(hal_n, "startup_timeout", "hal", 1e-3, 60);
  const double margin = num(hal_n, "plausible_margin", "hal", 0, 10);

  // actuator models
  std::map<std::string, MitRanges> models;
  const YAML::Node mn = child(root, "actuator_models", "");
  if (!mn.IsMap() || mn.size() == 0) throw HwError{"actuator_models", "expected a non-empty map"};
  for (const auto& kv : mn) {
    const std::string name = kv.first.Scalar();
    const std::string p = "actuator_models." + name;
    const std::string protocol = text(kv.second, "protocol", p);
    if (protocol != "mit")
      throw HwError{p + ".protocol", "unknown protocol '" + protocol + "' (known: mit)"};
    MitRanges r;
    r.p_max = num(kv.second, "p_max", p, 1e-3, 1e4);
    r.v_max = num(kv.second, "v_max", p, 1e-3, 1e4);
    r.kp_max = num(kv.second, "kp_max", p, 1e-3, 1e5);
    r.kd_max = num(kv.second, "kd_max", p, 1e-3, 1e4);
    r.t_max = num(kv.second, "t_max", p, 1e-3, 1e5);
    models[name] = r;
  }

  // buses
  const YAML::Node bn = child(root, "buses", "");
  if (!bn.IsSequence() || bn.size() == 0) throw HwError{"buses", "expected a non-empty list"};
  if (bn.size() > static_cast<std::size_t>(kMaxBuses)) throw HwError{"buses", "at most 8 buses"};
  std::map<std::string, int> bus_index;
  c.n_buses = static_cast<int>(bn.size());
  for (std::size_t b = 0; b < bn.size(); ++b) {
    const std::string p = "buses[" + std::to_string(b) + "]";
    const std::string name = text(bn[b], "name", p);
    if (bus_index.count(name) != 0) throw HwError{p + ".name", "bus '" + name + "' defined twice"};
    bus_index[name] = static_cast<int>(b);
    hw.bus_name[b] = name;
    hw.device[b] = text(bn[b], "device", p);
    c.buses[b].bitrate = num(bn[b], "bitrate", p, 10e3, 1e6);
    c.buses[b].reply_id = static_cast<std::uint32_t>(integer(bn[b], "reply_id", p, 0, 0x7FF));
  }
  auto busOf = [&](const YAML::Node& n, const std::string& p) {
    const std::string name = text(n, "bus", p);
    const auto it = bus_index.find(name);
    if (it == bus_index.end()) throw HwError{p + ".bus", "unknown bus '" + name + "'"};
    return it->second;
  };

  // IMU (optional key: a robot may read its IMU another way; then the Hal flags it stale)
  const YAML::Node imu_n = root["imu"];
  if (imu_n) {
    c.imu.enabled = true;
    c.imu.bus = busOf(imu_n, "imu");
    c.imu.base_id = static_cast<std::uint32_t>(integer(imu_n, "base_id", "imu", 1, 0x7FD));
  }

  // joints: every joint of the model by its URDF name, nothing else
  const YAML::Node jn = child(root, "joints", "");
  if (!jn.IsMap()) throw HwError{"joints", "expected a map from joint name to driver"};
  for (const auto& kv : jn) {
    const std::string name = kv.first.Scalar();
    bool known = false;
    for (int j = 0; j < kNj; ++j)
      known = known || name == rc.joint_names[static_cast<std::size_t>(j)];
    if (!known) throw HwError{"joints." + name, "not a joint of robot " + hw.robot};
  }
  for (int j = 0; j < kNj; ++j) {
    const std::string name = rc.joint_names[static_cast<std::size_t>(j)];
    const std::string p = "joints." + name;
    const YAML::Node e = jn[name];
    if (!e) throw HwError{p, "missing key"};
    JointMapEntry& m = c.joints[static_cast<std::size_t>(j)];
    m.bus = busOf(e, p);
    m.motor_id = static_cast<std::uint8_t>(integer(e, "id", p, 1, 255));
    m.direction = static_cast<int>(integer(e, "direction", p, -1, 1));
    if (m.direction == 0) throw HwError{p + ".direction", "must be +1 or -1"};
    m.offset = num(e, "offset", p, -100, 100);
    m.gear = num(e, "gear", p, 1e-3, 1e4);
    const std::string model = text(e, "model", p);
    const auto it = models.find(model);
    if (it == models.end()) throw HwError{p + ".model", "unknown actuator model '" + model + "'"};
    hw.model_name[static_cast<std::size_t>(j)] = model;
    m.ranges = it->second;
    m.tau_max = rc.tau_max[static_cast<std::size_t>(j)];
    const double qmin = rc.q_min[static_cast<std::size_t>(j)],
                 qmax = rc.q_max[static_cast<std::size_t>(j)];
    m.q_min = std::isfinite(qmin) ? qmin - margin : -1e9;
    m.q_max = std::isfinite(qmax) ? qmax + margin : 1e9;
  }

  // the whole-config check, including the bus load at the loop rate
  const ConfigCheck chk = checkConfig(c);
  if (!chk.ok) {
    std::ostringstream m;
    m << chk.what;
    std::string key = "joints";
    if (chk.joint >= 0)
      key = "joints." + std::string(rc.joint_names[static_cast<std::size_t>(chk.joint)]);
    else if (chk.bus >= 0)
      key = "buses." + hw.bus_name[static_cast<std::size_t>(chk.bus)];
    if (chk.joint < 0 && chk.bus >= 0 && chk.bus < c.n_buses) {
      const BusLoad& l = chk.loads[static_cast<std::size_t>(chk.bus)];
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    ": %d drivers + %d other frames = %.0f bit/tick worst case, %.3f ms per "
                    "%.3f ms tick at %.0f kbit/s = %.1f%% load (limit %.1f%%)",
                    l.commands, l.other, l.bits_per_tick, 1e3 * l.time_per_tick, 1e3 / c.loop_rate,
                    c.buses[static_cast<std::size_t>(chk.bus)].bitrate / 1e3, 100 * l.load,
                    100 * c.max_bus_load);
      m << buf;
    }
    throw HwError{key, m.str()};
  }
}

}  // namespace

HardwareLoadResult loadHardwareFromString(const std::string& yaml, const std::string& name,
                                          const RobotConstants& rc, HardwareConfig& out) {
  HardwareLoadResult r;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    r.error =
        name + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return r;
  }
  HardwareConfig hw;
  try {
    parse(root, rc, hw);
  } catch (const HwError& e) {
    r.error = name + ": " + e.key + ": " + e.what;
    return r;
  } catch (const YAML::Exception& e) {
    r.error = name + ": " + e.msg;
    return r;
  }
  out = hw;
  r.ok = true;
  return r;
}

HardwareLoadResult loadHardware(const std::string& path, const RobotConstants& rc,
                                HardwareConfig& out) {
  std::ifstream f(path);
  if (!f) {
    HardwareLoadResult r;
    r.error = path + ": cannot open";
    return r;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return loadHardwareFromString(ss.str(), path, rc, out);
}

std::string describeBusLoads(const HardwareConfig& hw) {
  const hal::can::ConfigCheck chk = hal::can::checkConfig(hw.hal);
  std::ostringstream o;
  for (int b = 0; b < hw.hal.n_buses; ++b) {
    const hal::can::BusLoad& l = chk.loads[static_cast<std::size_t>(b)];
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%s (%s): %d drivers + %d other frames, %.0f bit/tick worst case, %.3f ms/tick "
                  "at %.0f kbit/s = %.1f%% of the bus at %.0f Hz\n",
                  hw.bus_name[static_cast<std::size_t>(b)].c_str(),
                  hw.device[static_cast<std::size_t>(b)].c_str(), l.commands, l.other,
                  l.bits_per_tick, 1e3 * l.time_per_tick,
                  hw.hal.buses[static_cast<std::size_t>(b)].bitrate / 1e3, 100 * l.load,
                  hw.hal.loop_rate);
    o << buf;
  }
  return o.str();
}

}  // namespace wbc::app
