// tests/hal/can — the CAN Hal against in-memory buses with MIT drivers (can_test_double.hpp):
// start-up order, unit mapping, the damping law, and every fault counted and flagged.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include <cmath>
#include <memory>

#include "can_test_double.hpp"
#include "hal/can/can_hal.hpp"
#include "hal/can/can_hal_imu.hpp"

namespace wbc::hal::can {
namespace {

double g_now = 100.0;
double fakeClock() { return g_now += 1e-6; }  // advances a little on every call

struct Rig {
  CanHalConfig cfg;
  std::array<std::unique_ptr<test::MemBus>, 5> bus;
  std::unique_ptr<CanHal> hal;

  Rig() {
    static const char* names[] = {"leg0", "leg1", "leg2", "leg3", "imu"};
    cfg.n_buses = 5;
    cfg.kd_damp = 4.0;
    for (int b = 0; b < 5; ++b)
      bus[static_cast<std::size_t>(b)] = std::make_unique<test::MemBus>(names[b]);
    for (int j = 0; j < kNj; ++j) {
      JointMapEntry& m = cfg.joints[static_cast<std::size_t>(j)];
      m.bus = j / 3;
      m.motor_id = static_cast<std::uint8_t>(1 + j % 3);
      m.ranges = MitRanges{12.5, 30, 500, 50, 160};
      m.tau_max = 150;
      m.q_min = -3;
      m.q_max = 3;
      driver(j).ranges = m.ranges;
    }
    // joint 4 (RF HFE): reversed, geared 2:1, offset 0.3 rad
    cfg.joints[4].direction = -1;
    cfg.joints[4].gear = 2;
    cfg.joints[4].offset = 0.3;
    cfg.joints[4].tau_max = 150;
    cfg.imu.enabled = true;
    cfg.imu.bus = 4;
    CanIface* ptrs[5];
    for (int b = 0; b < 5; ++b) ptrs[b] = bus[static_cast<std::size_t>(b)].get();
    hal = std::make_unique<CanHal>(cfg, ptrs, 5, &fakeClock);
  }
  test::FakeDriver& driver(int j) {
    return bus[static_cast<std::size_t>(j / 3)]->driver(static_cast<std::uint8_t>(1 + j % 3));
  }
  void pushImu() {
    const double q[4] = {1, 0, 0, 0}, w[3] = {0.1, -0.2, 0.3}, a[3] = {0, 0, 9.81};
    CanFrame f[3];
    imu::encode(0x7A0, q, w, a, 1, f);
    for (auto& x : f) bus[4]->push(x);
  }
  void start() {
    ASSERT_EQ(hal->configure(), HalResult::kOk);
    ASSERT_EQ(hal->activate(), HalResult::kOk);
  }
};

TEST(CanHal, StartupReadsPositionsBeforeEnabling) {
  Rig r;
  for (int j = 0; j < kNj; ++j) r.driver(j).p = 0.01 * j;
  r.start();
  for (int j = 0; j < kNj; ++j) {
    const auto& d = r.driver(j);
    ASSERT_GE(d.kinds.size(), 3u) << j;
    // first a zero command (no torque) answered with the position, then enter motor mode,
    // then a damping command
    EXPECT_EQ(d.kinds[0], MitCodec::DriverFrame::kCommand) << j;
    EXPECT_NEAR(d.commands[0].kp, 0, 1e-12);
    EXPECT_NEAR(d.commands[0].kd, 0, 1e-12);
    EXPECT_NEAR(d.commands[0].t_ff, 0, 36.0 * 320 / 4095 / 2 / 36);  // half a torque code
    EXPECT_EQ(d.kinds[1], MitCodec::DriverFrame::kEnter) << j;
    EXPECT_EQ(d.kinds[2], MitCodec::DriverFrame::kCommand) << j;
    EXPECT_TRUE(d.motor_mode);
  }
  // joint 4 damping command on the motor side: kd_damp / gear^2 = 1
  EXPECT_NEAR(r.driver(4).commands.back().kd, 1.0, 50.0 / 4095);
  EXPECT_NEAR(r.driver(0).commands.back().kd, 4.0, 50.0 / 4095);
  EXPECT_EQ(r.hal->state(), HalState::kActive);
}

TEST(CanHal, StartupFailsOnSilentDriverNamingIt) {
  Rig r;
  r.cfg.startup_timeout = 0.02;
  r.driver(7).silent = true;
  CanIface* ptrs[5];
  for (int b = 0; b < 5; ++b) ptrs[b] = r.bus[static_cast<std::size_t>(b)].get();
  CanHal hal(r.cfg, ptrs, 5);  // real clock: the timeout is real time
  ASSERT_EQ(hal.configure(), HalResult::kOk);
  EXPECT_EQ(hal.activate(), HalResult::kTimeout);
  EXPECT_EQ(hal.startupFaultJoint(), 7);
  // Nobody was put in motor mode.
  for (int j = 0; j < kNj; ++j) EXPECT_FALSE(r.driver(j).motor_mode) << j;
}

TEST(CanHal, StartupRefusesImplausiblePosition) {
  Rig r;
  r.driver(2).p = 5.0;  // outside q range [-3, 3]
  r.cfg.startup_timeout = 0.02;
  CanIface* ptrs[5];
  for (int b = 0; b < 5; ++b) ptrs[b] = r.bus[static_cast<std::size_t>(b)].get();
  CanHal hal(r.cfg, ptrs, 5);
  ASSERT_EQ(hal.configure(), HalResult::kOk);
  EXPECT_EQ(hal.activate(), HalResult::kHardwareFault);
  EXPECT_EQ(hal.startupFaultJoint(), 2);
  for (int j = 0; j < kNj; ++j) EXPECT_FALSE(r.driver(j).motor_mode) << j;
}

TEST(CanHal, ConfigureRefusesOverloadedBus) {
  Rig r;
  r.cfg.imu.bus = 0;  // IMU frames on a leg bus: 115.5% load
  CanIface* ptrs[5];
  for (int b = 0; b < 5; ++b) ptrs[b] = r.bus[static_cast<std::size_t>(b)].get();
  CanHal hal(r.cfg, ptrs, 5, &fakeClock);
  EXPECT_EQ(hal.configure(), HalResult::kConfigError);
  EXPECT_FALSE(hal.configCheck().ok);
  EXPECT_EQ(hal.configCheck().bus, 0);
  EXPECT_NEAR(hal.configCheck().loads[0].load, 1.155, 1e-9);
}

TEST(CanHal, MapsUnitsBothWays) {
  Rig r;
  r.start();
  r.driver(4).p = 1.0;  // -> q = -1.0 / 2 + 0.3 = -0.2
  r.driver(4).v = 4.0;  // -> qd = -2
  r.driver(4).t = 5.0;  // -> tau = -10
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kTorque);
  cmd.tau_ff[4] = 10;    // motor: -5 N m
  cmd.q_ref[4] = -0.2;   // motor: 1.0 rad
  cmd.kp[4] = 40;        // motor: 10
  cmd.kd[4] = 8;         // motor: 2
  cmd.tau_ff[0] = 1000;  // clamped to tau_max 150
  r.pushImu();
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  SensorData s;
  ASSERT_EQ(r.hal->read(s), HalResult::kOk);
  const MotorCommand& m = r.driver(4).commands.back();
  EXPECT_NEAR(m.t_ff, -5.0, 320.0 / 4095);
  EXPECT_NEAR(m.p_des, 1.0, 25.0 / 65535);
  EXPECT_NEAR(m.kp, 10.0, 500.0 / 4095);
  EXPECT_NEAR(m.kd, 2.0, 50.0 / 4095);
  EXPECT_NEAR(r.driver(0).commands.back().t_ff, 150.0, 320.0 / 4095);
  EXPECT_NEAR(s.q[4], -0.2, 25.0 / 65535);
  EXPECT_NEAR(s.qd[4], -2.0, 60.0 / 4095);
  EXPECT_NEAR(s.tau[4], -10.0, 2 * 320.0 / 4095);
  EXPECT_EQ(s.joint_status[4], status::kOk);
  EXPECT_TRUE(s.allOk());
  EXPECT_NEAR(s.imu.B_omega[2], 0.3, 1e-3);
  EXPECT_NEAR(s.imu.B_acc[2], 9.81, 2e-3);
}

TEST(CanHal, DampingGainComesFromTheHalConfig) {
  Rig r;
  r.start();
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kDamping);
  cmd.kd.setConstant(40);  // ignored: damping uses kd_damp
  cmd.kp.setConstant(400);
  cmd.tau_ff.setConstant(100);
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  for (int j = 0; j < kNj; ++j) {
    const MotorCommand& m = r.driver(j).commands.back();
    EXPECT_NEAR(m.kp, 0, 1e-12) << j;
    EXPECT_NEAR(m.kd, j == 4 ? 1.0 : 4.0, 50.0 / 4095) << j;
    EXPECT_NEAR(m.t_ff, 0, 320.0 / 4095) << j;
  }
  // An invalid command (NaN) also ends in damping (Hal::write), at the config's gain.
  cmd.setAll(JointMode::kTorque);
  cmd.tau_ff[3] = std::nan("");
  EXPECT_EQ(r.hal->write(cmd), HalResult::kInvalidCommand);
  EXPECT_NEAR(r.driver(3).commands.back().kd, 4.0, 50.0 / 4095);
  EXPECT_NEAR(r.driver(3).commands.back().t_ff, 0, 320.0 / 4095);
}

