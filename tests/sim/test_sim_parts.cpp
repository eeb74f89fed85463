// tests/sim — simulator parts: terrain and scenario parsing, terrain geometry vs
// MuJoCo contacts, the SimHal sensor path (no ground truth, sensor models).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "registry.hpp"
#include "robot_params.hpp"
#include "scenario.hpp"
#include "sim_hal.hpp"
#include "terrain.hpp"
#include "world.hpp"

namespace wbc::sim {
namespace {

TEST(TerrainSpec, ParsesEveryKind) {
  TerrainSpec t;
  std::string e;
  ASSERT_TRUE(parseTerrain("flat", t, e)) << e;
  EXPECT_EQ(t.type, TerrainType::kFlat);
  ASSERT_TRUE(parseTerrain("slope:10", t, e)) << e;
  EXPECT_NEAR(t.slope_rad, 10 * M_PI / 180, 1e-12);
  ASSERT_TRUE(parseTerrain("heightfield:0.05,0.1,7", t, e)) << e;
  EXPECT_EQ(t.type, TerrainType::kHeightfield);
  EXPECT_TRUE(t.has_seed);
  EXPECT_EQ(t.seed, 7u);
  ASSERT_TRUE(parseTerrain("steps:0.1,0.3", t, e)) << e;
  EXPECT_EQ(t.step_count, 8);
  ASSERT_TRUE(parseTerrain("boxes:0.08,0.3", t, e)) << e;
  EXPECT_DOUBLE_EQ(t.box_size, 0.3);
}

TEST(TerrainSpec, RejectsBadSpecsWithAMessage) {
  TerrainSpec t;
  for (const char* bad : {"moon", "slope", "slope:abc", "slope:nan", "slope:80", "heightfield:0.1",
                          "steps:0.1", "boxes:-1", "flat:3", "heightfield:0.1,0.05,1.5"}) {
    std::string e;
    EXPECT_FALSE(parseTerrain(bad, t, e)) << bad;
    EXPECT_NE(e.find(bad), std::string::npos) << "message must name the spec: " << e;
  }
}

TEST(Scenario, ScheduleCarriesFieldsOver) {
  Scenario s;
  std::string e;
  ASSERT_TRUE(
      parseScenario("duration 12\nterrain slope:5\n# comment\nat 0 gait=trot vx=0.2\n"
                    "at 5 wz=0.3   # turn\npush 3 fx=100 dur=0.2\nimpulse 4 py=10 dur=0.1\n",
                    "s", s, e))
      << e;
  EXPECT_DOUBLE_EQ(s.duration, 12);
  EXPECT_EQ(s.terrain, "slope:5");
  EXPECT_EQ(s.commandAt(1).gait, Gait::kTrot);
  EXPECT_DOUBLE_EQ(s.commandAt(1).vx, 0.2);
  EXPECT_DOUBLE_EQ(s.commandAt(1).wz, 0.0);
  EXPECT_DOUBLE_EQ(s.commandAt(6).vx, 0.2);  // carried over
  EXPECT_DOUBLE_EQ(s.commandAt(6).wz, 0.3);
  EXPECT_DOUBLE_EQ(s.forceAt(3.1)[0], 100);
  EXPECT_DOUBLE_EQ(s.forceAt(3.3)[0], 0);
  EXPECT_NEAR(s.forceAt(4.05)[1], 100, 1e-9);  // 10 N s over 0.1 s
}

TEST(Scenario, ErrorsNameFileLineAndProblem) {
  struct Case {
    const char* text;
    const char* expect;
  };
  for (const Case& c :
       {Case{"at 0 vx=0.1\nat 1 vx=nan\n", "f.txt:2: value of 'vx' is not finite"},
        Case{"at 0 vx=inf\n", "not finite"}, Case{"at 0 speed=1\n", "unknown key 'speed'"},
        Case{"at 2 vx=1\nat 1 vx=0\n", "before the previous"},
        Case{"walk fast\n", "unknown statement 'walk'"}, Case{"at nan vx=1\n", "finite time"},
        Case{"at 0 gait=gallop\n", "unknown gait"},
        Case{"push 1 fx=10 dur=0\n", "'dur' must be > 0"}, Case{"at 0 vx\n", "expected key=value"},
        Case{"duration -3\n", "duration"}}) {
    Scenario s;
    std::string e;
    EXPECT_FALSE(parseScenario(c.text, "f.txt", s, e)) << c.text;
    EXPECT_NE(e.find(c.expect), std::string::npos) << "got: " << e;
  }
}

WorldConfig hyqConfig(const char* terrain = "flat") {
  WorldConfig c;
  c.robot = "hyq";
  std::string e;
  EXPECT_TRUE(parseTerrain(terrain, c.terrain, e)) << e;
  ControllerParams p;
  std::string pe;
  EXPECT_TRUE(loadRobotParams("hyq", "", p, pe)) << pe;
  for (int i = 0; i < kSimJoints; ++i) c.q_init[static_cast<std::size_t>(i)] = p.q_nominal[i];
  c.has_q_init = true;
  return c;
}

TEST(World, BuildsFromTheUrdfWithLimitsAndMass) {
  std::string e;
  auto w = World::create(hyqConfig(), e);
  ASSERT_TRUE(w) << e;
  EXPECT_EQ(w->model()->nu, 12);
  EXPECT_EQ(w->model()->nv, 18);
  EXPECT_NEAR(w->model()->body_subtreemass[1], findRobotModel("hyq")->constants->total_mass, 1e-9);
  for (int i = 0; i < kSimJoints; ++i) EXPECT_DOUBLE_EQ(w->effortLimit(i), 150.0);
  EXPECT_EQ(w->model()->opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(w->model()->opt.cone, mjCONE_ELLIPTIC);
}

/// Drops the robot (joints held by PD) at (x, y) and compares the resting foot
/// spheres with the terrain's own height function: checks MuJoCo's geometry and
/// the ground-truth height query agree (orientation of the heightfield grid, slope sign...).
void dropAndCompare(const char* terrain, double x, double y, double tol) {
  std::string e;
  auto w = World::create(hyqConfig(terrain), e);
  ASSERT_TRUE(w) << e;
  std::array<double, 12> q0{};
  for (int i = 0; i < 12; ++i) q0[static_cast<std::size_t>(i)] = w->jointPos(i);
  const double z = w->terrain().height(x, y) + 0.7;
  w->setBaseState({x, y, z}, {1, 0, 0, 0}, {0, 0, 0}, {0, 0, 0});
  for (int k = 0; k < 1500; ++k) {
    std::array<double, 12> tau{};
    for (int i = 0; i < 12; ++i)
      tau[static_cast<std::size_t>(i)] =
          400 * (q0[static_cast<std::size_t>(i)] - w->jointPos(i)) - 15 * w->jointVel(i);
    w->setJointTorques(tau);
    w->step();
  }
  const GroundTruth g = w->groundTruth();
  int touching = 0;
  double err_sum = 0;
  for (int f = 0; f < kSimFeet; ++f) {
    if (!g.contact[static_cast<std::size_t>(f)]) continue;
    ++touching;
    const auto& p = g.W_p_foot[static_cast<std::size_t>(f)];
    constexpr double r = 0.02;  // HyQ foot sphere radius (hyq.urdf)
    err_sum += std::abs(p[2] - r - w->terrain().height(p[0], p[1]));
  }
  EXPECT_GE(touching, 3) << terrain;
  EXPECT_LT(err_sum / std::max(touching, 1), tol) << terrain;
}

TEST(World, TerrainGeometryMatchesHeightQuery) {
  dropAndCompare("flat", 0, 0, 0.004);
  dropAndCompare("slope:8", 0.5, 0, 0.006);
  dropAndCompare("heightfield:0.04,0.1,3", 4.3, -2.7, 0.006);
  dropAndCompare("boxes:0.05,1.0,5", 1.5, -1.5, 0.004);  // all four feet on tile (0, 0)
  dropAndCompare("steps:0.08,1.2", 2.8, 0, 0.004);  // all four feet on tread 1 (x 2.2..3.4, z 0.16)
}

TEST(World, SpawnsAboveTheTerrain) {
  std::string e;
  for (const char* t :
       {"flat", "slope:10", "heightfield:0.05,0.05", "steps:0.1,0.3", "boxes:0.08"}) {
    auto w = World::create(hyqConfig(t), e);
    ASSERT_TRUE(w) << t << ": " << e;
    const GroundTruth g = w->groundTruth();
    for (const auto& p : g.W_p_foot)
      EXPECT_GT(p[2] - 0.02 - w->terrain().height(p[0], p[1]), 0.0) << t;
    EXPECT_FALSE(g.trunk_contact);
  }
}

hal::SensorData readOnce(SimHal& hal) {
  hal::SensorData s;
  EXPECT_EQ(hal.read(s), hal::HalResult::kOk);
  return s;
}

/// The controller-facing path carries no ground truth: two worlds whose robots
/// differ only in base position and base linear velocity (the quantities a robot
/// cannot measure) give bit-identical SensorData, at once and after stepping.
TEST(SimHal, SensorDataCarriesNoBasePositionOrVelocity) {
  std::string e;
  auto wa = World::create(hyqConfig(), e);
  auto wb = World::create(hyqConfig(), e);
  ASSERT_TRUE(wa && wb) << e;
  std::array<double, 12> q{}, qd{};
  for (int i = 0; i < 12; ++i) {
    q[static_cast<std::size_t>(i)] = wa->jointPos(i) + 0.01 * i;
    qd[static_cast<std::size_t>(i)] = 0.1 * (i - 6);
  }
  const std::array<double, 4> quat = {0.9950041652780258, 0.0998334166468282, 0.0, 0.0};
  wa->setJointState(q, qd);
  wb->setJointState(q, qd);
  // In the air (no contacts), different places and linear velocities, same orientation and rate.
  wa->setBaseState({0, 0, 3}, quat, {0, 0, 0}, {0.2, -0.1, 0.3});
  wb->setBaseState({7, -4, 9}, quat, {1.5, -0.8, 2.0}, {0.2, -0.1, 0.3});
  SimHal ha(*wa, SimHalConfig{}), hb(*wb, SimHalConfig{});
  ASSERT_EQ(ha.configure(), hal::HalResult::kOk);
  ASSERT_EQ(hb.configure(), hal::HalResult::kOk);
  ASSERT_EQ(ha.activate(), hal::HalResult::kOk);
  ASSERT_EQ(hb.activate(), hal::HalResult::kOk);
  // Ground truth differs (so this test can fail)...
  EXPECT_GT(std::abs(wa->groundTruth().W_p_base[0] - wb->groundTruth().W_p_base[0]), 1.0);
  EXPECT_GT(std::abs(wa->groundTruth().W_v_base[2] - wb->groundTruth().W_v_base[2]), 1.0);
  // ...the sensors do not.
  for (int tick = 0; tick < 200; ++tick) {
    const hal::SensorData a = readOnce(ha), b = readOnce(hb);
    const double tol = tick == 0 ? 0.0 : 1e-9;  // after stepping: identical up to round-off
    for (int i = 0; i < kNj; ++i) {
      EXPECT_NEAR(a.q[i], b.q[i], tol);
      EXPECT_NEAR(a.qd[i], b.qd[i], tol);
      EXPECT_NEAR(a.tau[i], b.tau[i], tol);
    }
    EXPECT_NEAR((a.imu.W_q_B.coeffs() - b.imu.W_q_B.coeffs()).norm(), 0.0, tol);
    EXPECT_NEAR((a.imu.B_omega - b.imu.B_omega).norm(), 0.0, tol);
    // The accelerometer goes through MuJoCo's spatial accelerations, which are formed
    // in world coordinates: equal up to round-off (1e-15), not bit for bit.
    EXPECT_NEAR((a.imu.B_acc - b.imu.B_acc).norm(), 0.0, 1e-9);
    EXPECT_EQ(a.stamp, b.stamp);
    if (tick == 0) {
      EXPECT_EQ(std::memcmp(a.q.data(), b.q.data(), sizeof(Scalar) * kNj), 0);
      EXPECT_EQ(std::memcmp(a.qd.data(), b.qd.data(), sizeof(Scalar) * kNj), 0);
      EXPECT_EQ(std::memcmp(a.tau.data(), b.tau.data(), sizeof(Scalar) * kNj), 0);
      EXPECT_EQ(
          std::memcmp(a.imu.W_q_B.coeffs().data(), b.imu.W_q_B.coeffs().data(), sizeof(Scalar) * 4),
          0);
      EXPECT_EQ(std::memcmp(a.imu.B_omega.data(), b.imu.B_omega.data(), sizeof(Scalar) * 3), 0);
    }
    hal::ActuatorCommand c;
    c.setAll(hal::JointMode::kTorque);
    c.q_ref = a.q;
    c.kp.setConstant(50);
    ASSERT_EQ(ha.write(c), hal::HalResult::kOk);
    ASSERT_EQ(hb.write(c), hal::HalResult::kOk);
    ha.advance();
    hb.advance();
  }
}

TEST(SimHal, ReportsTheImuInTheBaseFrameAndTheAppliedTorque) {
  std::string e;
  auto w = World::create(hyqConfig(), e);
  ASSERT_TRUE(w) << e;
  SimHal hal(*w, SimHalConfig{});
  ASSERT_EQ(hal.configure(), hal::HalResult::kOk);
  ASSERT_EQ(hal.activate(), hal::HalResult::kOk);
  hal::ActuatorCommand c;
  c.setAll(hal::JointMode::kTorque);
  c.tau_ff.setConstant(7.5);
  ASSERT_EQ(hal.write(c), hal::HalResult::kOk);
  hal.advance();
  const hal::SensorData s = readOnce(hal);
  for (int i = 0; i < kNj; ++i) EXPECT_DOUBLE_EQ(s.tau[i], 7.5);  // the torque applied
  const GroundTruth g = w->groundTruth();
  const Quat gq(g.W_q_base[0], g.W_q_base[1], g.W_q_base[2], g.W_q_base[3]);
  EXPECT_LT(gq.angularDistance(s.imu.W_q_B), 1e-9);
  EXPECT_TRUE(s.allOk());
}

TEST(SimHal, SensorModelsAreOffByDefaultAndWorkWhenOn) {
  std::string e;
  auto w = World::create(hyqConfig(), e);
  ASSERT_TRUE(w) << e;
  {
    SimHal hal(*w, SimHalConfig{});
    ASSERT_EQ(hal.configure(), hal::HalResult::kOk);
    ASSERT_EQ(hal.activate(), hal::HalResult::kOk);
    const hal::SensorData s = readOnce(hal);
    for (int i = 0; i < kNj; ++i) EXPECT_EQ(s.q[i], w->jointPos(i));  // ideal
  }
  SimHalConfig cfg;
  cfg.noise.encoder_bits = 12;
  cfg.noise.gyro_bias = {0.01, -0.02, 0.03};
  cfg.noise.tau_noise = 0.5;
  SimHal hal(*w, cfg);
  ASSERT_EQ(hal.configure(), hal::HalResult::kOk);
  ASSERT_EQ(hal.activate(), hal::HalResult::kOk);
  const hal::SensorData s = readOnce(hal);
  const double res = 2 * M_PI / 4096;
  for (int i = 0; i < kNj; ++i) {
    EXPECT_NEAR(std::remainder(s.q[i], res), 0.0, 1e-9) << "quantised to counts";
    EXPECT_LE(std::abs(s.q[i] - w->jointPos(i)), res / 2 + 1e-12);
  }
  EXPECT_NEAR(s.imu.B_omega.x(), 0.01, 1e-9);  // at rest: bias only
  EXPECT_NEAR(s.imu.B_omega.z(), 0.03, 1e-9);
  double var = 0;
  for (int i = 0; i < kNj; ++i) var += s.tau[i] * s.tau[i];
  EXPECT_GT(var, 0.0);  // zero applied torque + noise
}

TEST(SimHal, RejectsAControlPeriodThatIsNotAMultipleOfTheTimestep) {
  std::string e;
  auto w = World::create(hyqConfig(), e);
  ASSERT_TRUE(w) << e;
  SimHalConfig cfg;
  cfg.control_period = 0.0015;
  SimHal hal(*w, cfg);
  EXPECT_EQ(hal.configure(), hal::HalResult::kConfigError);
  cfg.control_period = 0.002;
  SimHal hal2(*w, cfg);
  EXPECT_EQ(hal2.configure(), hal::HalResult::kOk);
  EXPECT_EQ(hal2.substeps(), 2);
}

}  // namespace
}  // namespace wbc::sim
