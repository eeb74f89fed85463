// tests/controller — closed-loop checks of the locomotion controller in wbc-sim
// (issue 5, "How it is checked" items 1-3 as CTest tests, item 6), both robots.
//
// Every run goes through wbc::sim::runSim with the `wbc` controller (the same
// path as the wbc-sim command line); every number asserted is ground truth
// (RunSummary / the gt_* log columns). Timeline of a run: the first tick asks
// for StandUp, the stand-up ramp lasts stand_up_time + 0.25 s (1.75 s), the
// controller is then active; walking commands start at t = 2 s, the command
// shaper ramps them (lin_acc_max, yaw_acc_max), and the velocity statistics
// start at t = 6 s. Walking phases last 20 s as in the issue (not shortened:
// the whole suite simulates 2 x 147 s, well inside the CI budget).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app/params_yaml.hpp"
#include "controller/controller.hpp"
#include "runner.hpp"

namespace wbc::sim {
namespace {

constexpr double kWalkStart = 2.0;   ///< walking command from here [s]
constexpr double kStatsStart = 6.0;  ///< velocity statistics from here [s]
constexpr double kWalkTime = 20.0;   ///< length of each walking phase (issue: 20 s) [s]
constexpr double kTolerance = 0.15;  ///< issue: mean velocity within 15% of the command

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("wbc_cl_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// Columns of a wbc-sim CSV log, by name.
using Columns = std::map<std::string, std::vector<double>>;
Columns readColumns(const std::string& path, const std::vector<std::string>& names) {
  Columns out;
  std::ifstream f(path);
  std::string line;
  if (!std::getline(f, line)) {
    ADD_FAILURE() << "empty log " << path;
    return out;
  }
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::vector<std::size_t> idx;
  for (const auto& n : names) {
    const auto it = std::find(header.begin(), header.end(), n);
    if (it == header.end()) {
      ADD_FAILURE() << "log has no column " << n;
      return Columns{};
    }
    idx.push_back(static_cast<std::size_t>(it - header.begin()));
    out[n];
  }
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) row.push_back(std::stod(v));
    for (std::size_t k = 0; k < idx.size(); ++k) out[names[k]].push_back(row.at(idx[k]));
  }
  return out;
}

struct SimRun {
  RunSummary s;
  Columns log;
  std::string text;  ///< runSim's summary and messages, for failure output
};

/// Runs the `wbc` controller on `robot` with `scenario` for `duration` s and reads back
/// the log columns `cols` (every `log_every` ticks).
SimRun runWbc(const std::string& robot, const std::string& stack, const Scenario& scenario,
              double duration, const std::vector<std::string>& cols, int log_every = 10) {
  RunConfig c;
  c.world.robot = robot;
  c.controller = "wbc";
  c.stack = stack;
  c.scenario = scenario;
  c.duration = duration;
  c.progress = false;
  c.stats_start = kStatsStart;
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(name.begin(), name.end(), '/', '_');  // "Check/robot"
  c.log_path = tempPath(robot + "_" + stack + "_" + name + ".csv");
  c.log_every = log_every;
  std::ostringstream out, err;
  SimRun r;
  r.s = runSim(c, out, err);
  r.text = out.str() + err.str();
  if (std::filesystem::exists(c.log_path)) {
    std::vector<std::string> all = {"t", "wbc_mode", "wbc_faults", "wbc_gait"};
    all.insert(all.end(), cols.begin(), cols.end());
    r.log = readColumns(c.log_path, all);
    std::filesystem::remove(c.log_path);
  }
  return r;
}

/// Scenario: stand from t = 0, then `gait` at (vx, vy, wz) from kWalkStart.
Scenario walk(Gait gait, double vx, double vy, double wz) {
  Scenario s;
  CommandEvent e0;
  e0.cmd.gait = Gait::kStand;
  s.events.push_back(e0);
  CommandEvent e1;
  e1.t = kWalkStart;
  e1.cmd.gait = gait;
  e1.cmd.vx = vx;
  e1.cmd.vy = vy;
  e1.cmd.wz = wz;
  s.events.push_back(e1);
  return s;
}

/// The run completed, the robot did not fall, and the controller was active (no fault,
/// not in damping) from the end of the stand-up to the end of the run. Returns false if
/// the run ended early (a fall), so that callers skip the checks that would only repeat it.
bool expectUprightAndActive(const SimRun& r, double duration) {
  EXPECT_EQ(r.s.exit_code, 0) << r.text;
  EXPECT_FALSE(r.s.fell) << "fell at t = " << r.s.fall_time << " s: " << r.s.fall_reason;
  EXPECT_NEAR(r.s.sim_time, duration, 0.01) << "run ended early";
  const auto& t = r.log.at("t");
  const auto& mode = r.log.at("wbc_mode");
  const auto& faults = r.log.at("wbc_faults");
  EXPECT_FALSE(t.empty()) << "no log";
  int inactive = 0;
  double first_bad = -1;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 1.9) continue;  // stand-up ramp (1.75 s)
    if (mode[i] != static_cast<double>(Mode::kActive) || faults[i] != 0) {
      if (inactive++ == 0) first_bad = t[i];
    }
  }
  EXPECT_EQ(inactive, 0) << "controller not active from t = " << first_bad << " s";
  return !t.empty() && !r.s.fell && std::abs(r.s.sim_time - duration) < 0.01;
}

