// Rough-terrain trot timing (issue 8): the walking pattern generator measures the terrain
// roughness from the touch-down heights (leg kinematics only) and raises the trot's swing
// frequency from trot.swing_frequency to gait.rough_trot_frequency (and, where set, the duty
// factor to gait.rough_trot_duty and the stance tracking gain to
// gait.rough_stance_tracking_xy); the gait scheduler runs at the timing it is given. The
// generated models and robots/{hyq,anymal}/params.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>
#include <vector>

#include "app/params_yaml.hpp"
#include "estimation/estimation.hpp"
#include "gait/gait_scheduler.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "registry.hpp"
#include "wpg_rig.hpp"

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

/// A trot where LF and RH stay in the air `t_air` [s] after each of their lift-offs (RF and
/// LH are reported down). Returns whether the scheduler ever held its clock for them over
/// `seconds`, and the time from LF's first lift-off to RF's first lift-off.
bool trotHeld(GaitScheduler& s, double t_air, double seconds, double& lf_to_rf) {
  std::array<bool, kNumLegs> down{true, true, true, true};
  GaitSchedulerOutput out;
  const Scalar dt = 0.001;
  double t_lf = -1, t_lf_first = -1, t_rf_first = -1;
  bool held = false;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const double t = k * dt;
    const bool air = t_lf >= 0 && t - t_lf < t_air;
    down[0] = down[3] = !air;
    s.update(dt, Gait::kTrot, down, out);
    held = held || out.held;
    if (out.liftoff[0]) {
      t_lf = t;
      if (t_lf_first < 0) t_lf_first = t;
    }
    if (out.liftoff[1] && t_rf_first < 0 && t_lf_first >= 0) t_rf_first = t;
  }
  lf_to_rf = t_rf_first - t_lf_first;
  return held;
}

TEST(GaitScheduler, SetTrotTimingGivesAFourFeetPhaseThatAbsorbsALateTouchDown) {
  GaitParams trot;  // 2 Hz, duty 0.5
  GaitParams crawl{2.5, 0.75, {0.25, 0.75, 0.0, 0.5}, 0.1};
  GaitScheduler s;
  s.configure(trot, crawl);
  s.reset();
  s.setTrotTiming(2.5, 0.65);  // T_sw 0.4 s, cycle 1 / (2.5 x 0.35) = 1.143 s
  EXPECT_EQ(s.params(Gait::kTrot).duty_factor, Scalar(0.65));  // stored as given
  EXPECT_DOUBLE_EQ(s.params(Gait::kCrawl).duty_factor, 0.75);  // crawl untouched
  std::vector<double> t = lfLiftoffs(s, 3.5);
  ASSERT_GE(t.size(), 3u);
  EXPECT_NEAR(t[2] - t[1], 1.0 / (2.5 * 0.35), 2e-3);
  // Four-feet phase (2 D - 1) / 2 x 1.143 = 0.171 s after each swing: a diagonal that lands
  // 0.1 s after its T_sw = 0.4 s does not hold the other diagonal's lift-off (half a cycle,
  // 0.571 s, after its own)...
  s.reset();
  double lf_to_rf = 0;
  EXPECT_FALSE(trotHeld(s, 0.5, 4.0, lf_to_rf));
  EXPECT_NEAR(lf_to_rf, 0.5 / (2.5 * 0.35), 2e-3);
  // ...while at duty 0.5 (no four-feet phase) the same late touch-down holds the clock.
  s.reset();
  s.setTrotTiming(2.5, 0.5);
  EXPECT_TRUE(trotHeld(s, 0.5, 4.0, lf_to_rf));
  EXPECT_GT(lf_to_rf, 0.5 - 1e-3);  // RF waited for LF's touch-down
}

/// Runs the WPG on a robot standing still at q_nominal, trotting in place; every swing foot
/// reports contact as soon as detection is on, and the measured feet of the LF-RH diagonal
/// are `dz` [m] higher (in H) than those of RF-LH (a terrain with that step between the
/// diagonals' footholds). Returns the trot frequency after `seconds` and fills the lift-off
/// count of LF. `terrain_pitch` [rad] tilts the terrain normal the WPG is given about y.
WpgOutput trotAfter(const char* robot, const ControllerParams& p, double dz, double seconds,
                    int& lf_liftoffs, double terrain_pitch = 0) {
  test::NominalWpg rig;
  if (!test::makeNominalWpg(robot, p, rig)) return {};
  WalkingPatternGenerator& wpg = rig.wpg;
  const ModelKinematics& kin = rig.kin;
  BaseState& base = rig.base;
  base.H_p_foot[0].z() += dz;  // LF
  base.H_p_foot[3].z() += dz;  // RH
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = Gait::kTrot;
  wi.height_des = p.nominal_height;
  wi.H_n_terrain = Vec3(std::sin(terrain_pitch), 0, std::cos(terrain_pitch));
  WpgOutput out;
  lf_liftoffs = 0;
  LegState lf_prev = LegState::kStance;
  for (int k = 0; k < static_cast<int>(seconds / wi.dt); ++k) {
    for (int i = 0; i < kNFeet; ++i) wi.contact[i] = out.state[i] != LegState::kSwingUp;
    wpg.update(wi, base, kin, p.q_nominal, out);
    if (lf_prev == LegState::kStance && out.state[0] == LegState::kSwingUp) ++lf_liftoffs;
    lf_prev = out.state[0];
  }
  return out;
}

