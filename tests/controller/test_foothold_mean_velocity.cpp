// Mean-speed foothold correction (issue 8 session 16, params.hpp foothold_mean_velocity_*):
// in the trot the virtual foothold moves by k_mean times the first-order low-pass (time
// constant T) of v_kin - v_d, on top of the instantaneous k (v_kin - v_d); in the crawl and
// standing it does nothing. WPG only (no simulator), the generated ANYmal model and
// robots/{hyq,anymal}/params.yaml.
//
// The feet never touch down in these runs (no contact is fed), so a swing past T_sw keeps
// reaching down with its xy at the planned foothold, re-planned every tick: the xy of its
// reference is then the foothold itself.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "gait/walking_pattern_generator.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

constexpr int kLF = 0;  // lifts first in the trot (phase 0) and in the crawl

struct Walk {
  Vec3 LF_ref = Vec3::Zero();  ///< LF's foot reference at the end, W [m]
  LegState LF_state = LegState::kStance;
};

/// ANYmal walking `gait` at v_d = (0.25, 0) m/s for `seconds`, the stance legs' kinematics
/// reading v_d + `dv` throughout [m/s]; the governor off (its v_scale would move v_d). With
/// `before` > 0 [s] the same WPG first walks that long and is reset (WalkingPatternGenerator::
/// reset), as the controller does at each stand-up.
Walk walk(ControllerParams p, const Vec2& dv, double seconds, Gait gait = Gait::kTrot,
          double before = 0) {
  p.trail_slow_stop = 0;
  test::NominalWpg rig;
  Walk r;
  if (!test::makeNominalWpg("anymal", p, rig)) return r;
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = gait;
  wi.H_v_des = Vec2(0.25, 0);
  wi.H_v_kin = wi.H_v_des + dv;
  wi.height_des = p.nominal_height;
  WpgOutput out;
  for (int k = 0; k < static_cast<int>(std::lround(before / wi.dt)); ++k)
    rig.wpg.update(wi, rig.base, rig.kin, p.q_nominal, out);
  if (before > 0) rig.wpg.reset(p.q_nominal);
  const int n = static_cast<int>(std::lround(seconds / wi.dt));
  for (int k = 0; k < n; ++k) rig.wpg.update(wi, rig.base, rig.kin, p.q_nominal, out);
  r.LF_ref = out.W_p_foot_des[kLF];
  r.LF_state = out.state[kLF];
  return r;
}

ControllerParams anymalWith(double k_mean, double T) {
  ControllerParams p = test::robotParams("anymal");
  p.foothold_mean_velocity_gain = k_mean;
  p.foothold_mean_velocity_time = T;
  return p;
}

TEST(FootholdMeanVelocity, CommittedOnForAnymalOnly) {
  const ControllerParams h = test::hyqParams();
  EXPECT_EQ(h.foothold_mean_velocity_gain, 0);
  const ControllerParams a = test::robotParams("anymal");
  EXPECT_GT(a.foothold_mean_velocity_gain, 0);
  // The instantaneous gain is the smaller part on ANYmal (tests/suite/README.md "ANYmal's foothold
  // gains"), and the mean is over several strides (3 s, tests/suite/README.md "ANYmal's swing
  // lead").
  EXPECT_LT(a.foothold_velocity_gain, a.foothold_mean_velocity_gain);
  EXPECT_GE(a.foothold_mean_velocity_time, 2.0);
}

TEST(FootholdMeanVelocity, TrotFootholdMovesByGainTimesLowPassedError) {
  const Vec2 dv(-0.08, 0.05);  // slower than v_d and drifting left [m/s]
  const double k_mean = 0.3, T = 0.5, t = 0.8;
  const Walk off = walk(anymalWith(0, T), dv, t);
  const Walk on = walk(anymalWith(k_mean, T), dv, t);
  ASSERT_EQ(off.LF_state, LegState::kReaching);  // past T_sw: xy at the foothold
  ASSERT_EQ(on.LF_state, LegState::kReaching);
  // The filter runs from the first walking tick; the trot starts at once (the scheduler's
  // clock starts 0.1 s before LF's lift-off).
  const double share = 1 - std::exp(-t / T);
  // [m]: the filter is a first-order Euler step per tick, (1 - dt/T)^n against exp(-t/T):
  // about 8e-6 m apart here, 5x under the tolerance; an unfiltered term (the whole k_mean dv)
  // is 4.8 mm off. Float: the feet's positions round at about 1e-7 of their 0.4 m, and the
  // shift is the difference of two re-planned swings over 800 ticks (2e-4 m is 1 % of it).
  constexpr double kTol = std::is_same_v<Scalar, float> ? 2e-4 : 4e-5;
  const Vec3 shift = on.LF_ref - off.LF_ref;
  EXPECT_NEAR(shift.x(), k_mean * dv.x() * share, kTol);
  EXPECT_NEAR(shift.y(), k_mean * dv.y() * share, kTol);
  EXPECT_NEAR(shift.z(), 0, kTol);
  // A longer time constant: less of the error is in the mean after the same time.
  const Walk slow = walk(anymalWith(k_mean, 4 * T), dv, t);
  EXPECT_NEAR((slow.LF_ref - off.LF_ref).x(), k_mean * dv.x() * (1 - std::exp(-t / (4 * T))), kTol);
}

TEST(FootholdMeanVelocity, NoErrorNoShiftAndTheCrawlIsUntouched) {
  const Vec2 zero = Vec2::Zero(), dv(-0.08, 0.05);
  const Walk off = walk(anymalWith(0, 1), zero, 0.8);
  const Walk on = walk(anymalWith(0.3, 1), zero, 0.8);
  EXPECT_EQ(on.LF_ref, off.LF_ref);  // v_kin = v_d: nothing to correct
  // The crawl keeps its own (instantaneous) crawl_velocity_gain only: bitwise the same.
  const Walk crawl_off = walk(anymalWith(0, 1), dv, 1.5, Gait::kCrawl);
  const Walk crawl_on = walk(anymalWith(0.3, 1), dv, 1.5, Gait::kCrawl);
  EXPECT_NE(crawl_on.LF_state, LegState::kStance);  // LF is swinging: a planned foothold
  EXPECT_EQ(crawl_on.LF_ref, crawl_off.LF_ref);
}

TEST(FootholdMeanVelocity, ResetStartsTheMeanFromZero) {
  // A WPG that walked 2 s with a speed error and was reset plans exactly as a fresh one.
  const Vec2 dv(-0.08, 0.05);
  const Walk fresh = walk(anymalWith(0.3, 1), dv, 0.8);
  const Walk after = walk(anymalWith(0.3, 1), dv, 0.8, Gait::kTrot, 2.0);
  EXPECT_EQ(after.LF_state, fresh.LF_state);
  EXPECT_EQ(after.LF_ref, fresh.LF_ref);
}

}  // namespace
}  // namespace wbc
