// Speed loop (issue 8, params.hpp crawl_speed_gain / crawl_speed_boost_max since session 21,
// trot_speed_gain / trot_speed_boost_max since session 22): in the walking crawl and the
// walking trot the WPG adds to v_d the integral of k (v_cmd - v_kin), v_kin from the stance
// legs' kinematics (the crawl's lateral sway's commanded rate taken out), with each gait's
// gain, bounded by that gait's *_speed_boost_max |v_cmd|; in a gait without its loop it fades
// out, standing and after a reset it is zero. WPG only (no simulator), the generated HyQ
// model and robots/{hyq,anymal}/params.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "gait/crawl_sway.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

constexpr double kVx = 0.15;  // the suite's crawl speed [m/s]

/// HyQ (feet fixed, test::WalkingWpg) walking `gait` at kVx for `seconds`, the stance legs'
/// kinematics reading v_cmd + `dv` [m/s]; the lateral sway off, so that v_kin is the speed
/// error alone. The last tick's speed boost [m/s] and, in `n_integrating`, the ticks the
/// scheduler walked `gait` (a held clock included: the crawl makes up the wait).
Vec2 boostAfter(ControllerParams p, Gait gait, const Vec2& dv, double seconds,
                int* n_integrating = nullptr) {
  p.crawl_lateral_sway = 0;
  test::WalkingWpg w("hyq", p, gait, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + dv;
  int n = 0;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.001)); ++k) {
    w.tick();
    if (w.out.schedule.gait == gait) ++n;
  }
  if (n_integrating != nullptr) *n_integrating = n;
  return w.out.speed_boost;
}

/// HyQ's params with the crawl's loop at `gain`, `boost_max` and the trot's at `trot_gain`,
/// `trot_max` (off unless given, so that each test sees one gait's loop).
ControllerParams hyqWith(double gain, double boost_max, double trot_gain = 0,
                         double trot_max = 0.2) {
  ControllerParams p = test::hyqParams();
  p.crawl_speed_gain = gain;
  p.crawl_speed_boost_max = boost_max;
  p.trot_speed_gain = trot_gain;
  p.trot_speed_boost_max = trot_max;
  return p;
}

/// The same on rough ground: the roughness band moved below 0, so the rig's flat ground has
/// the rough share 1 (the trot's loop acts there; its rough timing and apex too).
ControllerParams roughWith(double gain, double boost_max, double trot_gain, double trot_max) {
  ControllerParams p = hyqWith(gain, boost_max, trot_gain, trot_max);
  p.roughness_low = -1;
  p.roughness_high = Scalar(-0.5);
  return p;
}

/// Switches the rig to the trot and ticks until the scheduler has trotted 500 ticks (at most
/// 3000 ticks), checking on every tick that the boost never comes down faster than the 0.1 s
/// fade (`rel`: the relative rounding allowed [-]); `on_trot(last, now, k)` runs on each trot
/// tick with the boost's x before and after it [m/s]. Returns the last boost x [m/s].
template <class OnTrot>
double switchToTrot(test::WalkingWpg& w, double rel, OnTrot on_trot) {
  w.wi.gait = Gait::kTrot;
  double last = w.out.speed_boost.x();
  int trot_ticks = 0;
  for (int k = 0; k < 3000 && trot_ticks < 500; ++k) {
    w.tick();
    const double now = w.out.speed_boost.x();
    EXPECT_GE(now, last * (1 - 0.001 / 0.1) * (1 - rel)) << k;  // never faster than the fade
    if (w.out.schedule.gait == Gait::kTrot) {
      ++trot_ticks;
      on_trot(last, now, k);
    }
    last = now;
  }
  EXPECT_EQ(trot_ticks, 500);
  return last;
}

TEST(SpeedLoop, CommittedOnForHyqOffForAnymal) {
  const ControllerParams h = test::hyqParams();
  EXPECT_GT(h.crawl_speed_gain, 0);
  EXPECT_GT(h.crawl_speed_boost_max, 0);
  // With the loop HyQ's crawl apex is 0.14 m (tests/suite/README.md "HyQ's crawl over a riser": at
  // 0.12 m the faster crawl fell at 15 of 48 riser positions).
  EXPECT_NEAR(h.crawl.step_height, 0.14, 1e-6);
  EXPECT_EQ(test::robotParams("anymal").crawl_speed_gain, 0);
  // The trot's loop (tests/suite/README.md "HyQ's trot speed loop"): on for HyQ, off for ANYmal
  // (its foothold_mean_velocity_gain instead).
  EXPECT_GT(h.trot_speed_gain, 0);
  EXPECT_GT(h.trot_speed_boost_max, 0);
  EXPECT_EQ(test::robotParams("anymal").trot_speed_gain, 0);
}