double trotFrequencyAfter(const ControllerParams& p, double dz, double seconds, int& lf_liftoffs) {
  return trotAfter("hyq", p, dz, seconds, lf_liftoffs).trot_frequency;
}

using test::hyqParams;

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

ControllerParams anymalParams() { return test::robotParams("anymal"); }

TEST(RoughTrot, AnymalFlatFootholdsKeepThePaperTimingAndTracking) {
  const ControllerParams p = anymalParams();
  ASSERT_GT(p.rough_trot_frequency, 0);
  ASSERT_GT(p.rough_trot_duty, p.trot.duty_factor);
  int n = 0;
  const WpgOutput out = trotAfter("anymal", p, 0.0, 6.0, n);
  EXPECT_DOUBLE_EQ(out.trot_frequency, 2.0);  // the S1 issue's trot (TrotIsTwoHertz)
  EXPECT_DOUBLE_EQ(out.trot_duty, p.trot.duty_factor);
  EXPECT_TRUE(out.stance_tracking_gain.isApprox(p.stance_tracking_gain));
  EXPECT_GE(n, 5);
}

TEST(RoughTrot, AnymalUnevenFootholdsSwitchFrequencyDutyAndTracking) {
  const ControllerParams p = anymalParams();
  int n = 0;
  const WpgOutput out = trotAfter("anymal", p, 0.03, 6.0, n);
  EXPECT_DOUBLE_EQ(out.trot_frequency, p.rough_trot_frequency);
  EXPECT_DOUBLE_EQ(out.trot_duty, p.rough_trot_duty);
  EXPECT_DOUBLE_EQ(out.stance_tracking_gain.x(), p.rough_stance_tracking_xy);
  EXPECT_DOUBLE_EQ(out.stance_tracking_gain.y(), p.rough_stance_tracking_xy);
  EXPECT_DOUBLE_EQ(out.stance_tracking_gain.z(), p.stance_tracking_gain.z());  // z untouched
  // Inside the band the timing is interpolated, with one share for frequency and duty: a
  // band of 0-1 m puts the ~2 cm roughness at a share of ~0.02.
  ControllerParams mid = p;
  mid.roughness_low = 0.0;
  mid.roughness_high = 1.0;
  const WpgOutput o2 = trotAfter("anymal", mid, 0.03, 6.0, n);
  EXPECT_GT(o2.trot_duty, p.trot.duty_factor);
  EXPECT_LT(o2.trot_duty, p.trot.duty_factor + 0.1 * (p.rough_trot_duty - p.trot.duty_factor));
  const double share = (o2.trot_frequency - 2.0) / (p.rough_trot_frequency - 2.0);
  constexpr double kShareTol = std::is_same_v<Scalar, float> ? 1e-6 : 1e-9;  // float: ~1e-7 / 0.15
  EXPECT_NEAR((o2.trot_duty - p.trot.duty_factor) / (p.rough_trot_duty - p.trot.duty_factor), share,
              kShareTol);
}

