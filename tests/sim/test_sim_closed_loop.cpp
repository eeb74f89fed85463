// tests/sim — closed loop in MuJoCo: both robots stand with the stand-in
// controller and fall when it is off; same seed -> byte-identical logs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "runner.hpp"

namespace wbc::sim {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("wbc_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Columns `names` of a wbc-sim CSV log.
std::vector<std::vector<double>> columns(const std::string& path,
                                         const std::vector<std::string>& names) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::vector<int> idx;
  for (const auto& n : names) {
    const auto it = std::find(header.begin(), header.end(), n);
    EXPECT_NE(it, header.end()) << n;
    idx.push_back(static_cast<int>(it - header.begin()));
  }
  std::vector<std::vector<double>> out(names.size());
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) row.push_back(std::stod(v));
    for (std::size_t k = 0; k < idx.size(); ++k)
      out[k].push_back(row[static_cast<std::size_t>(idx[k])]);
  }
  return out;
}

RunConfig baseConfig(const char* robot, const char* controller, double duration) {
  RunConfig c;
  c.world.robot = robot;
  c.controller = controller;
  c.duration = duration;
  c.progress = false;
  c.scenario.events.push_back({0.0, OperatorCommand{}});
  return c;
}

class StandClosedLoop : public ::testing::TestWithParam<const char*> {};

/// Issue check: stand 10 s on flat ground: base height within 1 cm of its steady
/// value (after the 2 s stand-up ramp), trunk tilt < 0.02 rad all along, no fall.
TEST_P(StandClosedLoop, Stands10sOnFlatGround) {
  RunConfig c = baseConfig(GetParam(), "stand", 10.0);
  c.log_path = tempPath(std::string("stand_") + GetParam() + ".csv");
  c.log_every = 10;
  std::ostringstream out, err;
  const RunSummary s = runSim(c, out, err);
  ASSERT_EQ(s.exit_code, 0) << err.str() << out.str();
  EXPECT_FALSE(s.fell);
  EXPECT_NEAR(s.sim_time, 10.0, 1e-9);
  const auto cols =
      columns(c.log_path, {"t", "gt_height", "gt_tilt", "gt_x", "gt_y", "gt_LF_x", "gt_LF_y"});
  std::filesystem::remove(c.log_path);
  ASSERT_GT(cols[0].size(), 900u);
  double steady = 0;
  int n = 0;
  for (std::size_t i = 0; i < cols[0].size(); ++i)
    if (cols[0][i] >= 9.0) steady += cols[1][i], ++n;
  steady /= n;
  double max_dev = 0, max_tilt = 0;
  for (std::size_t i = 0; i < cols[0].size(); ++i) {
    max_tilt = std::max(max_tilt, cols[2][i]);
    if (cols[0][i] >= 2.0) max_dev = std::max(max_dev, std::abs(cols[1][i] - steady));
  }
  EXPECT_LT(max_dev, 0.01) << "steady height " << steady;
  // No creep of the base or of the feet on the ground once standing (soft-contact slip).
  double drift = 0, foot_drift = 0;
  std::size_t i2 = 0;
  while (cols[0][i2] < 2.0) ++i2;
  for (std::size_t i = i2; i < cols[0].size(); ++i) {
    drift = std::max(drift, std::hypot(cols[3][i] - cols[3][i2], cols[4][i] - cols[4][i2]));
    foot_drift =
        std::max(foot_drift, std::hypot(cols[5][i] - cols[5][i2], cols[6][i] - cols[6][i2]));
  }
  EXPECT_LT(drift, 0.005);
  EXPECT_LT(foot_drift, 0.002);
  EXPECT_LT(max_tilt, 0.02);
  EXPECT_GT(steady, 0.3);  // standing, not crouching on the trunk
  std::printf(
      "[ %s ] steady height %.4f m, max deviation after 2 s %.4f m, max tilt %.4f rad, %.1fx real "
      "time\n",
      GetParam(), steady, max_dev, max_tilt, s.realtime_factor);
}

/// ...and the fall is detected when the controller is off (motors disabled or damping only).
TEST_P(StandClosedLoop, FallsWhenTheControllerIsOff) {
  for (const char* ctl : {"none", "damp"}) {
    std::ostringstream out, err;
    const RunSummary s = runSim(baseConfig(GetParam(), ctl, 10.0), out, err);
    EXPECT_TRUE(s.fell) << ctl;
    EXPECT_EQ(s.exit_code, 1) << ctl;
    EXPECT_LT(s.fall_time, 3.0) << ctl;
    EXPECT_NE(out.str().find("FALL"), std::string::npos);
  }
}