TEST(SpeedLoop, TheBoostIsTheIntegralOfTheSpeedError) {
  const Vec2 dv(-0.02, 0.01);  // 0.02 m/s slow, drifting left [m/s]
  const double k = 0.5;
  // Over the ticks that integrate (the walking crawl's) the boost grows by k (-dv) dt each:
  // an Euler sum of a constant, exact up to rounding.
  int n = 0;
  const Vec2 b = boostAfter(hyqWith(k, 1.0), Gait::kCrawl, dv, 2.0, &n);
  ASSERT_GT(n, 1000);  // most of the 2 s
  constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-9;
  EXPECT_NEAR(b.x(), -k * dv.x() * n * 0.001, kTol);
  EXPECT_NEAR(b.y(), -k * dv.y() * n * 0.001, kTol);
  // Twice the gain, twice the boost.
  const Vec2 b2 = boostAfter(hyqWith(2 * k, 1.0), Gait::kCrawl, dv, 2.0);
  EXPECT_NEAR(b2.x(), 2 * b.x(), kTol);
  // No error, no boost.
  EXPECT_EQ(boostAfter(hyqWith(k, 1.0), Gait::kCrawl, Vec2::Zero(), 2.0), Vec2::Zero());
}

TEST(SpeedLoop, TheLateralSwayIsNotASpeedError) {
  // HyQ's committed lateral sway on; the rig's base does not sway (v_kin = v_cmd), so the
  // loop reads the sway's commanded rate (not taken out: it is the whole of v_cmd - (v_kin -
  // rate)) as the error: the boost's y is k times the sway offset's change, y(phi_end) -
  // y(phi_start) (crawl_sway.hpp, at the clock's phase plus the lead), its x zero. Adding the
  // rate instead of subtracting it flips the sign.
  ControllerParams p = hyqWith(0.5, 1.0);
  ASSERT_GT(p.crawl_lateral_sway, 0);
  test::WalkingWpg w("hyq", p, Gait::kCrawl, Scalar(kVx));
  const auto sway = [&](double phase) {
    Scalar y = 0, dy = 0;
    EXPECT_TRUE(
        crawlSway(p.crawl, Scalar(phase + p.crawl_lateral_sway_lead), p.crawl_lateral_sway, y, dy));
    return double(y);
  };
  w.tick();
  const double y0 = sway(w.out.schedule.phase);
  const Vec2 b0 = w.out.speed_boost;
  for (int k = 0; k < 300; ++k) w.tick();
  const double dy = sway(w.out.schedule.phase) - y0;
  ASSERT_GT(std::fabs(dy), 0.01);  // the sway moved by more than 1 cm [m]
  // [m/s]: the rate's Euler sum against the offset's change, 1e-3 of dy here.
  EXPECT_NEAR(w.out.speed_boost.y() - b0.y(), 0.5 * dy, 2e-5);
  EXPECT_NEAR(w.out.speed_boost.x(), 0, 1e-9);
}

TEST(SpeedLoop, TheBoostIsBoundedByAFractionOfTheCommand) {
  const Vec2 dv(-0.1, -0.1);  // far too slow for long: the integral runs into its bound
  const Vec2 b = boostAfter(hyqWith(2.0, 0.2), Gait::kCrawl, dv, 5.0);
  EXPECT_NEAR(b.norm(), 0.2 * kVx, 1e-6);
  EXPECT_GT(b.x(), 0);
  EXPECT_GT(b.y(), 0);
}

TEST(SpeedLoop, NotInAGaitWithoutItsGainNorStanding) {
  // hyqWith: the trot's gain 0, so the crawl's loop alone is on.
  const Vec2 dv(-0.02, 0.01);
  EXPECT_EQ(boostAfter(hyqWith(0.5, 1.0), Gait::kTrot, dv, 2.0), Vec2::Zero());
  EXPECT_EQ(boostAfter(hyqWith(0.5, 1.0), Gait::kStand, dv, 2.0), Vec2::Zero());
  EXPECT_EQ(boostAfter(hyqWith(0, 1.0), Gait::kCrawl, dv, 2.0), Vec2::Zero());
}