TEST(CanHal, MissingRepliesCountedAndFlagged) {
  Rig r;
  r.start();
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kDamping);
  SensorData s;
  r.pushImu();
  ASSERT_EQ(r.hal->read(s), HalResult::kOk);  // the damping command of activate()
  r.driver(5).drop_next = 1;
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  r.pushImu();
  EXPECT_EQ(r.hal->read(s), HalResult::kTimeout);
  EXPECT_EQ(s.joint_status[5], status::kStale);  // within the deadline: stale only
  EXPECT_EQ(s.joint_status[4], status::kOk);
  EXPECT_EQ(r.hal->stats().missing_replies, 1u);
  EXPECT_EQ(r.hal->stats().joint_missing[5], 1u);
  EXPECT_EQ(r.bus[1]->stats().timeouts, 1u);
  // A silent driver: past the reply deadline it is kCommError as well, and its stamp ages
  // (what the controller's sensor_timeout rule reads).
  r.driver(5).silent = true;
  const double t_last = s.joint_stamp[5];
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
    g_now += 1e-3;
    (void)r.hal->read(s);
  }
  EXPECT_EQ(s.joint_status[5], status::kStale | status::kCommError);
  EXPECT_EQ(s.joint_stamp[5], t_last);
  EXPECT_GT(s.stamp - s.joint_stamp[5], 0.005);
  EXPECT_EQ(r.hal->stats().joint_missing[5], 6u);
  // The IMU was silent too.
  EXPECT_NE(s.imu.status & status::kStale, 0);
}

