// tests/hal/can — the joint map checks and the bus-load computation, against hand numbers.
#include <gtest/gtest.h>

#include "hal/can/joint_map.hpp"

namespace wbc::hal::can {
namespace {

// One bus per leg, three drivers each (ids 1..3), HyQ-sized actuator model.
CanHalConfig fourBuses() {
  CanHalConfig c;
  c.n_buses = 4;
  for (int j = 0; j < kNj; ++j) {
    JointMapEntry& m = c.joints[static_cast<std::size_t>(j)];
    m.bus = j / 3;
    m.motor_id = static_cast<std::uint8_t>(1 + j % 3);
    m.ranges = MitRanges{12.5, 30, 500, 50, 160};
    m.tau_max = 150;
    m.q_min = -3;
    m.q_max = 3;
  }
  return c;
}

// Worst-case frame lengths by hand: standard id, 8 bytes: stuffable 1 + 18 + 64 + 15 = 98,
// stuff bits (98 - 1) / 4 = 24, + 13 fixed = 135; 6 bytes: 82 + 20 + 13 = 115;
// 0 bytes: 34 + 8 + 13 = 55; extended, 8 bytes: 118 + 29 + 13 = 160.
TEST(JointMap, FrameBits) {
  EXPECT_EQ(canFrameBitsWorstCase(8, false), 135);
  EXPECT_EQ(canFrameBitsWorstCase(6, false), 115);
  EXPECT_EQ(canFrameBitsWorstCase(0, false), 55);
  EXPECT_EQ(canFrameBitsWorstCase(8, true), 160);
}

// 3 drivers per 1 Mbit/s bus at 1 kHz: 3 * (135 + 115) = 750 bits -> 0.75 ms -> 75% load.
TEST(JointMap, FourBusesFit) {
  const CanHalConfig c = fourBuses();
  const ConfigCheck r = checkConfig(c);
  ASSERT_TRUE(r.ok) << r.what;
  for (int b = 0; b < 4; ++b) {
    EXPECT_EQ(r.loads[static_cast<std::size_t>(b)].commands, 3);
    EXPECT_NEAR(r.loads[static_cast<std::size_t>(b)].bits_per_tick, 750, 1e-9);
    EXPECT_NEAR(r.loads[static_cast<std::size_t>(b)].load, 0.75, 1e-12);
  }
}

// The example: 12 drivers on one 1 Mbit/s bus at 1 kHz = 3000 bits/ms = 300%.
TEST(JointMap, TwelveOnOneBusRefused) {
  CanHalConfig c = fourBuses();
  c.n_buses = 1;
  for (int j = 0; j < kNj; ++j) {
    c.joints[static_cast<std::size_t>(j)].bus = 0;
    c.joints[static_cast<std::size_t>(j)].motor_id = static_cast<std::uint8_t>(j + 1);
  }
  const ConfigCheck r = checkConfig(c);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.bus, 0);
  EXPECT_NEAR(r.loads[0].load, 3.0, 1e-12);
  EXPECT_STREQ(r.what, "bus cannot carry the traffic at the loop rate");
  // At 250 Hz the same bus is 75% loaded: accepted.
  c.loop_rate = 250;
  EXPECT_TRUE(checkConfig(c).ok);
}

// The IMU's three 8-byte frames (405 bits) on a leg bus push it to 115.5%: refused; on its
// own bus 40.5%: accepted.
TEST(JointMap, ImuBusLoad) {
  CanHalConfig c = fourBuses();
  c.imu.enabled = true;
  c.imu.bus = 0;
  ConfigCheck r = checkConfig(c);
  EXPECT_FALSE(r.ok);
  EXPECT_NEAR(r.loads[0].load, 1.155, 1e-12);
  c.n_buses = 5;
  c.imu.bus = 4;
  r = checkConfig(c);
  EXPECT_TRUE(r.ok) << r.what;
  EXPECT_NEAR(r.loads[4].load, 0.405, 1e-12);
}

TEST(JointMap, BadMappingsNamed) {
  auto expectFail = [](CanHalConfig c, int joint, const char* what) {
    const ConfigCheck r = checkConfig(c);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.joint, joint);
    EXPECT_STREQ(r.what, what);
  };
  CanHalConfig c = fourBuses();
  c.joints[4].motor_id = 1;  // joint 3 is id 1 on bus 1 already
  expectFail(c, 4, "motor id used twice on one bus");
  c = fourBuses();
  c.joints[2].direction = 0;
  expectFail(c, 2, "direction must be +1 or -1");
  c = fourBuses();
  c.joints[7].bus = 4;
  expectFail(c, 7, "bus index out of range");
  c = fourBuses();
  c.joints[0].tau_max = 200;  // > t_max 160 * gear 1
  expectFail(c, 0, "joint effort limit exceeds what the actuator model can carry (t_max * gear)");
  c = fourBuses();
  c.joints[5].gear = 6;  // 3 rad * 6 = 18 rad > p_max 12.5
  expectFail(c, 5, "joint range does not fit the actuator model's position range (p_max)");
  c = fourBuses();
  c.joints[1].motor_id = 0;
  expectFail(c, 1, "motor id must be > 0 and differ from the bus's reply id");
}

TEST(JointMap, UnitMaps) {
  JointMapEntry m;
  m.direction = -1;
  m.gear = 2;
  m.offset = 0.3;
  EXPECT_NEAR(jointFromMotorPos(m, 1.0), -0.2, 1e-15);
  EXPECT_NEAR(motorFromJointPos(m, -0.2), 1.0, 1e-15);
  EXPECT_NEAR(jointFromMotorVel(m, 4.0), -2.0, 1e-15);
  EXPECT_NEAR(motorFromJointVel(m, -2.0), 4.0, 1e-15);
  EXPECT_NEAR(jointFromMotorTorque(m, 5.0), -10.0, 1e-15);
  EXPECT_NEAR(motorFromJointTorque(m, -10.0), 5.0, 1e-15);
  EXPECT_NEAR(motorFromJointGain(m, 40.0), 10.0, 1e-15);
}

}  // namespace
}  // namespace wbc::hal::can