TEST(SpeedLoop, LeavingTheCrawlFadesTheBoostOutAndStandingOrAResetDropsIt) {
  ControllerParams p = hyqWith(0.5, 1.0);
  p.crawl_lateral_sway = 0;
  test::WalkingWpg w("hyq", p, Gait::kCrawl, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + Vec2(-0.02, 0);
  for (int k = 0; k < 1000; ++k) w.tick();
  const double b = w.out.speed_boost.x();
  ASSERT_GT(b, 0);
  // A zero command (the crawl stepping in place): nothing to boost along; it fades out with
  // the governor's 0.1 s (1 - dt / 0.1 per tick), v_d does not jump.
  // Relative rounding of one tick's product [-]: float's epsilon with margin, or double's.
  const double rel = std::is_same_v<Scalar, float> ? 1e-6 : 1e-12;
  w.wi.H_v_des.setZero();
  w.tick();
  EXPECT_NEAR(w.out.speed_boost.x(), b * (1 - 0.001 / 0.1), rel * b);
  for (int k = 0; k < 999; ++k) w.tick();
  EXPECT_LT(w.out.speed_boost.x(), 1e-4 * b);
  // A switch to the trot: the same fade once the scheduler trots.
  w.wi.H_v_des = Vec2(kVx, 0);
  for (int k = 0; k < 1000; ++k) w.tick();
  const double b_crawl = w.out.speed_boost.x();
  ASSERT_GT(b_crawl, 0);
  const double last = switchToTrot(w, rel, [&](double before, double now, int k) {
    EXPECT_LE(now, before * (1 + rel)) << k;  // not integrating in the trot
  });
  EXPECT_LT(last, 1e-2 * b_crawl);
  // Standing: dropped at once (the stance references do not sweep under a robot that does not
  // step); a reset as well (the controller resets the WPG at each stand-up).
  w.wi.gait = Gait::kCrawl;
  for (int k = 0; k < 3000; ++k) w.tick();
  ASSERT_GT(w.out.speed_boost.x(), 0);
  w.r.wpg.reset(p.q_nominal);
  w.wi.H_v_kin = w.wi.H_v_des;  // no error after the reset: a fresh WPG's boost stays 0
  w.tick();
  EXPECT_EQ(w.out.speed_boost, Vec2::Zero());
  w.wi.H_v_kin = w.wi.H_v_des + Vec2(-0.02, 0);
  for (int k = 0; k < 1000; ++k) w.tick();
  ASSERT_GT(w.out.speed_boost.x(), 0);
  w.wi.gait = Gait::kStand;
  for (int k = 0; k < 3000 && w.out.schedule.gait != Gait::kStand; ++k) w.tick();
  ASSERT_EQ(w.out.schedule.gait, Gait::kStand);
  EXPECT_EQ(w.out.speed_boost, Vec2::Zero());
}

TEST(SpeedLoop, TheTrotsLoopIsTheSameIntegralWithItsOwnGainAndBoundOnRoughGround) {
  const Vec2 dv(-0.02, 0.01);
  const double k = 1.0;
  int n = 0;
  const Vec2 b = boostAfter(roughWith(0, 1.0, k, 1.0), Gait::kTrot, dv, 2.0, &n);
  ASSERT_GT(n, 1000);
  constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-9;
  EXPECT_NEAR(b.x(), -k * dv.x() * n * 0.001, kTol);
  EXPECT_NEAR(b.y(), -k * dv.y() * n * 0.001, kTol);
  // The crawl's gain does not act in the trot, nor the trot's in the crawl.
  EXPECT_EQ(boostAfter(roughWith(0.5, 1.0, 0, 1.0), Gait::kTrot, dv, 2.0), Vec2::Zero());
  EXPECT_EQ(boostAfter(roughWith(0, 1.0, k, 1.0), Gait::kCrawl, dv, 2.0), Vec2::Zero());
  // Its own bound, not the crawl's.
  const Vec2 big(-0.1, -0.1);
  EXPECT_NEAR(boostAfter(roughWith(0, 1.0, 2.0, 0.1), Gait::kTrot, big, 5.0).norm(), 0.1 * kVx,
              1e-6);
  EXPECT_EQ(boostAfter(roughWith(0.5, 1.0, k, 1.0), Gait::kStand, dv, 2.0), Vec2::Zero());
}

TEST(SpeedLoop, OnFlatGroundTheTrotsLoopDoesNothing) {
  // HyQ's committed roughness band: the rig's flat ground has the rough share 0, so neither
  // the integral nor the bound acts (HyQ's flat trot walks at v_d; a boost there pushed a
  // 0.5 m/s trot past what HyQ walks, and it fell: tests/suite/README.md "HyQ's trot speed loop").
  const ControllerParams p = hyqWith(0, 1.0, 1.0, 1.0);
  ASSERT_GT(p.roughness_low, 0);
  EXPECT_EQ(boostAfter(p, Gait::kTrot, Vec2(-0.05, 0.02), 2.0), Vec2::Zero());
}

TEST(SpeedLoop, ALowerBoundAfterASwitchIsReachedByTheFadeNotAJump) {
  // The crawl's loop at its bound 0.2 |v_cmd|, then a switch to a trot whose loop allows 0.1:
  // the boost comes down no faster than the 0.1 s fade, settles at the trot's bound and stays
  // there (the trot's error still pushes it up).
  ControllerParams p = roughWith(2.0, 0.2, 2.0, 0.1);
  p.crawl_lateral_sway = 0;
  test::WalkingWpg w("hyq", p, Gait::kCrawl, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + Vec2(-0.1, 0);
  for (int k = 0; k < 5000; ++k) w.tick();
  ASSERT_NEAR(w.out.speed_boost.x(), 0.2 * kVx, 1e-6);
  const double rel = std::is_same_v<Scalar, float> ? 1e-6 : 1e-12;
  int exact = 0;
  const double last = switchToTrot(w, rel, [&](double before, double now, int k) {
    // Above the trot's bound the error still pushes up, so the boost sits at the fade of
    // last tick's norm: exactly 1 - dt / 0.1 per tick, not slower.
    if (before * (1 - 0.001 / 0.1) > 0.1 * kVx * (1 + 1e-4)) {
      EXPECT_NEAR(now, before * (1 - 0.001 / 0.1), rel * before) << k;
      ++exact;
    }
  });
  EXPECT_GT(exact, 50);  // ln 2 / 0.01: about 69 ticks from 0.03 down to 0.015 m/s
  EXPECT_NEAR(last, 0.1 * kVx, 1e-6);
}

TEST(SpeedLoop, HalfTheRoughShareHalvesTheTrotsGainAndBound) {
  // The band from -1 to 1 m: the rig's roughness 0 is its middle, the share 0.5.
  ControllerParams p = hyqWith(0, 1.0, 1.0, 1.0);  // the bound out of the way, first
  p.roughness_low = -1;
  p.roughness_high = 1;
  const Vec2 dv(-0.02, 0.01);
  int n = 0;
  const Vec2 b = boostAfter(p, Gait::kTrot, dv, 2.0, &n);
  ASSERT_GT(n, 1000);
  constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-9;
  EXPECT_NEAR(b.x(), -0.5 * dv.x() * n * 0.001, kTol);
  EXPECT_NEAR(b.y(), -0.5 * dv.y() * n * 0.001, kTol);
  p.trot_speed_gain = 2;
  p.trot_speed_boost_max = Scalar(0.2);
  EXPECT_NEAR(boostAfter(p, Gait::kTrot, Vec2(-0.1, -0.1), 5.0).norm(), 0.5 * 0.2 * kVx, 1e-6);
}

TEST(SpeedLoop, RoughThenFlatGroundFadesTheTrotsBoostOut) {
  ControllerParams p = roughWith(0, 1.0, 2.0, 0.2);
  test::WalkingWpg w("hyq", p, Gait::kTrot, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + Vec2(-0.1, 0);
  for (int k = 0; k < 5000; ++k) w.tick();
  ASSERT_NEAR(w.out.speed_boost.x(), 0.2 * kVx, 1e-6);
  // Flat ground: HyQ's band again (the WPG reads the rig's params), the share 0, so the
  // bound is 0 and nothing integrates: the boost fades by exactly 1 - dt / 0.1 per tick.
  const ControllerParams h = test::hyqParams();
  w.p.roughness_low = h.roughness_low;
  w.p.roughness_high = h.roughness_high;
  const double rel = std::is_same_v<Scalar, float> ? 1e-6 : 1e-12;
  double last = w.out.speed_boost.x();
  for (int k = 0; k < 1000; ++k) {
    w.tick();
    const double now = w.out.speed_boost.x();
    EXPECT_NEAR(now, last * (1 - 0.001 / 0.1), rel * last) << k;
    last = now;
  }
  EXPECT_LT(last, 1e-4 * 0.2 * kVx);
}

TEST(SpeedLoop, TheErrorIsAgainstTheCommandNotTheGovernorsShare) {
  // The trailing-leg governor at 0 (its band below 0: every stance foot is past its start):
  // v_scale -> 0, and the loop still integrates v_cmd - v_kin (tests/suite/README.md "HyQ's trot
  // speed loop": it makes up what the governor holds back), not v_scale v_cmd - v_kin.
  ControllerParams p = roughWith(0, 1.0, 1.0, 1.0);
  p.trail_slow_start = -1;
  p.trail_slow_stop = Scalar(-0.5);
  const Vec2 dv(-0.02, 0.01);
  test::WalkingWpg w("hyq", p, Gait::kTrot, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + dv;
  int n = 0;
  for (int k = 0; k < 2000; ++k) {
    w.tick();
    if (w.out.schedule.gait == Gait::kTrot) ++n;
  }
  ASSERT_GT(n, 1000);
  EXPECT_LT(w.out.v_scale, 1e-6);
  constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-9;
  EXPECT_NEAR(w.out.speed_boost.x(), -dv.x() * n * 0.001, kTol);
  EXPECT_NEAR(w.out.speed_boost.y(), -dv.y() * n * 0.001, kTol);
}

}  // namespace
}  // namespace wbc
