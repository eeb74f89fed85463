// The mode machine and its faults (issue 5 "Modes and safety"): every fault ends in joint
// damping, latched until an explicit StandUp; the controller never outputs a non-finite
// torque. Driven with synthetic sensor data (no simulator): the robot standing still.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "app/params_yaml.hpp"
#include "controller/controller.hpp"
#include "registry.hpp"

namespace wbc {
namespace {

class Safety : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = findRobotModel("hyq");
    ASSERT_NE(model_, nullptr);
    ASSERT_TRUE(app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/hyq/params.yaml", p_).ok);
    ASSERT_TRUE(ctrl_.configure(*model_, p_, 0.001));
    s_.q = p_.q_nominal;
    s_.imu.W_q_B = Quat::Identity();
  }
  /// One tick at time t with a fresh command; fills joint stamps as a healthy HAL does.
  void tick(double t, ModeRequest req = ModeRequest::kNone) {
    s_.stamp = t;
    s_.imu.stamp = t;
    for (int j = 0; j < kNj; ++j) s_.joint_stamp[static_cast<std::size_t>(j)] = t;
    cmd_.stamp = t;
    cmd_.mode = req;
    ctrl_.tick(s_, cmd_, out_);
    for (int j = 0; j < kNj; ++j) ASSERT_TRUE(std::isfinite(out_.tau_ff[j])) << "t = " << t;
  }
  void standUp() {
    tick(0, ModeRequest::kStandUp);
    double t = 0.001;
    for (; ctrl_.mode() != Mode::kActive && t < 5; t += 0.001) tick(t);
    ASSERT_EQ(ctrl_.mode(), Mode::kActive);
    t_ = t;
  }
  bool allDamping() const {
    for (auto m : out_.mode)
      if (m != hal::JointMode::kDamping) return false;
    return true;
  }
  const RobotModel* model_ = nullptr;
  ControllerParams p_;
  Controller ctrl_;
  hal::SensorData s_;
  OperatorCommand cmd_;
  hal::ActuatorCommand out_;
  double t_ = 0;
};

TEST_F(Safety, IdleIsDampingAndStandUpReachesActive) {
  tick(0);
  EXPECT_EQ(ctrl_.mode(), Mode::kIdle);
  EXPECT_TRUE(allDamping());
  standUp();
  for (auto m : out_.mode) EXPECT_EQ(m, hal::JointMode::kTorque);
}

TEST_F(Safety, NanInSensorsDampsAndLatches) {
  standUp();
  s_.q[4] = std::numeric_limits<double>::quiet_NaN();
  tick(t_);
  EXPECT_EQ(ctrl_.mode(), Mode::kDamping);
  EXPECT_TRUE(ctrl_.faults() & fault::kSensorNotFinite);
  EXPECT_TRUE(allDamping());
  s_.q = p_.q_nominal;  // sensor healthy again: still damping until asked
  tick(t_ + 0.001);
  EXPECT_EQ(ctrl_.mode(), Mode::kDamping);
  tick(t_ + 0.002, ModeRequest::kStandUp);  // explicit recovery
  EXPECT_EQ(ctrl_.mode(), Mode::kStandUp);
  EXPECT_EQ(ctrl_.faults(), 0u);
}

TEST_F(Safety, NanAccelerometerDamps) {
  standUp();
  s_.imu.B_acc.y() = std::numeric_limits<double>::infinity();
  tick(t_);
  EXPECT_EQ(ctrl_.mode(), Mode::kDamping);
  EXPECT_TRUE(ctrl_.faults() & fault::kSensorNotFinite);
  EXPECT_TRUE(allDamping());
}

TEST_F(Safety, StaleJointDataDamps) {
  standUp();
  s_.stamp = t_;
  s_.imu.stamp = t_;
  for (int j = 0; j < kNj; ++j) s_.joint_stamp[static_cast<std::size_t>(j)] = t_;
  s_.joint_stamp[7] = t_ - 10 * p_.sensor_timeout;  // one joint stopped answering
  cmd_.stamp = t_;
  ctrl_.tick(s_, cmd_, out_);
  EXPECT_EQ(ctrl_.mode(), Mode::kDamping);
  EXPECT_TRUE(ctrl_.faults() & fault::kSensorStale);
  EXPECT_TRUE(allDamping());
}

TEST_F(Safety, TiltPastTheLimitDamps) {
  standUp();
  s_.imu.W_q_B = Quat(Eigen::AngleAxis<Scalar>(p_.tilt_limit + 0.05, Vec3::UnitX()));
  tick(t_);
  EXPECT_EQ(ctrl_.mode(), Mode::kDamping);
  EXPECT_TRUE(ctrl_.faults() & fault::kTilt);
}

TEST_F(Safety, JointBeyondItsLimitDamps) {
  standUp();
  s_.q[2] = model_->constants->q_max[2] + 2 * p_.joint_limit_margin;
  tick(t_);
  EXPECT_EQ(ctrl_.mode(), Mode::kDamping);
  EXPECT_TRUE(ctrl_.faults() & fault::kJointLimit);
}

TEST_F(Safety, SilentOperatorStopsWalkingThenStandsDown) {
  standUp();
  // Standing gait (synthetic sensors cannot walk) with a velocity request: the shaped
  // command ramps up while the operator talks.
  cmd_.gait = Gait::kStand;
  cmd_.vx = 0.3;
  for (int k = 0; k < 300; ++k) tick(t_ += 0.001);
  ASSERT_GT(ctrl_.telemetry().H_v_cmd.x(), 0.1);
  // The operator goes silent: the command keeps its old stamp.
  const double last = t_;
  double t = t_;
  bool stopped = false;
  for (; t < last + 12 * p_.command_timeout; t += 0.001) {
    s_.stamp = t;
    s_.imu.stamp = t;
    for (int j = 0; j < kNj; ++j) s_.joint_stamp[static_cast<std::size_t>(j)] = t;
    cmd_.stamp = last;
    ctrl_.tick(s_, cmd_, out_);
    // After the timeout the command is ramped to zero at the acceleration limit.
    const double ramp = 0.3 / p_.lin_acc_max;
    if (t > last + p_.command_timeout + ramp + 0.01 && !stopped) {
      EXPECT_EQ(ctrl_.telemetry().H_v_cmd.norm(), 0) << "still walking after the timeout";
      stopped = true;
    }
  }
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(ctrl_.faults() & fault::kCommandTimeout) << "faults " << ctrl_.faults();
  EXPECT_TRUE(ctrl_.mode() == Mode::kStandDown || ctrl_.mode() == Mode::kDamping);
}

TEST_F(Safety, DampRequestDampsImmediately) {
  standUp();
  tick(t_, ModeRequest::kDamp);
  EXPECT_EQ(ctrl_.mode(), Mode::kDamping);
  EXPECT_TRUE(allDamping());
}

TEST_F(Safety, UnconfiguredControllerDamps) {
  Controller c;
  c.tick(s_, cmd_, out_);
  EXPECT_TRUE(c.faults() & fault::kNotConfigured);
  for (auto m : out_.mode) EXPECT_EQ(m, hal::JointMode::kDamping);
}

}  // namespace
}  // namespace wbc
