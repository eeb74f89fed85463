// Crawl speed loop (issue 8 session 21, params.hpp crawl_speed_gain / crawl_speed_boost_max):
// in the walking crawl the WPG adds to v_d the integral of k (v_cmd - v_kin), v_kin from the
// stance legs' kinematics (the lateral sway's commanded rate taken out), bounded by
// crawl_speed_boost_max |v_cmd|; in the trot, standing and after a reset it is zero. WPG
// only (no simulator), the generated HyQ model and robots/{hyq,anymal}/params.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "gait/walking_pattern_generator.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

constexpr double kVx = 0.15;  // the suite's crawl speed [m/s]

/// HyQ (feet fixed, test::WalkingWpg) walking `gait` at kVx for `seconds`, the stance legs'
/// kinematics reading v_cmd + `dv` [m/s]; the lateral sway off, so that v_kin is the speed
/// error alone. Returns the last tick's crawl boost [m/s].
Vec2 boostAfter(ControllerParams p, Gait gait, const Vec2& dv, double seconds) {
  p.crawl_lateral_sway = 0;
  test::WalkingWpg w("hyq", p, gait, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + dv;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.001)); ++k) w.tick();
  return w.out.crawl_boost;
}

ControllerParams hyqWith(double gain, double boost_max) {
  ControllerParams p = test::hyqParams();
  p.crawl_speed_gain = gain;
  p.crawl_speed_boost_max = boost_max;
  return p;
}

TEST(CrawlSpeedLoop, CommittedOnForHyqOffForAnymal) {
  const ControllerParams h = test::hyqParams();
  EXPECT_GT(h.crawl_speed_gain, 0);
  EXPECT_GT(h.crawl_speed_boost_max, 0);
  // With the loop HyQ's crawl apex is 0.14 m (README "HyQ's crawl over a riser": at 0.12 the
  // faster crawl fell at 23 of 72 riser positions).
  EXPECT_NEAR(h.crawl.step_height, 0.14, 1e-6);
  EXPECT_EQ(test::robotParams("anymal").crawl_speed_gain, 0);
}

TEST(CrawlSpeedLoop, TheBoostIsTheIntegralOfTheSpeedError) {
  const Vec2 dv(-0.02, 0.01);  // 0.02 m/s slow, drifting left [m/s]
  const double k = 0.5;
  // The crawl walks from the first tick: between two times the boost grows by k (-dv) dt.
  const Vec2 b1 = boostAfter(hyqWith(k, 1.0), Gait::kCrawl, dv, 1.0);
  const Vec2 b2 = boostAfter(hyqWith(k, 1.0), Gait::kCrawl, dv, 2.0);
  // [m/s]: an Euler sum of a constant is exact up to rounding (1000 additions of 1e-5).
  constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-9;
  EXPECT_NEAR((b2 - b1).x(), -k * dv.x() * 1.0, kTol);
  EXPECT_NEAR((b2 - b1).y(), -k * dv.y() * 1.0, kTol);
  EXPECT_GT(b1.x(), 0);  // it has been integrating since the start, not from t = 1 s
  // Twice the gain, twice the boost.
  const Vec2 b1k = boostAfter(hyqWith(2 * k, 1.0), Gait::kCrawl, dv, 1.0);
  EXPECT_NEAR(b1k.x(), 2 * b1.x(), kTol);
  // No error, no boost.
  EXPECT_EQ(boostAfter(hyqWith(k, 1.0), Gait::kCrawl, Vec2::Zero(), 2.0), Vec2::Zero());
}

TEST(CrawlSpeedLoop, TheBoostIsBoundedByAFractionOfTheCommand) {
  const Vec2 dv(-0.1, -0.1);  // far too slow for long: the integral runs into its bound
  const Vec2 b = boostAfter(hyqWith(2.0, 0.2), Gait::kCrawl, dv, 5.0);
  EXPECT_NEAR(b.norm(), 0.2 * kVx, 1e-6);
  EXPECT_GT(b.x(), 0);
  EXPECT_GT(b.y(), 0);
}

TEST(CrawlSpeedLoop, NotInTheTrotNorStanding) {
  const Vec2 dv(-0.02, 0.01);
  EXPECT_EQ(boostAfter(hyqWith(0.5, 1.0), Gait::kTrot, dv, 2.0), Vec2::Zero());
  EXPECT_EQ(boostAfter(hyqWith(0.5, 1.0), Gait::kStand, dv, 2.0), Vec2::Zero());
  EXPECT_EQ(boostAfter(hyqWith(0, 1.0), Gait::kCrawl, dv, 2.0), Vec2::Zero());
}

TEST(CrawlSpeedLoop, ResetAndAStopDropTheBoost) {
  ControllerParams p = hyqWith(0.5, 1.0);
  p.crawl_lateral_sway = 0;
  test::WalkingWpg w("hyq", p, Gait::kCrawl, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + Vec2(-0.02, 0);
  for (int k = 0; k < 1000; ++k) w.tick();
  ASSERT_GT(w.out.crawl_boost.x(), 0);
  // A zero command (the crawl stepping in place): nothing to boost along.
  w.wi.H_v_des.setZero();
  w.tick();
  EXPECT_EQ(w.out.crawl_boost, Vec2::Zero());
  // Walking again it starts over; a reset drops it as well (the controller resets the WPG at
  // each stand-up).
  w.wi.H_v_des = Vec2(kVx, 0);
  for (int k = 0; k < 500; ++k) w.tick();
  ASSERT_GT(w.out.crawl_boost.x(), 0);
  w.r.wpg.reset(p.q_nominal);
  w.wi.H_v_kin = w.wi.H_v_des;  // no error after the reset: a fresh WPG's boost stays 0
  w.tick();
  EXPECT_EQ(w.out.crawl_boost, Vec2::Zero());
}

}  // namespace
}  // namespace wbc
