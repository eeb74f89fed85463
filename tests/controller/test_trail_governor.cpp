// Trailing-leg governor (issue 8, params.hpp trail_slow_*): a stance foot measured far behind
// where the plan has it along the command (a blocked swing that touched down short) scales
// the velocity the walking pattern generator plans with, rate-limited, and gives it back
// once the foot is no longer behind. WPG only (no simulator), the generated models and
// robots/{hyq,anymal}/params.yaml, some with the governor's band set here.
//
// The legs start long in stance (no touch-down in these runs), so the plan has a stance
// foot at the end of its sweep: v_d (T_st - tau tanh(T_st / 2 tau)) behind x_f^0, 0.08 m
// for HyQ's trot at 2 Hz, duty 0.5, 0.25 m/s.
#include <gtest/gtest.h>

#include <cmath>

#include "gait/walking_pattern_generator.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

constexpr int kRF = 1;  // RF and LH stay in stance over the first half cycle (lift-off
constexpr int kLH = 2;  // phase 0.5)

struct Trace {
  double v_scale_50ms = 0;  ///< out.v_scale after 50 ticks [-]
  double v_scale_end = 0;   ///< ... after `seconds` [-]
  double v_scale_min = 1;   ///< its minimum over the run [-]
  double lh_sweep_end = 0;  ///< LH's stance reference velocity along x at the end, W [m/s]
};

/// `robot` walking `gait` at 0.25 m/s for `seconds` (no touch-downs: every swing keeps
/// swinging; the base moves at the governed command), RF measured `dx` along x from its
/// nominal foot [m], and from `t_back` [s] on (if >= 0) at its nominal foot again.
Trace run(const ControllerParams& p, double dx, double seconds, const char* robot = "hyq",
          double t_back = -1, Gait gait = Gait::kTrot) {
  test::NominalWpg rig;
  Trace tr;
  if (!test::makeNominalWpg(robot, p, rig)) return tr;
  rig.base.H_p_foot[kRF].x() += dx;
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = gait;
  wi.H_v_des = Vec2(0.25, 0);
  wi.height_des = p.nominal_height;
  WpgOutput out;
  const int n = static_cast<int>(seconds / wi.dt);
  for (int k = 0; k < n; ++k) {
    if (t_back >= 0 && k == static_cast<int>(t_back / wi.dt)) rig.base.H_p_foot[kRF].x() -= dx;
    wi.H_v_kin = out.v_scale * wi.H_v_des;  // a base that follows the plan
    rig.wpg.update(wi, rig.base, rig.kin, p.q_nominal, out);
    if (k == 49) tr.v_scale_50ms = out.v_scale;
    tr.v_scale_min = std::fmin(tr.v_scale_min, out.v_scale);
    EXPECT_EQ(out.state[kRF], LegState::kStance) << "tick " << k;
  }
  tr.v_scale_end = out.v_scale;
  tr.lh_sweep_end = out.W_v_foot_des[kLH].x();
  return tr;
}

ControllerParams governed(double start, double stop) {
  ControllerParams p = test::hyqParams();
  p.trail_slow_start = start;
  p.trail_slow_stop = stop;
  return p;
}

TEST(TrailGovernor, NominalFeetKeepTheCommand) {
  const ControllerParams p = test::hyqParams();  // committed: on
  ASSERT_GT(p.trail_slow_stop, p.trail_slow_start);
  EXPECT_DOUBLE_EQ(run(p, 0.0, 0.3).v_scale_min, 1.0);
}

TEST(TrailGovernor, AFootFarBehindStopsThePlanRateLimited) {
  // 0.4 m behind: 0.32 m behind the plan, past trail_slow_stop whatever the CoM shift of
  // x_f^0 (a few cm).
  const Trace tr = run(governed(0.05, 0.20), -0.4, 0.3);
  // Full range in 0.1 s: half way after 50 ticks, zero well before 0.3 s.
  EXPECT_NEAR(tr.v_scale_50ms, 0.5, 0.011);
  EXPECT_DOUBLE_EQ(tr.v_scale_end, 0.0);
  // The stance references sweep at the scaled command: with the pulls towards x_f^0 and
  // towards the measured feet off, LH's (nominal, inside the workspace) reference moves at
  // -v_scale v_d, here 0 against -0.25 m/s with the governor off.
  ControllerParams bare = governed(0.05, 0.20);
  bare.stance_centering_gain = 0;
  bare.stance_tracking_gain.setZero();
  EXPECT_NEAR(run(bare, -0.4, 0.3).lh_sweep_end, 0.0, 1e-9);
  bare.trail_slow_start = bare.trail_slow_stop = 0;
  EXPECT_NEAR(run(bare, -0.4, 0.3).lh_sweep_end, -0.25, 1e-9);
}

TEST(TrailGovernor, PartWayThroughTheBandScalesPartWay) {
  // 0.205 m behind nominal: 0.125 m behind the plan, inside (0.05, 0.20) by a margin larger
  // than the CoM shift.
  const Trace tr = run(governed(0.05, 0.20), -0.205, 0.3);
  EXPECT_GT(tr.v_scale_end, 0.2);
  EXPECT_LT(tr.v_scale_end, 0.8);
}

TEST(TrailGovernor, TheSweepThePlanHasIsNoTrail) {
  // 0.10 m behind nominal is 0.02 m behind the plan at the end of a stance (plus HyQ's CoM
  // shift of x_f^0, 1.4 cm): not slowed, where 0.10 m past x_f^0 alone would be.
  EXPECT_DOUBLE_EQ(run(governed(0.05, 0.20), -0.10, 0.3).v_scale_min, 1.0);
}

TEST(TrailGovernor, TheCommandComesBackOnceTheFootIsNoLongerBehind) {
  // Stopped by 0.15 s, RF back at its nominal foot at 0.2 s: full speed again 0.1 s later.
  const Trace tr = run(governed(0.05, 0.20), -0.4, 0.35, "hyq", 0.2);
  EXPECT_DOUBLE_EQ(tr.v_scale_min, 0.0);
  EXPECT_DOUBLE_EQ(tr.v_scale_end, 1.0);
}

TEST(TrailGovernor, TheCrawlKeepsItsPlan) {
  // Three feet carry the base in the crawl: the same foot far behind slows nothing.
  EXPECT_DOUBLE_EQ(run(governed(0.05, 0.20), -0.4, 0.3, "hyq", -1, Gait::kCrawl).v_scale_min, 1.0);
}

TEST(TrailGovernor, AFootAheadDoesNotSlow) {
  const Trace tr = run(governed(0.05, 0.20), +0.4, 0.3);
  EXPECT_DOUBLE_EQ(tr.v_scale_min, 1.0);
}

TEST(TrailGovernor, AnymalsCommittedBandStopsAFootFarBehind) {
  const ControllerParams p = test::robotParams("anymal");
  ASSERT_GT(p.trail_slow_stop, p.trail_slow_start);
  EXPECT_DOUBLE_EQ(run(p, 0.0, 0.3, "anymal").v_scale_min, 1.0);
  EXPECT_DOUBLE_EQ(run(p, -0.4, 0.3, "anymal").v_scale_end, 0.0);
}

}  // namespace
}  // namespace wbc
