// Rough-terrain trot timing (issue 8): the walking pattern generator measures the terrain
// roughness from the touch-down heights (leg kinematics only) and raises the trot's swing
// frequency from trot.swing_frequency to gait.rough_trot_frequency; the gait scheduler runs
// at the frequency it is given. HyQ's generated model and robots/hyq/params.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "app/params_yaml.hpp"
#include "estimation/estimation.hpp"
#include "gait/gait_scheduler.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "registry.hpp"

namespace wbc {
namespace {

/// Times [s] of LF's lift-offs over `seconds` of trot with all feet always reported down.
std::vector<double> lfLiftoffs(GaitScheduler& s, double seconds) {
  const std::array<bool, kNumLegs> down{true, true, true, true};
  GaitSchedulerOutput out;
  std::vector<double> t;
  const Scalar dt = 0.001;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    s.update(dt, Gait::kTrot, down, out);
    if (out.liftoff[0]) t.push_back(k * dt);
  }
  return t;
}

TEST(GaitScheduler, SetTrotFrequencyChangesTheCycleAtTheGivenRate) {
  GaitParams trot;  // 2 Hz, duty 0.5: cycle 1 / (f (1 - D)) = 1 s
  GaitParams crawl{2.5, 0.75, {0.25, 0.75, 0.0, 0.5}, 0.1};
  GaitScheduler s;
  s.configure(trot, crawl);
  s.reset();
  std::vector<double> t = lfLiftoffs(s, 3.05);
  ASSERT_GE(t.size(), 3u);
  EXPECT_NEAR(t[2] - t[1], 1.0, 2e-3);
  s.setTrotFrequency(3.0);  // cycle 2/3 s
  EXPECT_DOUBLE_EQ(s.params(Gait::kTrot).swing_frequency, 3.0);
  EXPECT_DOUBLE_EQ(s.params(Gait::kCrawl).swing_frequency, 2.5);  // crawl untouched
  t = lfLiftoffs(s, 2.05);
  ASSERT_GE(t.size(), 3u);
  EXPECT_NEAR(t[2] - t[1], 2.0 / 3.0, 2e-3);
}

/// Runs the WPG on a robot standing still at q_nominal, trotting in place; every swing foot
/// reports contact as soon as detection is on, and the measured feet of the LF-RH diagonal
/// are `dz` [m] higher (in H) than those of RF-LH (a terrain with that step between the
/// diagonals' footholds). Returns the trot frequency after `seconds` and fills the lift-off
/// count of LF.
double trotFrequencyAfter(const ControllerParams& p, double dz, double seconds, int& lf_liftoffs) {
  const RobotModel* model = findRobotModel("hyq");
  EXPECT_NE(model, nullptr);
  WalkingPatternGenerator wpg;
  wpg.configure(*model, p);
  wpg.reset(p.q_nominal);
  ModelInput in;
  in.q = p.q_nominal;
  ModelKinematics kin;
  model->kinematics(in, kin);
  BaseState base;
  updateBaseState(Quat::Identity(), Vec3::Zero(), kin, {true, true, true, true}, base);
  base.H_p_foot[0].z() += dz;  // LF
  base.H_p_foot[3].z() += dz;  // RH
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = Gait::kTrot;
  wi.height_des = p.nominal_height;
  WpgOutput out;
  lf_liftoffs = 0;
  LegState lf_prev = LegState::kStance;
  for (int k = 0; k < static_cast<int>(seconds / wi.dt); ++k) {
    for (int i = 0; i < kNFeet; ++i) wi.contact[i] = out.state[i] != LegState::kSwingUp;
    wpg.update(wi, base, kin, p.q_nominal, out);
    if (lf_prev == LegState::kStance && out.state[0] == LegState::kSwingUp) ++lf_liftoffs;
    lf_prev = out.state[0];
  }
  return out.trot_frequency;
}

ControllerParams hyqParams() {
  ControllerParams p;
  EXPECT_TRUE(app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/hyq/params.yaml", p).ok);
  return p;
}

TEST(RoughTrot, FlatFootholdsKeepThePaperFrequency) {
  const ControllerParams p = hyqParams();
  ASSERT_GT(p.rough_trot_frequency, p.trot.swing_frequency);
  int n = 0;
  EXPECT_DOUBLE_EQ(trotFrequencyAfter(p, 0.0, 6.0, n), p.trot.swing_frequency);
  EXPECT_GE(n, 5);
}

TEST(RoughTrot, UnevenFootholdsRaiseTheFrequencyAndTheStepRate) {
  const ControllerParams p = hyqParams();
  int n_flat = 0, n_rough = 0;
  (void)trotFrequencyAfter(p, 0.0, 6.0, n_flat);
  // 3 cm between the diagonals: each touch-down is about 1.5-3 cm off the plane of the
  // feet already down, past roughness_high after a few touch-downs.
  EXPECT_DOUBLE_EQ(trotFrequencyAfter(p, 0.03, 6.0, n_rough), p.rough_trot_frequency);
  EXPECT_GT(n_rough, n_flat);
  // Half of roughness_low stays at the paper's frequency (the EMA converges to |e| <= dz).
  int n = 0;
  EXPECT_DOUBLE_EQ(trotFrequencyAfter(p, 0.5 * p.roughness_low, 6.0, n), p.trot.swing_frequency);
}

TEST(RoughTrot, ZeroTurnsItOff) {
  ControllerParams p = hyqParams();
  p.rough_trot_frequency = 0;
  int n = 0;
  EXPECT_DOUBLE_EQ(trotFrequencyAfter(p, 0.05, 4.0, n), p.trot.swing_frequency);
}

}  // namespace
}  // namespace wbc
