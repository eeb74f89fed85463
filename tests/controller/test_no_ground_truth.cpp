// tests/controller — issue 5, item 5: the controller is fed no ground truth.
//
// tests/sim (SimHal.SensorDataCarriesNoBasePositionOrVelocity) shows the HAL's
// SensorData does not carry the base position or linear velocity. These tests
// show it at the controller's output, in closed loop, for both robots:
//
//  1. MirroredWorldBitIdenticalCommands: world A walks in closed loop under
//     controller A. World B is, every tick, set to A's joint state, joint
//     torques, base orientation and angular velocity, but with the base moved
//     by (5, -3, 0) m and its linear velocity offset by (1.5, -0.8, 0.4) m/s
//     (MuJoCo recomputes all of B's derived quantities and sensors from that
//     state). Controller B, configured identically, reads B through its own
//     SimHal. Joint data, IMU orientation and gyro are then bit-identical, the
//     ground truth is not. The accelerometer, which sees the changed contact
//     dynamics, is not either: it is a measurement (eq. 18's inertial term reads it),
//     so where the robot's params read it (contact_accel_window > 0) B's controller
//     gets A's reading -> the ActuatorCommands must be bit-identical,
//     every tick, through stand-up and an omnidirectional trot. (A is re-set to
//     its own state the same way each tick, so that both worlds' sensors come
//     out of the same MuJoCo computation.)
//  2. TranslatedWorldSameCommands: two independently simulated worlds, B
//     spawned translated by (5, -3, 0) m. Physics in world coordinates differs
//     by round-off only (~1e-15 at the start), so the commands must agree to
//     round-off amplified by the QP for the whole run, whereas any use of the base
//     position would show up as an O(1) difference. The amplification: S1 is solved
//     with eq. 4 eliminated (firmware/wbc/base_elimination.hpp), whose Hessian holds
//     the internal-force directions at lambda = 1e-6 next to ~1e6 terms that cancel
//     in them, so a 1e-16 change of the sensors moves the internal forces, and the
//     torques, by ~1e-3 N m (measured max 1.3e-3 N m HyQ, 4.6e-3 ANYmal over the run;
//     < 1e-5 with eq. 4 as equality rows, whose force block is lambda I exactly). That
//     is below one step of the MIT drivers' 12-bit torque command (robots/*/hardware.yaml:
//     0.078 N m at HyQ's +-160 N m, 0.0088 at +-18). The bound is 2e-2 N m, rad, orders
//     under what a base-position term gives (gains x 5.8 m).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "sim_rig.hpp"

