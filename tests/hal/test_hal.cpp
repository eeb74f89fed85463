// tests/hal — lifecycle, validation and the torque law of wbc::hal (hal/hal.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hal/hal.hpp"

namespace wbc::hal {
namespace {

/// A backend that records what reached it.
class FakeHal final : public Hal {
 public:
  HalResult configure_result = HalResult::kOk;
  HalResult read_result = HalResult::kOk;
  int writes = 0;
  ActuatorCommand last{};

 protected:
  HalResult onConfigure() override { return configure_result; }
  HalResult onActivate() override { return HalResult::kOk; }
  HalResult onRead(SensorData& out) override {
    out.q.setConstant(0.5);
    return read_result;
  }
  HalResult onWrite(const ActuatorCommand& cmd) override {
    ++writes;
    last = cmd;
    return HalResult::kOk;
  }
  HalResult onDeactivate() override { return HalResult::kOk; }
};

TEST(HalLifecycle, CallsOutOfOrderAreRejected) {
  FakeHal hal;
  SensorData s;
  ActuatorCommand c;
  EXPECT_EQ(hal.state(), HalState::kUnconfigured);
  EXPECT_EQ(hal.read(s), HalResult::kWrongState);
  EXPECT_EQ(hal.write(c), HalResult::kWrongState);
  EXPECT_EQ(hal.activate(), HalResult::kWrongState);
  EXPECT_EQ(hal.deactivate(), HalResult::kWrongState);
  EXPECT_EQ(hal.writes, 0);
  EXPECT_EQ(hal.lastError(), HalResult::kWrongState);
}

TEST(HalLifecycle, NormalSequence) {
  FakeHal hal;
  SensorData s;
  ActuatorCommand c;
  ASSERT_EQ(hal.configure(), HalResult::kOk);
  EXPECT_EQ(hal.state(), HalState::kInactive);
  ASSERT_EQ(hal.activate(), HalResult::kOk);
  EXPECT_EQ(hal.state(), HalState::kActive);
  EXPECT_EQ(hal.configure(), HalResult::kWrongState);  // not while active
  for (std::uint32_t k = 0; k < 3; ++k) {
    ASSERT_EQ(hal.read(s), HalResult::kOk);
    EXPECT_EQ(s.seq, k);
    EXPECT_DOUBLE_EQ(s.q[0], 0.5);
    ASSERT_EQ(hal.write(c), HalResult::kOk);
  }
  EXPECT_EQ(hal.writes, 3);
  ASSERT_EQ(hal.deactivate(), HalResult::kOk);
  EXPECT_EQ(hal.state(), HalState::kInactive);
  EXPECT_EQ(hal.read(s), HalResult::kWrongState);
}

TEST(HalLifecycle, ConfigureErrorStaysUnconfigured) {
  FakeHal hal;
  hal.configure_result = HalResult::kConfigError;
  EXPECT_EQ(hal.configure(), HalResult::kConfigError);
  EXPECT_EQ(hal.state(), HalState::kUnconfigured);
  EXPECT_EQ(hal.activate(), HalResult::kWrongState);
}

TEST(HalLifecycle, HardwareFaultLatchesUntilDeactivate) {
  FakeHal hal;
  SensorData s;
  ActuatorCommand c;
  c.setAll(JointMode::kTorque);
  c.tau_ff.setConstant(3.0);
  ASSERT_EQ(hal.configure(), HalResult::kOk);
  ASSERT_EQ(hal.activate(), HalResult::kOk);
  hal.read_result = HalResult::kHardwareFault;
  EXPECT_EQ(hal.read(s), HalResult::kHardwareFault);
  EXPECT_EQ(hal.state(), HalState::kFault);
  // In fault, a torque command is not passed through: the backend gets damping.
  EXPECT_EQ(hal.write(c), HalResult::kWrongState);
  ASSERT_EQ(hal.writes, 1);
  for (int i = 0; i < kNj; ++i) EXPECT_EQ(hal.last.mode[i], JointMode::kDamping);
  EXPECT_DOUBLE_EQ(hal.last.tau_ff.norm(), 0.0);
  EXPECT_EQ(hal.deactivate(), HalResult::kOk);
  EXPECT_EQ(hal.state(), HalState::kInactive);
  hal.read_result = HalResult::kOk;
  EXPECT_EQ(hal.activate(), HalResult::kOk);
}

TEST(HalValidate, RejectsNanNegativeGainAndBadMode) {
  ActuatorCommand c;
  c.setAll(JointMode::kTorque);
  int bad = 99;
  EXPECT_TRUE(validate(c, &bad));
  EXPECT_EQ(bad, -1);
  c.tau_ff[4] = std::numeric_limits<Scalar>::quiet_NaN();
  EXPECT_FALSE(validate(c, &bad));
  EXPECT_EQ(bad, 4);
  c.tau_ff[4] = 0;
  c.kd[7] = -1;
  EXPECT_FALSE(validate(c, &bad));
  EXPECT_EQ(bad, 7);
  c.kd[7] = 0;
  c.mode[2] = static_cast<JointMode>(9);
  EXPECT_FALSE(validate(c, &bad));
  EXPECT_EQ(bad, 2);
}

TEST(HalValidate, InvalidCommandBecomesDamping) {
  FakeHal hal;
  ASSERT_EQ(hal.configure(), HalResult::kOk);
  ASSERT_EQ(hal.activate(), HalResult::kOk);
  ActuatorCommand c;
  c.setAll(JointMode::kTorque);
  c.tau_ff.setConstant(10.0);
  c.q_ref[0] = std::numeric_limits<Scalar>::infinity();
  EXPECT_EQ(hal.write(c), HalResult::kInvalidCommand);
  ASSERT_EQ(hal.writes, 1);
  for (int i = 0; i < kNj; ++i) {
    EXPECT_EQ(hal.last.mode[i], JointMode::kDamping);
    EXPECT_EQ(hal.last.tau_ff[i], 0.0);
  }
}

TEST(HalTorqueLaw, ModesAndSaturation) {
  ActuatorCommand c;
  c.setAll(JointMode::kTorque);
  c.tau_ff[0] = 1.0;
  c.kp[0] = 100.0;
  c.kd[0] = 2.0;
  c.q_ref[0] = 0.1;
  c.qd_ref[0] = 0.5;
  // 1 + 100 * (0.1 - 0.05) + 2 * (0.5 - 0.0) = 7
  EXPECT_NEAR(jointTorque(c, 0, 0.05, 0.0, 3.0, 150.0), 7.0, 1e-12);
  EXPECT_NEAR(jointTorque(c, 0, 0.05, 0.0, 3.0, 5.0), 5.0, 1e-12);  // saturated
  c.q_ref[0] = -10.0;
  EXPECT_NEAR(jointTorque(c, 0, 0.0, 0.0, 3.0, 5.0), -5.0, 1e-12);
  // Damping uses the backend's gain, not the command's kd.
  c.mode[0] = JointMode::kDamping;
  EXPECT_NEAR(jointTorque(c, 0, 0.0, 2.0, 3.0, 150.0), -6.0, 1e-12);
  c.mode[0] = JointMode::kDisabled;
  EXPECT_EQ(jointTorque(c, 0, 0.3, 2.0, 3.0, 150.0), 0.0);
}

TEST(HalNames, ResultAndStateNamesAreDistinct) {
  EXPECT_STREQ(toString(HalResult::kOk), "ok");
  EXPECT_STREQ(toString(HalResult::kInvalidCommand), "invalid_command");
  EXPECT_STREQ(toString(HalState::kFault), "fault");
  SensorData s;
  EXPECT_TRUE(s.allOk());
  s.joint_status[11] = status::kStale;
  EXPECT_FALSE(s.allOk());
}

}  // namespace
}  // namespace wbc::hal
