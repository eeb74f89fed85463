// Crawl speed loop (issue 8 session 21, params.hpp crawl_speed_gain / crawl_speed_boost_max):
// in the walking crawl the WPG adds to v_d the integral of k (v_cmd - v_kin), v_kin from the
// stance legs' kinematics (the lateral sway's commanded rate taken out), bounded by
// crawl_speed_boost_max |v_cmd|; in the trot, standing and after a reset it is zero. WPG
// only (no simulator), the generated HyQ model and robots/{hyq,anymal}/params.yaml.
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
/// error alone. The last tick's crawl boost [m/s] and, in `n_integrating`, the ticks that
/// integrated (those the scheduler crawled, a held clock included: the crawl makes up the
/// wait).
Vec2 boostAfter(ControllerParams p, Gait gait, const Vec2& dv, double seconds,
                int* n_integrating = nullptr) {
  p.crawl_lateral_sway = 0;
  test::WalkingWpg w("hyq", p, gait, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + dv;
  int n = 0;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.001)); ++k) {
    w.tick();
    if (w.out.schedule.gait == Gait::kCrawl) ++n;
  }
  if (n_integrating != nullptr) *n_integrating = n;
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
  // With the loop HyQ's crawl apex is 0.14 m (README "HyQ's crawl over a riser": at 0.12 m the
  // faster crawl fell at 15 of 48 riser positions).
  EXPECT_NEAR(h.crawl.step_height, 0.14, 1e-6);
  EXPECT_EQ(test::robotParams("anymal").crawl_speed_gain, 0);
}

TEST(CrawlSpeedLoop, TheBoostIsTheIntegralOfTheSpeedError) {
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

TEST(CrawlSpeedLoop, TheLateralSwayIsNotASpeedError) {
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
  const Vec2 b0 = w.out.crawl_boost;
  for (int k = 0; k < 300; ++k) w.tick();
  const double dy = sway(w.out.schedule.phase) - y0;
  ASSERT_GT(std::fabs(dy), 0.01);  // the sway moved by more than 1 cm [m]
  // [m/s]: the rate's Euler sum against the offset's change, 1e-3 of dy here.
  EXPECT_NEAR(w.out.crawl_boost.y() - b0.y(), 0.5 * dy, 2e-5);
  EXPECT_NEAR(w.out.crawl_boost.x(), 0, 1e-9);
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

TEST(CrawlSpeedLoop, LeavingTheCrawlFadesTheBoostOutAndStandingOrAResetDropsIt) {
  ControllerParams p = hyqWith(0.5, 1.0);
  p.crawl_lateral_sway = 0;
  test::WalkingWpg w("hyq", p, Gait::kCrawl, Scalar(kVx));
  w.wi.H_v_kin = w.wi.H_v_des + Vec2(-0.02, 0);
  for (int k = 0; k < 1000; ++k) w.tick();
  const double b = w.out.crawl_boost.x();
  ASSERT_GT(b, 0);
  // A zero command (the crawl stepping in place): nothing to boost along; it fades out with
  // the governor's 0.1 s (1 - dt / 0.1 per tick), v_d does not jump.
  // Relative rounding of one tick's product [-]: float's epsilon with margin, or double's.
  const double rel = std::is_same_v<Scalar, float> ? 1e-6 : 1e-12;
  w.wi.H_v_des.setZero();
  w.tick();
  EXPECT_NEAR(w.out.crawl_boost.x(), b * (1 - 0.001 / 0.1), rel * b);
  for (int k = 0; k < 999; ++k) w.tick();
  EXPECT_LT(w.out.crawl_boost.x(), 1e-4 * b);
  // A switch to the trot: the same fade once the scheduler trots.
  w.wi.H_v_des = Vec2(kVx, 0);
  for (int k = 0; k < 1000; ++k) w.tick();
  const double b_crawl = w.out.crawl_boost.x();
  ASSERT_GT(b_crawl, 0);
  w.wi.gait = Gait::kTrot;
  double last = b_crawl;
  int trot_ticks = 0;
  for (int k = 0; k < 3000 && trot_ticks < 500; ++k) {
    w.tick();
    const double now = w.out.crawl_boost.x();
    EXPECT_GE(now, last * (1 - 0.001 / 0.1) * (1 - rel)) << k;  // never faster than the fade
    if (w.out.schedule.gait == Gait::kTrot) {
      ++trot_ticks;
      EXPECT_LE(now, last * (1 + rel)) << k;  // not integrating in the trot
    }
    last = now;
  }
  ASSERT_EQ(trot_ticks, 500);
  EXPECT_LT(last, 1e-2 * b_crawl);
  // Standing: dropped at once (the stance references do not sweep under a robot that does not
  // step); a reset as well (the controller resets the WPG at each stand-up).
  w.wi.gait = Gait::kCrawl;
  for (int k = 0; k < 3000; ++k) w.tick();
  ASSERT_GT(w.out.crawl_boost.x(), 0);
  w.r.wpg.reset(p.q_nominal);
  w.wi.H_v_kin = w.wi.H_v_des;  // no error after the reset: a fresh WPG's boost stays 0
  w.tick();
  EXPECT_EQ(w.out.crawl_boost, Vec2::Zero());
  w.wi.H_v_kin = w.wi.H_v_des + Vec2(-0.02, 0);
  for (int k = 0; k < 1000; ++k) w.tick();
  ASSERT_GT(w.out.crawl_boost.x(), 0);
  w.wi.gait = Gait::kStand;
  for (int k = 0; k < 3000 && w.out.schedule.gait != Gait::kStand; ++k) w.tick();
  ASSERT_EQ(w.out.schedule.gait, Gait::kStand);
  EXPECT_EQ(w.out.crawl_boost, Vec2::Zero());
}

}  // namespace
}  // namespace wbc