TEST(CanHal, CorruptFramesCountedNotUsed) {
  Rig r;
  r.start();
  SensorData s;
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kDamping);
  (void)r.hal->read(s);
  r.driver(0).bad_length_next = 1;
  r.driver(1).wrong_id_next = 1;
  r.bus[2]->push([] {  // a frame from outside the protocol
    CanFrame f;
    f.id = 0x123;
    f.len = 2;
    return f;
  }());
  r.bus[3]->push([] {  // an extended frame on the reply id
    CanFrame f;
    f.id = 0;
    f.extended = true;
    f.len = 6;
    return f;
  }());
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  (void)r.hal->read(s);
  EXPECT_EQ(r.hal->stats().wrong_length, 1u);
  EXPECT_EQ(r.hal->stats().wrong_id, 1u);
  EXPECT_EQ(r.hal->stats().unexpected_frames, 2u);
  EXPECT_EQ(s.joint_status[0] & status::kStale, status::kStale);
  EXPECT_EQ(s.joint_status[1] & status::kStale, status::kStale);
  EXPECT_EQ(r.hal->stats().joint_missing[0], 1u);
}

TEST(CanHal, OutOfRangeFlagged) {
  Rig r;
  r.start();
  SensorData s;
  (void)r.hal->read(s);
  r.driver(9).p = 20;  // beyond p_max: the code saturates
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kDamping);
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  (void)r.hal->read(s);
  EXPECT_NE(s.joint_status[9] & status::kOutOfRange, 0);
  EXPECT_EQ(r.hal->stats().joint_out_of_range[9], 1u);
  r.driver(9).p = 0.5;
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  (void)r.hal->read(s);
  EXPECT_EQ(s.joint_status[9] & status::kOutOfRange, 0);
  EXPECT_NEAR(s.q[9], 0.5, 1e-3);
}