/// Mean achieved velocity (ground truth, heading frame H, over [kStatsStart, end]) within
/// kTolerance of each commanded (non-zero) component; components commanded zero stay
/// within kTolerance of the command's size in the same unit (m/s or rad/s), if any.
void expectVelocityTracking(const RunSummary& s, double vx, double vy, double wz) {
  EXPECT_NEAR(s.stats_start, kStatsStart, 1e-9);
  EXPECT_NEAR(s.cmd_mean_vx, vx, 1e-9);
  EXPECT_NEAR(s.cmd_mean_vy, vy, 1e-9);
  EXPECT_NEAR(s.cmd_mean_wz, wz, 1e-9);
  const double lin = std::hypot(vx, vy);
  auto check = [&](const char* name, double achieved, double cmd, double scale) {
    if (cmd != 0) {
      EXPECT_LE(std::abs(achieved - cmd), kTolerance * std::abs(cmd))
          << name << ": achieved " << achieved << ", commanded " << cmd << " ("
          << 100 * (achieved - cmd) / cmd << "%)";
    } else if (scale > 0) {
      EXPECT_LE(std::abs(achieved), kTolerance * scale)
          << name << ": achieved " << achieved << " where the command is 0 (bound "
          << kTolerance * scale << ")";
    }
  };
  check("vx [m/s]", s.mean_vx, vx, lin);
  check("vy [m/s]", s.mean_vy, vy, lin);
  check("wz [rad/s]", s.mean_wz, wz, std::abs(wz));
}

class ClosedLoop : public ::testing::TestWithParam<const char*> {
 protected:
  // Parameter "robot_stack", e.g. "hyq_S1": every check runs with S1 (eq. 15) and S3 (eq. 14).
  std::string robot() const {
    const std::string p = GetParam();
    return p.substr(0, p.find('_'));
  }
  std::string stack() const {
    const std::string p = GetParam();
    return p.substr(p.find('_') + 1);
  }
  void print(const SimRun& r, const char* what) const {
    std::printf(
        "[ %s %s ] vx %.3f vy %.3f m/s wz %.3f rad/s (cmd %.3f %.3f %.3f), fell %d, height "
        "mean %.3f, tilt max %.3f, %.1fx real time\n",
        GetParam(), what, r.s.mean_vx, r.s.mean_vy, r.s.mean_wz, r.s.cmd_mean_vx, r.s.cmd_mean_vy,
        r.s.cmd_mean_wz, r.s.fell ? 1 : 0, r.s.height_mean, r.s.tilt_max, r.s.realtime_factor);
  }
  void trot(double vx, double vy, double wz, const char* what) {
    const double duration = kWalkStart + kWalkTime;
    const SimRun r = runWbc(robot(), stack(), walk(Gait::kTrot, vx, vy, wz), duration, {}, 50);
    print(r, what);
    if (!expectUprightAndActive(r, duration)) return;
    expectVelocityTracking(r.s, vx, vy, wz);
    // It was trotting (not standing or crawling) when measured.
    const auto& t = r.log.at("t");
    const auto& gait = r.log.at("wbc_gait");
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= kStatsStart && gait[i] != static_cast<double>(Gait::kTrot)) {
        ADD_FAILURE() << "not trotting at t = " << t[i];
        break;
      }
  }
};

/// The robot's parameters ask for the 2 Hz trot.
TEST_P(ClosedLoop, TrotIsTwoHertz) {
  ControllerParams p;
  const auto r =
      app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/" + robot() + "/params.yaml", p);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(p.trot.swing_frequency, 2.0);
}

