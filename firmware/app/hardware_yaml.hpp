// firmware/app — loads robots/<name>/hardware.yaml: the CAN buses, the actuator models and
// the joint <-> (bus, motor id, direction, offset, gear ratio) map, into a CanHalConfig.
//
// Room: start-up code (host and robot computer), NOT reached by the tick: may allocate,
// uses yaml-cpp and std::string. Every key is required except where noted; a missing key,
// a wrong type, a NaN/inf, an unknown bus or model name, a duplicate id or a config the
// buses cannot carry at the loop rate is reported as "<file>: <key>: <what>" and nothing
// is returned. The joint effort and position limits come from the robot's generated model
// (URDF), so the file cannot contradict them.
#pragma once

#include <array>
#include <string>

#include "hal/can/joint_map.hpp"
#include "model/robot_model.hpp"

namespace wbc::app {

struct HardwareConfig {
  std::string robot;                                      ///< robot name in the file
  hal::can::CanHalConfig hal{};                           ///< what the CAN Hal needs
  std::array<std::string, hal::can::kMaxBuses> bus_name;  ///< e.g. "leg_LF"
  std::array<std::string, hal::can::kMaxBuses> device;    ///< SocketCAN interface, e.g. "can0"
  std::array<std::string, kNj> model_name;                ///< actuator model per joint
};

struct HardwareLoadResult {
  bool ok = false;
  std::string error;  ///< "<file>: <key>: <what is wrong>" when !ok
};

/// Parses `path` (robot constants from the generated model) into `out` (written only on
/// success). Includes the bus-load check (hal::can::checkConfig); its message names the
/// bus and the computed load.
HardwareLoadResult loadHardware(const std::string& path, const RobotConstants& rc,
                                HardwareConfig& out);
HardwareLoadResult loadHardwareFromString(const std::string& yaml, const std::string& name,
                                          const RobotConstants& rc, HardwareConfig& out);

/// One line per bus: "leg_LF (can0): 3 drivers, 750 bit/tick worst case, 0.750 ms/tick at
/// 1000 kbit/s = 75.0% of the bus at 1000 Hz".
std::string describeBusLoads(const HardwareConfig& hw);

}  // namespace wbc::app