TEST(CanHal, ErrorFramesAndBusOffLatchedUntilExplicitRecovery) {
  Rig r;
  r.start();
  SensorData s;
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kDamping);
  (void)r.hal->read(s);
  CanFrame err;
  err.error = true;
  err.id = CAN_ERR_PROT;
  err.len = 8;
  r.bus[1]->push(err);
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  (void)r.hal->read(s);
  EXPECT_EQ(r.hal->stats().error_frames, 1u);
  EXPECT_NE(s.joint_status[3] & status::kCommError, 0);
  EXPECT_EQ(s.joint_status[3] & status::kDriverFault, 0);
  EXPECT_EQ(s.joint_status[0] & status::kCommError, 0);
  // Bus-off reported by an error frame (SocketCAN's way) on bus 2.
  err.id = CAN_ERR_BUSOFF;
  r.bus[2]->push(err);
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);
  (void)r.hal->read(s);
  EXPECT_EQ(r.hal->stats().bus_off_events, 1u);
  for (int j = 6; j < 9; ++j)
    EXPECT_NE(s.joint_status[static_cast<std::size_t>(j)] & status::kDriverFault, 0);
  EXPECT_EQ(s.joint_status[5] & status::kDriverFault, 0);
  // Bus-off reported by the transport's stats on bus 3.
  r.bus[3]->setBusOff(true);
  (void)r.hal->write(cmd);
  (void)r.hal->read(s);
  EXPECT_EQ(r.hal->stats().bus_off_events, 2u);
  EXPECT_NE(s.joint_status[9] & status::kDriverFault, 0);
  // The bus comes back: still latched (no silent recovery).
  r.bus[3]->setBusOff(false);
  for (int k = 0; k < 3; ++k) {
    (void)r.hal->write(cmd);
    (void)r.hal->read(s);
  }
  EXPECT_NE(s.joint_status[9] & status::kDriverFault, 0);
  EXPECT_NE(s.joint_status[6] & status::kDriverFault, 0);
  // Explicit recovery: deactivate, configure, activate.
  ASSERT_EQ(r.hal->deactivate(), HalResult::kOk);
  for (int j = 0; j < kNj; ++j) EXPECT_FALSE(r.driver(j).motor_mode) << j;
  r.start();
  r.pushImu();
  (void)r.hal->read(s);
  for (int j = 0; j < kNj; ++j)
    EXPECT_EQ(s.joint_status[static_cast<std::size_t>(j)], status::kOk) << j;
}

/// After one read: a command to every driver; joint 0's answer (q = 0.7) reaches its queue
/// at once (stamp: the returned time) and the clock then runs on `read_after` [s] before the
/// caller's next read.
double answerJoint0ThenWait(Rig& r, double read_after) {
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kDamping);
  SensorData s;
  (void)r.hal->read(s);
  r.driver(0).silent = true;
  EXPECT_EQ(r.hal->write(cmd), HalResult::kOk);
  CanFrame f;
  const MitCodec codec(r.cfg.joints[0].ranges, 0);
  codec.encodeReplyDriver(1, 0.7, 0, 0, f);
  const double received = g_now;
  f.stamp = received;
  r.bus[0]->push(f);
  g_now += read_after;
  return received;
}