/// The stand controller doubles as the stand-up phase: from a crouch it ramps the
/// robot up to the same steady height it holds when spawned standing.
TEST_P(StandClosedLoop, StandsUpFromACrouch) {
  RunConfig c = baseConfig(GetParam(), "stand", 5.0);
  std::ostringstream out, err;
  const RunSummary standing = runSim(c, out, err);
  c.spawn_crouch = true;
  c.log_path = tempPath(std::string("crouch_") + GetParam() + ".csv");
  c.log_every = 10;
  const RunSummary up = runSim(c, out, err);
  ASSERT_EQ(up.exit_code, 0) << out.str() << err.str();
  const auto cols = columns(c.log_path, {"gt_height", "gt_tilt"});
  std::filesystem::remove(c.log_path);
  EXPECT_LT(cols[0].front(), standing.height_final - 0.08) << "started crouched";
  EXPECT_NEAR(up.height_final, standing.height_final, 0.005);
  EXPECT_LT(*std::max_element(cols[1].begin(), cols[1].end()), 0.03);
}

INSTANTIATE_TEST_SUITE_P(Robots, StandClosedLoop, ::testing::Values("hyq", "anymal"));

/// Same seed -> byte-identical logs (with every sensor model and a random terrain on);
/// a different seed -> a different log (so the comparison means something).
TEST(Determinism, SameSeedSameBytes) {
  auto run = [](std::uint64_t seed, const std::string& path) {
    RunConfig c = baseConfig("hyq", "stand", 2.0);
    c.world.seed = seed;
    std::string e;
    EXPECT_TRUE(parseTerrain("heightfield:0.03,0.05", c.world.terrain, e));
    c.hal.seed = seed;
    c.hal.noise.encoder_bits = 14;
    c.hal.noise.qd_noise = 0.01;
    c.hal.noise.tau_noise = 0.2;
    c.hal.noise.gyro_noise = 0.002;
    c.hal.noise.gyro_bias_walk = 0.001;
    c.hal.noise.acc_noise = 0.05;
    c.hal.noise.orientation_noise = 0.001;
    c.scenario.pushes.push_back({1.0, 0.1, {60, 0, 0}});
    c.log_path = path;
    std::ostringstream out, err;
    EXPECT_EQ(runSim(c, out, err).exit_code, 0) << err.str();
    const std::string bytes = slurp(path);
    std::filesystem::remove(path);
    return bytes;
  };
  const std::string a = run(42, tempPath("det_a.csv"));
  const std::string b = run(42, tempPath("det_b.csv"));
  const std::string c = run(43, tempPath("det_c.csv"));
  ASSERT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << "same seed, different bytes";
  EXPECT_FALSE(a == c) << "different seeds gave identical logs";
}

/// A push on the trunk is felt (the ground-truth base is displaced while the feet
/// hold it) and a large one topples the robot.
TEST(Disturbance, PushMovesAndTopples) {
  RunConfig c = baseConfig("hyq", "stand", 4.0);
  c.scenario.pushes.push_back({2.5, 0.1, {0, 400, 0}});  // 40 N s
  c.log_path = tempPath("push.csv");
  std::ostringstream out, err;
  const RunSummary small = runSim(c, out, err);
  EXPECT_EQ(small.exit_code, 0) << out.str();
  const auto cols = columns(c.log_path, {"t", "gt_y", "gt_vy", "push_fy"});
  std::filesystem::remove(c.log_path);
  double max_y_before = 0, max_y_after = 0, max_vy = 0, pushed = 0;
  for (std::size_t i = 0; i < cols[0].size(); ++i) {
    const double t = cols[0][i];
    (t < 2.5 ? max_y_before : max_y_after) =
        std::max(t < 2.5 ? max_y_before : max_y_after, std::abs(cols[1][i]));
    if (t >= 2.5) max_vy = std::max(max_vy, cols[2][i]);
    pushed += cols[3][i] * 0.001;
  }
  EXPECT_NEAR(pushed, 40.0, 0.5) << "impulse delivered [N s]";
  EXPECT_LT(max_y_before, 0.002);
  EXPECT_GT(max_y_after, 0.005);
  EXPECT_GT(max_vy, 0.1);
  c.log_path.clear();
  c.scenario.pushes[0].W_f = {0, 20000, 0};
  const RunSummary big = runSim(c, out, err);
  EXPECT_TRUE(big.fell);
}

}  // namespace
}  // namespace wbc::sim
