// tests/hal/can — robots/<name>/hardware.yaml loading (firmware/app/hardware_yaml): the
// shipped HyQ file, and every kind of bad input reported by key with nothing returned.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "app/hardware_yaml.hpp"
#include "registry.hpp"

namespace wbc::app {
namespace {

std::string hyqText() {
  std::ifstream f(std::string(WBC_SOURCE_DIR) + "/robots/hyq/hardware.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

const RobotConstants& hyq() { return *findRobotModel("hyq")->constants; }

/// Loads `text`; expects failure with a message containing `want`; `out` untouched.
void expectError(const std::string& text, const std::string& want) {
  HardwareConfig out;
  out.robot = "untouched";
  const HardwareLoadResult r = loadHardwareFromString(text, "hw.yaml", hyq(), out);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find(want), std::string::npos)
      << "message: " << r.error << "\nwanted: " << want;
  EXPECT_EQ(out.robot, "untouched");
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(HardwareYaml, HyqFileLoads) {
  HardwareConfig hw;
  const HardwareLoadResult r = loadHardwareFromString(hyqText(), "hyq", hyq(), hw);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(hw.hal.n_buses, 5);
  EXPECT_EQ(hw.bus_name[0], "leg_LF");
  EXPECT_EQ(hw.device[4], "can4");
  EXPECT_TRUE(hw.hal.imu.enabled);
  EXPECT_EQ(hw.hal.imu.bus, 4);
  EXPECT_EQ(hw.hal.imu.base_id, 0x7A0u);
  // RF_HAA (joint 3): leg_RF, id 1, mirrored; LH_KFE (joint 8): gear 1.5, offset +1.5
  EXPECT_EQ(hw.hal.joints[3].bus, 1);
  EXPECT_EQ(hw.hal.joints[3].motor_id, 1);
  EXPECT_EQ(hw.hal.joints[3].direction, -1);
  EXPECT_DOUBLE_EQ(hw.hal.joints[8].gear, 1.5);
  EXPECT_DOUBLE_EQ(hw.hal.joints[8].offset, 1.5);
  EXPECT_DOUBLE_EQ(hw.hal.joints[8].ranges.t_max, 160);
  // limits from the URDF (generated model), not from the file
  EXPECT_DOUBLE_EQ(hw.hal.joints[0].tau_max, hyq().tau_max[0]);
  EXPECT_NEAR(hw.hal.joints[2].q_min, hyq().q_min[2] - 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(hw.hal.kd_damp, 4.0);
  const std::string loads = describeBusLoads(hw);
  EXPECT_NE(loads.find("leg_LF (can0): 3 drivers + 0 other frames, 750 bit/tick"),
            std::string::npos)
      << loads;
  EXPECT_NE(loads.find("= 75.0% of the bus"), std::string::npos) << loads;
  EXPECT_NE(loads.find("= 40.5% of the bus"), std::string::npos) << loads;
}

TEST(HardwareYaml, TwelveDriversOnOneBusRefusedWithTheLoad) {
  std::string t = hyqText();
  // every joint on leg_LF, ids 1..12
  int id = 1;
  std::string out;
  std::stringstream ss(t);
  for (std::string line; std::getline(ss, line);) {
    if (line.rfind("  ", 0) == 0 && line.find("{bus: leg_") != std::string::npos) {
      line = std::regex_replace(line, std::regex("bus: leg_[A-Z]+, id: [0-9]+"),
                                "bus: leg_LF, id: " + std::to_string(id++));
    }
    out += line + "\n";
  }
  ASSERT_EQ(id, 13);
  expectError(out,
              "buses.leg_LF: bus cannot carry the traffic at the loop rate: 12 drivers + 0 "
              "other frames = 3000 bit/tick worst case, 3.000 ms per 1.000 ms tick at 1000 "
              "kbit/s = 300.0% load (limit 80.0%)");
}

TEST(HardwareYaml, ImuOnALegBusRefused) {
  expectError(replace(hyqText(), "imu: {bus: imu,", "imu: {bus: leg_RH,"), "115.5% load");
}

TEST(HardwareYaml, SlowBusRefused) {
  expectError(replace(hyqText(), "{name: leg_LH, device: can2, bitrate: 1000000",
                      "{name: leg_LH, device: can2, bitrate: 500000"),
              "buses.leg_LH: bus cannot carry the traffic at the loop rate");
}

TEST(HardwareYaml, BadInputNamedByKey) {
  const std::string t = hyqText();
  expectError(replace(t, "LF_KFE: {bus: leg_LF, id: 3, direction:  1, offset: -1.5, gear: 1.5, ",
                      "LF_KFE: {bus: leg_LF, id: 3, direction:  1, offset: -1.5, "),
              "hw.yaml: joints.LF_KFE.gear: missing key");
  expectError(replace(t, "RF_HAA: {bus: leg_RF", "RF_HAA: {bus: leg_XX"),
              "joints.RF_HAA.bus: unknown bus 'leg_XX'");
  expectError(
      replace(
          t, "RH_HFE: {bus: leg_RH, id: 2, direction:  1, offset:  0.0, gear: 1.0, model: hyq_mit}",
          "RH_HFE: {bus: leg_RH, id: 2, direction:  1, offset:  0.0, gear: 1.0, model: ak99}"),
      "joints.RH_HFE.model: unknown actuator model 'ak99'");
  expectError(replace(t, "LH_HFE: {bus: leg_LH, id: 2,", "LH_HFE: {bus: leg_LH, id: 1,"),
              "joints.LH_HFE: motor id used twice on one bus");
  expectError(replace(t, "offset:  0.0, gear: 1.0, model: hyq_mit}\n  LF_HFE",
                      "offset:  .nan, gear: 1.0, model: hyq_mit}\n  LF_HFE"),
              "joints.LF_HAA.offset: is not finite");
  expectError(replace(t, "RF_HFE: {bus: leg_RF, id: 2, direction:  1,",
                      "RF_HFE: {bus: leg_RF, id: 2, direction:  0,"),
              "joints.RF_HFE.direction: must be +1 or -1");
  expectError(replace(t, "  LF_HAA:", "  LF_HAX:"), "joints.LF_HAX: not a joint of robot hyq");
  expectError(replace(t, "kd_damp: 4.0", "kd_damp: fast"),
              "hal.kd_damp: expected a number, got 'fast'");
  expectError(replace(t, "t_max: 160.0}", "t_max: 100.0}"),
              "joint effort limit exceeds what the actuator model can carry (t_max * gear)");
  expectError(replace(t, "hyq_mit: {protocol: mit,", "hyq_mit: {protocol: cia402,"),
              "actuator_models.hyq_mit.protocol: unknown protocol 'cia402' (known: mit)");
  expectError(replace(t, "loop_rate: 1000 ", "loop_rate: -5 "), "loop_rate: value -5 outside");
  expectError("robot: hyq\nloop_rate: [1", "YAML syntax error at line");
  HardwareConfig hw;
  const HardwareLoadResult r = loadHardware("/nonexistent/hardware.yaml", hyq(), hw);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "/nonexistent/hardware.yaml: cannot open");
}

}  // namespace
}  // namespace wbc::app