namespace wbc::test {
namespace {

constexpr std::array<double, 3> kOffset = {5.0, -3.0, 0.0};  ///< base translation of B [m]
constexpr std::array<double, 3> kDv = {1.5, -0.8, 0.4};      ///< linear velocity offset [m/s]

template <class A>
bool bitsEqual(const A& a, const A& b, int n) {
  return std::memcmp(a.data(), b.data(), sizeof(a.data()[0]) * static_cast<std::size_t>(n)) == 0;
}

/// What the controller is given, except the accelerometer (see the test): bit for bit.
bool sameMeasurements(const hal::SensorData& a, const hal::SensorData& b, std::string& what) {
  what.clear();
  if (a.stamp != b.stamp || a.seq != b.seq || a.imu.stamp != b.imu.stamp) what += " stamps";
  if (!bitsEqual(a.q, b.q, kNj)) what += " q";
  if (!bitsEqual(a.qd, b.qd, kNj)) what += " qd";
  if (!bitsEqual(a.tau, b.tau, kNj)) what += " tau";
  if (!bitsEqual(a.imu.W_q_B.coeffs(), b.imu.W_q_B.coeffs(), 4)) what += " imu_orientation";
  if (!bitsEqual(a.imu.B_omega, b.imu.B_omega, 3)) what += " gyro";
  if (a.joint_status != b.joint_status || a.joint_stamp != b.joint_stamp ||
      a.imu.status != b.imu.status)
    what += " status";
  return what.empty();
}

bool sameCommand(const hal::ActuatorCommand& a, const hal::ActuatorCommand& b) {
  return a.stamp == b.stamp && a.mode == b.mode && bitsEqual(a.tau_ff, b.tau_ff, kNj) &&
         bitsEqual(a.q_ref, b.q_ref, kNj) && bitsEqual(a.qd_ref, b.qd_ref, kNj) &&
         bitsEqual(a.kp, b.kp, kNj) && bitsEqual(a.kd, b.kd, kNj);
}

double maxDiff(const hal::ActuatorCommand& a, const hal::ActuatorCommand& b) {
  double d = 0;
  for (const VecJ hal::ActuatorCommand::*m :
       {&hal::ActuatorCommand::tau_ff, &hal::ActuatorCommand::q_ref, &hal::ActuatorCommand::qd_ref,
        &hal::ActuatorCommand::kp, &hal::ActuatorCommand::kd})
    d = std::max(d, static_cast<double>((a.*m - b.*m).cwiseAbs().maxCoeff()));
  return d;
}

/// The state one world is set to: joints (angles, rates, torques) and base pose/twist.
struct MirrorState {
  std::array<double, sim::kSimJoints> q{}, qd{}, tau{};
  std::array<double, 3> p{}, v{}, w{};
  std::array<double, 4> quat{};
};

MirrorState capture(SimRig& rig) {
  MirrorState s;
  const mjData* d = rig.world().data();
  for (int i = 0; i < sim::kSimJoints; ++i) {
    s.q[static_cast<std::size_t>(i)] = rig.world().jointPos(i);
    s.qd[static_cast<std::size_t>(i)] = rig.world().jointVel(i);
  }
  s.tau = rig.hal().appliedTorque();
  for (std::size_t i = 0; i < 3; ++i) {
    s.p[i] = d->qpos[i];
    s.v[i] = d->qvel[i];      // free joint: linear velocity in W
    s.w[i] = d->qvel[3 + i];  // angular velocity in B
  }
  for (std::size_t i = 0; i < 4; ++i) s.quat[i] = d->qpos[3 + i];
  return s;
}

/// Sets `rig`'s world to `s` with the base moved by `dp` and its linear velocity changed by
/// `dv`; MuJoCo recomputes everything derived (mj_forward), the sensors included.
void apply(SimRig& rig, const MirrorState& s, const std::array<double, 3>& dp,
           const std::array<double, 3>& dv) {
  rig.world().setJointTorques(s.tau);
  rig.world().setJointState(s.q, s.qd);
  rig.world().setBaseState({s.p[0] + dp[0], s.p[1] + dp[1], s.p[2] + dp[2]}, s.quat,
                           {s.v[0] + dv[0], s.v[1] + dv[1], s.v[2] + dv[2]}, s.w);
}

/// Stand, then an omnidirectional trot from t = 2 s (covers every stage of the tick).
sim::Scenario scenario() { return trotScenario(2.0, 0.2, 0.1, 0.2); }

class NoGroundTruth : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(nominalWorldConfig(GetParam(), wc_, error)) << error;
    ASSERT_TRUE(a_.init(wc_, error)) << error;
    ASSERT_TRUE(b_.init(wc_, error)) << error;
  }
  sim::WorldConfig wc_;
  SimRig a_, b_;
};