TEST(RoughTrot, HyqFourFeetPhaseOnRoughGroundFadesOutOnSlopes) {
  // HyQ's rough duty (tests/suite/README.md "HyQ's rough duty 0.6", session 9) is for rough ground;
  // slope.duty_pitch_low/high fade it out by the estimated terrain pitch, while the faster
  // timing stays (the slope timing keeps its share at least |pitch|-scaled).
  const ControllerParams p = hyqParams();
  ASSERT_GT(p.rough_trot_duty, p.trot.duty_factor);
  ASSERT_GT(p.slope_duty_pitch_high, p.slope_duty_pitch_low);
  int n = 0;
  WpgOutput out = trotAfter("hyq", p, 0.03, 6.0, n);  // rough, level
  EXPECT_DOUBLE_EQ(out.trot_frequency, p.rough_trot_frequency);
  EXPECT_DOUBLE_EQ(out.trot_duty, p.rough_trot_duty);
  // Past duty_pitch_high: the trot's own duty, the rough frequency (the tilted plane reads
  // the level feet as rough, and the slope timing share is 1 there as well).
  const double steep = p.slope_duty_pitch_high + 0.05;
  out = trotAfter("hyq", p, 0.03, 6.0, n, steep);
  EXPECT_DOUBLE_EQ(out.trot_frequency, p.rough_trot_frequency);
  EXPECT_DOUBLE_EQ(out.trot_duty, p.trot.duty_factor);
  out = trotAfter("hyq", p, 0.03, 6.0, n, -steep);  // downhill alike (|pitch|)
  EXPECT_DOUBLE_EQ(out.trot_duty, p.trot.duty_factor);
  // Halfway through the fade: half the four-feet phase.
  const double mid = 0.5 * (p.slope_duty_pitch_low + p.slope_duty_pitch_high);
  out = trotAfter("hyq", p, 0.03, 6.0, n, mid);
  EXPECT_NEAR(out.trot_duty, 0.5 * (p.trot.duty_factor + p.rough_trot_duty), 1e-5);
  // Off (high <= low): the roughness share alone, on the slope too.
  ControllerParams off = p;
  off.slope_duty_pitch_high = off.slope_duty_pitch_low;
  out = trotAfter("hyq", off, 0.03, 6.0, n, steep);
  EXPECT_DOUBLE_EQ(out.trot_duty, p.rough_trot_duty);
}

/// Trots `robot` in place on the nominal rig with params `p`: the feet in stance read
/// contact, a swinging foot none, except LF, which reads contact for `spike` ticks in a row
/// once it is in its swing-down (then none). Returns LF's state on the tick after the spike.
LegState lfAfterContactSpike(const char* robot, const ControllerParams& p, int spike) {
  test::NominalWpg rig;
  if (!test::makeNominalWpg(robot, p, rig)) return LegState::kStance;
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = Gait::kTrot;
  wi.height_des = p.nominal_height;
  WpgOutput out;
  int injected = 0;
  for (int k = 0; k < 3000; ++k) {
    for (int i = 0; i < kNFeet; ++i) wi.contact[i] = out.state[i] == LegState::kStance;
    const bool spiking = injected < spike && out.state[0] == LegState::kSwingDown;
    if (spiking) {
      wi.contact[0] = true;
      ++injected;
    } else if (injected == spike && spike > 0) {
      wi.contact[0] = false;
      rig.wpg.update(wi, rig.base, rig.kin, p.q_nominal, out);
      return out.state[0];
    }
    rig.wpg.update(wi, rig.base, rig.kin, p.q_nominal, out);
  }
  ADD_FAILURE() << "LF never reached its swing-down";
  return LegState::kStance;
}

TEST(TouchDownHold, AnymalTakesAContactOnlyAfterItLasted) {
  // ANYmal's 3 ms hold (tests/suite/README.md "Touch-down hold"): a one- or two-tick reading of eq.
  // 18 in the swing-down is not a touch-down, three ticks are; at 0 (the paper's rule, HyQ) one is.
  const ControllerParams p = anymalParams();
  ASSERT_GT(p.touchdown_hold_time, 0.0025);
  ASSERT_LT(p.touchdown_hold_time, 0.0035);
  EXPECT_EQ(lfAfterContactSpike("anymal", p, 1), LegState::kSwingDown);
  EXPECT_EQ(lfAfterContactSpike("anymal", p, 2), LegState::kSwingDown);
  EXPECT_EQ(lfAfterContactSpike("anymal", p, 3), LegState::kStance);
  ControllerParams paper = p;
  paper.touchdown_hold_time = 0;
  EXPECT_EQ(lfAfterContactSpike("anymal", paper, 1), LegState::kStance);
  EXPECT_EQ(hyqParams().touchdown_hold_time, 0);
}

TEST(RoughTrot, ZeroDutyAndTrackingKeepTheTrotsOwn) {
  ControllerParams p = anymalParams();
  p.rough_trot_duty = 0;
  p.rough_stance_tracking_xy = 0;
  int n = 0;
  const WpgOutput out = trotAfter("anymal", p, 0.03, 6.0, n);
  EXPECT_DOUBLE_EQ(out.trot_frequency, p.rough_trot_frequency);  // the frequency still moves
  EXPECT_DOUBLE_EQ(out.trot_duty, p.trot.duty_factor);
  EXPECT_TRUE(out.stance_tracking_gain.isApprox(p.stance_tracking_gain));
}

TEST(RoughTrot, ZeroTurnsItOff) {
  ControllerParams p = hyqParams();
  p.rough_trot_frequency = 0;
  int n = 0;
  EXPECT_DOUBLE_EQ(trotFrequencyAfter(p, 0.05, 4.0, n), p.trot.swing_frequency);
}

}  // namespace
}  // namespace wbc