/// Item 1: 10 s standing in active mode with a zero command: the ground-truth base height
/// above the feet in contact stays within 1 cm of the controller's reference, and the base
/// drifts less than 5 cm horizontally.
TEST_P(ClosedLoop, Stand10sActive) {
  const double t_active = 2.0, duration = t_active + 10.0;
  Scenario s;
  s.events.push_back(CommandEvent{});
  const SimRun r =
      runWbc(robot(), stack(), s, duration, {"gt_x", "gt_y", "gt_height_feet", "ref_height"}, 10);
  if (!expectUprightAndActive(r, duration)) return;
  const auto& t = r.log.at("t");
  const auto& x = r.log.at("gt_x");
  const auto& y = r.log.at("gt_y");
  const auto& h = r.log.at("gt_height_feet");
  const auto& ref = r.log.at("ref_height");
  ASSERT_GT(t.size(), 1000u);
  std::size_t i0 = 0;
  while (i0 < t.size() && t[i0] < t_active) ++i0;
  ASSERT_LT(i0, t.size());
  double max_err = 0, mean_err = 0, drift = 0;
  int n = 0, not_finite = 0;
  for (std::size_t i = i0; i < t.size(); ++i) {
    if (!std::isfinite(h[i]) || !std::isfinite(ref[i])) {
      ++not_finite;
      continue;
    }
    const double e = h[i] - ref[i];
    max_err = std::max(max_err, std::abs(e));
    mean_err += e;
    ++n;
    drift = std::max(drift, std::hypot(x[i] - x[i0], y[i] - y[i0]));
  }
  mean_err /= std::max(n, 1);
  EXPECT_EQ(not_finite, 0) << "ticks without a height reference or without feet in contact";
  EXPECT_LT(max_err, 0.01) << "max |height - reference| [m]";
  EXPECT_LT(drift, 0.05) << "horizontal drift [m]";
  // Nominal reference while the command asks for nothing.
  ControllerParams p;
  ASSERT_TRUE(
      app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/" + robot() + "/params.yaml", p).ok);
  EXPECT_NEAR(ref.back(), p.nominal_height, 1e-6);
  std::printf(
      "[ %s stand ] height error max %.4f m, mean %+.4f m (ref %.3f m), drift %.4f m, %.1fx real "
      "time\n",
      GetParam(), max_err, mean_err, ref.back(), drift, r.s.realtime_factor);
}

/// Item 2: trot at 2 Hz on flat ground, 20 s per command, mean velocity within 15%.
TEST_P(ClosedLoop, TrotForward) { trot(0.3, 0.0, 0.0, "trot forward"); }
TEST_P(ClosedLoop, TrotLateral) { trot(0.0, 0.2, 0.0, "trot lateral"); }
TEST_P(ClosedLoop, TrotYaw) { trot(0.0, 0.0, 0.3, "trot yaw"); }
TEST_P(ClosedLoop, TrotCombined) { trot(0.2, 0.1, 0.2, "trot combined"); }

/// Item 3a: crawl on flat ground at 0.1 m/s for 20 s: within 15%, no fall.
TEST_P(ClosedLoop, Crawl) {
  const double duration = kWalkStart + kWalkTime;
  const SimRun r = runWbc(robot(), stack(), walk(Gait::kCrawl, 0.1, 0, 0), duration, {}, 50);
  print(r, "crawl");
  if (!expectUprightAndActive(r, duration)) return;
  expectVelocityTracking(r.s, 0.1, 0, 0);
  const auto& t = r.log.at("t");
  const auto& gait = r.log.at("wbc_gait");
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= kStatsStart && gait[i] != static_cast<double>(Gait::kCrawl)) {
      ADD_FAILURE() << "not crawling at t = " << t[i];
      break;
    }
}

/// Item 3b: crawl at 0.1 m/s, switch to a trot at 0.2 m/s at t = 15 s (the paper's
/// Figure 9 timing), 10 s more: no fall, the controller stays active, the switch happens,
/// and the robot keeps walking forward after it.
TEST_P(ClosedLoop, CrawlToTrotSwitch) {
  const double t_switch = 15.0, duration = 25.0;
  Scenario s = walk(Gait::kCrawl, 0.1, 0, 0);
  CommandEvent e2 = s.events.back();
  e2.t = t_switch;
  e2.cmd.gait = Gait::kTrot;
  e2.cmd.vx = 0.2;
  s.events.push_back(e2);
  const SimRun r = runWbc(robot(), stack(), s, duration, {"gt_x"}, 20);
  print(r, "crawl->trot");
  if (!expectUprightAndActive(r, duration)) return;
  const auto& t = r.log.at("t");
  const auto& gait = r.log.at("wbc_gait");
  const auto& x = r.log.at("gt_x");
  ASSERT_FALSE(t.empty());
  double t_crawl = -1, t_trot = -1, x_switch = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t_crawl < 0 && gait[i] == static_cast<double>(Gait::kCrawl)) t_crawl = t[i];
    if (t_trot < 0 && gait[i] == static_cast<double>(Gait::kTrot)) t_trot = t[i];
    if (t[i] <= t_switch) x_switch = x[i];
  }
  EXPECT_GE(t_crawl, kWalkStart) << "never crawled";
  EXPECT_LT(t_crawl, t_switch) << "never crawled before the switch";
  EXPECT_GE(t_trot, t_switch) << "trotting before the switch (or never)";
  EXPECT_LT(t_trot, t_switch + 2.0) << "no switch to the trot within 2 s";
  EXPECT_EQ(gait.back(), static_cast<double>(Gait::kTrot));
  // Still walking forward after the switch (> half of the commanded 0.2 m/s, 10 s).
  EXPECT_GT(x.back() - x_switch, 0.5 * 0.2 * (duration - t_switch - 1.0));
  std::printf("[ %s crawl->trot ] crawl from %.2f s, trot from %.2f s, dx after switch %.3f m\n",
              GetParam(), t_crawl, t_trot, x.back() - x_switch);
}

INSTANTIATE_TEST_SUITE_P(Robots, ClosedLoop,
                         ::testing::Values("hyq_S1", "anymal_S1", "hyq_S3", "anymal_S3"),
                         [](const ::testing::TestParamInfo<const char*>& tp) {
                           return std::string(tp.param);
                         });

}  // namespace
}  // namespace wbc::sim