TEST_P(NoGroundTruth, MirroredWorldBitIdenticalCommands) {
  constexpr int kTicks = 6000;
  const sim::Scenario sc = scenario();
  int identical = 0, acc_differs = 0, trot_ticks = 0;
  double min_dp = 1e9, min_dv = 1e9;
  for (int k = 0; k < kTicks; ++k) {
    // B := A with the base moved and its linear velocity changed (all else copied). A is
    // re-set to its own state the same way, so both worlds' sensors come out of the same
    // MuJoCo computation (mj_forward; a plain step leaves the quaternion unrenormalised).
    const MirrorState st = capture(a_);
    apply(a_, st, {0, 0, 0}, {0, 0, 0});
    apply(b_, st, kOffset, kDv);
    const sim::GroundTruth ga = a_.world().groundTruth(), gb = b_.world().groundTruth();
    min_dp = std::min(min_dp,
                      std::hypot(gb.W_p_base[0] - ga.W_p_base[0], gb.W_p_base[1] - ga.W_p_base[1]));
    min_dv = std::min(min_dv,
                      std::hypot(gb.W_v_base[0] - ga.W_v_base[0], gb.W_v_base[1] - ga.W_v_base[1],
                                 gb.W_v_base[2] - ga.W_v_base[2]));

    a_.prepare(sc);
    b_.prepare(sc);
    std::string what;
    ASSERT_TRUE(sameMeasurements(a_.sensors(), b_.sensors(), what))
        << "tick " << k << ": the mirror differs in" << what << " (test set-up broken)";
    if (!bitsEqual(a_.sensors().imu.B_acc, b_.sensors().imu.B_acc, 3)) ++acc_differs;
    // The accelerometer is a measurement, read by eq. 18's inertial term
    // (contact_accel_window): B's reading differs because B's physics do (its feet slide at
    // the velocity offset), so where the params read it B is given A's, and the two
    // controllers see the same measurements exactly while the ground truth stays apart. A
    // window of 0 keeps B's own reading (ANYmal: the run shows the accelerometer unread).
    if (a_.params().contact_accel_window > 0)
      b_.mutableSensors().imu.B_acc = a_.sensors().imu.B_acc;
    a_.tick();
    b_.tick();
    ASSERT_TRUE(sameCommand(a_.actuation(), b_.actuation()))
        << "tick " << k << " (mode " << toString(a_.controller().mode())
        << "): same measurements, different ground truth, different command (max diff "
        << maxDiff(a_.actuation(), b_.actuation()) << ")";
    ++identical;
    if (a_.controller().mode() == Mode::kActive && a_.controller().telemetry().gait == Gait::kTrot)
      ++trot_ticks;
    a_.advance();
    b_.advance();  // keeps B's clock and HAL in step; its state is overwritten next tick
  }
  EXPECT_EQ(identical, kTicks);
  // The ground truth did differ (so the comparison means something), and so did B's own
  // accelerometer (so the copy above matters)...
  EXPECT_GT(min_dp, 5.8);
  EXPECT_GT(min_dv, 1.7);
  EXPECT_GT(acc_differs, 0);
  // ...and the run covered the active trot, not just the stand-up ramp.
  EXPECT_GT(trot_ticks, 3000);
  EXPECT_EQ(a_.controller().mode(), Mode::kActive);
  std::printf(
      "[ %s ] %d ticks bit-identical (%d trotting); base apart >= %.3f m, velocity apart >= %.3f "
      "m/s; accelerometer differed in %d ticks\n",
      GetParam(), identical, trot_ticks, min_dp, min_dv, acc_differs);
}

TEST_P(NoGroundTruth, TranslatedWorldSameCommands) {
  constexpr int kTicks = 8000;
  const sim::GroundTruth g = b_.world().groundTruth();
  b_.world().setBaseState(
      {g.W_p_base[0] + kOffset[0], g.W_p_base[1] + kOffset[1], g.W_p_base[2] + kOffset[2]},
      g.W_q_base, {0, 0, 0}, {0, 0, 0});
  const sim::Scenario sc = scenario();
  double max_cmd_diff = 0, max_tau = 0;
  int max_at = -1;
  for (int k = 0; k < kTicks; ++k) {
    a_.prepare(sc);
    b_.prepare(sc);
    a_.tick();
    b_.tick();
    const double d = maxDiff(a_.actuation(), b_.actuation());
    if (d > max_cmd_diff) max_cmd_diff = d, max_at = k;
    max_tau = std::max(max_tau, static_cast<double>(a_.actuation().tau_ff.cwiseAbs().maxCoeff()));
    a_.advance();
    b_.advance();
  }
  const sim::GroundTruth ga = a_.world().groundTruth(), gb = b_.world().groundTruth();
  EXPECT_NEAR(gb.W_p_base[0] - ga.W_p_base[0], kOffset[0], 1e-6);
  EXPECT_NEAR(gb.W_p_base[1] - ga.W_p_base[1], kOffset[1], 1e-6);
  EXPECT_GT(std::hypot(ga.W_p_base[0], ga.W_p_base[1]), 0.5) << "A did not walk";
  EXPECT_EQ(a_.controller().mode(), Mode::kActive);
  EXPECT_EQ(b_.controller().mode(), Mode::kActive);
  EXPECT_GT(max_tau, 10.0) << "commands are not trivially zero";
  EXPECT_LT(max_cmd_diff, 2e-2) << "at tick " << max_at;
  std::printf("[ %s ] %d ticks, worlds 5.83 m apart: max command difference %.3g (tick %d)\n",
              GetParam(), kTicks, max_cmd_diff, max_at);
}

INSTANTIATE_TEST_SUITE_P(Robots, NoGroundTruth, ::testing::Values("hyq", "anymal"),
                         [](const ::testing::TestParamInfo<const char*>& tp) {
                           return std::string(tp.param);
                         });

}  // namespace
}  // namespace wbc::test