TEST(CanHal, AnswerReadLateIsUsedWithItsReceiveStamp) {
  Rig r;
  r.start();
  // Joint 0's answer to this command reaches the queue at once, but the loop reads it 10 ms
  // later (a late wake-up): it is the driver's newest data, so it is used, and its receive
  // stamp tells the controller how old it is (sensor_timeout judges; here kCommError, older
  // than reply_deadline). Dropping it left joint 0 on the data before it, older still.
  const double received = answerJoint0ThenWait(r, 0.010);
  SensorData s;
  ASSERT_EQ(r.hal->read(s), HalResult::kOk);  // answered: not missing
  EXPECT_NEAR(s.q[0], 0.7, 1e-3);
  EXPECT_DOUBLE_EQ(s.joint_stamp[0], received);
  EXPECT_EQ(s.joint_status[0] & status::kStale, 0);
  EXPECT_NE(s.joint_status[0] & status::kCommError, 0);
  // (the other drivers' answers carry no stamp, so they are received "now": not late)
  EXPECT_EQ(r.hal->stats().late_reads, 1u);
  EXPECT_EQ(r.hal->stats().stale_replies, 0u);
  EXPECT_EQ(r.hal->stats().missing_replies, 0u);
}

TEST(CanHal, AnswerHeldForSecondsKeepsItsAge) {
  Rig r;
  r.start();
  // A frame the transport held through a 2 s stall: its stamp is kept, so the joint's age is
  // 2 s and the controller's sensor_timeout trips (the Hal once replaced a stamp more than
  // 1 s old by the read time: the stalled data looked fresh).
  const double received = answerJoint0ThenWait(r, 2.0);
  SensorData s;
  (void)r.hal->read(s);
  EXPECT_DOUBLE_EQ(s.joint_stamp[0], received);
  EXPECT_GT(s.stamp - s.joint_stamp[0], 1.9);
  EXPECT_NE(s.joint_status[0] & status::kCommError, 0);
  EXPECT_EQ(r.hal->stats().late_reads, 1u);
}

TEST(CanHal, ActivateDropsFramesQueuedBeforeIt) {
  Rig r;
  r.driver(2).p = 0.1;
  // A frame from before the start-up (say an answer to the last deactivate()) with a position
  // outside joint 2's range: were it taken as the answer to the start-up's first command, the
  // start-up would refuse a healthy driver (or accept a stale plausible position).
  CanFrame f;
  const MitCodec codec(r.cfg.joints[2].ranges, 0);
  codec.encodeReplyDriver(3, 5.0, 0, 0, f);
  r.bus[0]->push(f);
  r.start();
  SensorData s;
  (void)r.hal->read(s);
  EXPECT_NEAR(s.q[2], 0.1, 1e-3);
  EXPECT_EQ(r.hal->stats().out_of_range, 0u);
}

TEST(CanHal, RepliesWithNoneOutstandingDropped) {
  Rig r;
  r.start();
  SensorData s;
  ActuatorCommand cmd;
  cmd.setAll(JointMode::kDamping);
  (void)r.hal->read(s);
  // A reply when none is outstanding (e.g. the answer to an earlier tick's command, or a
  // duplicate): an MIT driver answers each frame once, so it is late. Not used.
  CanFrame f;
  const MitCodec codec(r.cfg.joints[0].ranges, 0);
  codec.encodeReplyDriver(2, 0.9, 0, 0, f);
  f.stamp = g_now;
  r.bus[0]->push(f);
  (void)r.hal->read(s);
  EXPECT_EQ(r.hal->stats().stale_replies, 1u);
  EXPECT_NE(s.q[1], 0.9);
  // With a command outstanding, the first reply is used and a second one is late.
  r.driver(1).p = 0.4;
  ASSERT_EQ(r.hal->write(cmd), HalResult::kOk);  // the fake driver answers (0.4)
  codec.encodeReplyDriver(2, 0.9, 0, 0, f);
  f.stamp = g_now;
  r.bus[0]->push(f);
  (void)r.hal->read(s);
  EXPECT_NEAR(s.q[1], 0.4, 1e-3);
  EXPECT_EQ(r.hal->stats().stale_replies, 2u);
}

}  // namespace
}  // namespace wbc::hal::can
