// tests/controller — §6's stability margins in the WPG (params.hpp min_opposite_load,
// trot_min_stance_load; gait/walking_pattern_generator.cpp): the minimum loads it hands the
// QP's F_z bounds (wbc/tasks.cpp; the QP side in test_wbc.cpp), tick by tick over HyQ's
// crawl and trot at q_nominal (feet fixed, the WPG alone), checked against what §6 asks:
// the leg diagonally opposite a crawl swing keeps a share of the weight while that leg is
// unloaded, the staying trot pair keeps one while the other pair unloads, and both keys at
// 0 (every committed params file) hand the QP no minimum at all.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "wpg_rig.hpp"

namespace wbc {
namespace {

using test::hyqParams;

/// HyQ at q_nominal walking gait `g` at `vx` [m/s], the WPG alone (wpg_rig.hpp), and its
/// weight m g [N].
struct Rig : test::WalkingWpg {
  Scalar weight = 0;
  Rig(const ControllerParams& params, Gait g, Scalar vx) : WalkingWpg("hyq", params, g, vx) {
    const RobotConstants& rc = *findRobotModel("hyq")->constants;
    weight = rc.total_mass * rc.gravity;
  }
};

constexpr int kOpposite[kNFeet] = {3, 2, 1, 0};  // LF<->RH, RF<->LH
// Relative tolerance on a minimum load: its product's rounding (float builds: single).
constexpr double kRel = std::is_same_v<Scalar, float> ? 1e-6 : 1e-12;

TEST(StabilityMargins, CrawlKeepsTheShareOnTheLegOppositeTheSwing) {
  ControllerParams p = hyqParams();
  p.min_opposite_load = 0.1;
  ASSERT_GT(p.load_ramp_time, 0);
  Rig rig(p, Gait::kCrawl, 0.15);
  int swinging_ticks = 0, ramp_ticks = 0;
  for (int t = 0; t < 6000; ++t) {
    rig.tick();
    const WpgOutput& o = rig.out;
    for (int i = 0; i < kNFeet; ++i) {
      const int j = kOpposite[i];
      if (!o.stance[i]) {
        EXPECT_EQ(o.min_load[i], 0) << "a swinging leg carries no minimum, leg " << i;
        continue;
      }
      if (!o.stance[j]) {  // its diagonal partner is in the air: the whole share
        ++swinging_ticks;
        EXPECT_NEAR(o.min_load[i], 0.1 * rig.weight, kRel * rig.weight) << "tick " << t;
      } else if (o.load_scale[j] < 1) {  // the partner (un)loads: a share of the share
        ++ramp_ticks;
        // in proportion to the load the partner has shed (its own ramp: §6's gradual
        // unloading), the whole share on its last stance tick, where load_scale is 0
        EXPECT_NEAR(o.min_load[i], (1 - o.load_scale[j]) * 0.1 * rig.weight, kRel * rig.weight)
            << "tick " << t;
      } else {
        EXPECT_EQ(o.min_load[i], 0) << "tick " << t << " leg " << i;
      }
    }
  }
  // Every leg swings several times in 6 s (a 1.6 s cycle), each with its ramps.
  EXPECT_GT(swinging_ticks, 4 * 500);
  EXPECT_GT(ramp_ticks, 100);
}

TEST(StabilityMargins, CrawlUnloadingRaisesTheOppositeMinimumSmoothly) {
  // Over an unloading ramp the partner's minimum follows (1 - load_scale) x share x m g: it
  // rises with no jump larger than the ramp's own step (dt / load_ramp_time of the share).
  ControllerParams p = hyqParams();
  p.min_opposite_load = 0.1;
  Rig rig(p, Gait::kCrawl, 0.15);
  std::array<Scalar, kNFeet> prev{};
  const Scalar step = 0.1 * rig.weight * rig.wi.dt / p.load_ramp_time;
  for (int t = 0; t < 4000; ++t) {
    rig.tick();
    for (int i = 0; i < kNFeet; ++i) {
      if (t > 0 && rig.out.stance[i]) {
        EXPECT_LE(std::fabs(rig.out.min_load[i] - prev[i]), step * 1.0001 + 1e-9)
            << "tick " << t << " leg " << i;
      }
      prev[i] = rig.out.min_load[i];
    }
  }
}

TEST(StabilityMargins, TrotKeepsTheShareOnTheStayingPairWhileTheOtherUnloads) {
  // The trot's pairs are the diagonals LF+RH and RF+LH. While one pair is down and within
  // load_ramp_time of its lift-off, each leg of the other pair, if down, keeps (1 - the
  // lifting pair's load_scale) x 0.15 m g: the whole share on the pair's last stance tick.
  // Otherwise no leg has a minimum.
  ControllerParams p = hyqParams();
  p.trot_min_stance_load = 0.15;
  ASSERT_GT(p.load_ramp_time, 0);
  Rig rig(p, Gait::kTrot, 0.25);
  constexpr int kPair[2][2] = {{0, 3}, {1, 2}};
  int unloading_ticks = 0, near_liftoff = 0;
  for (int t = 0; t < 6000; ++t) {
    rig.tick();
    const WpgOutput& o = rig.out;
    std::array<Scalar, kNFeet> expected{};
    for (int k = 0; k < 2; ++k) {
      const int a = kPair[k][0], b = kPair[k][1];
      const Scalar ttl = o.schedule.time_to_liftoff[a];
      ASSERT_EQ(o.stance[a], o.stance[b]) << "a trot pair steps together, tick " << t;
      if (!o.stance[a] || ttl < 0 || ttl >= p.load_ramp_time) continue;
      const Scalar shed = 1 - std::fmin(o.load_scale[a], o.load_scale[b]);
      if (shed > 0) ++unloading_ticks;
      if (shed > 0.9) ++near_liftoff;
      for (const int i : kPair[1 - k])
        if (o.stance[i]) expected[i] = shed * Scalar(0.15) * rig.weight;
    }
    for (int i = 0; i < kNFeet; ++i)
      EXPECT_NEAR(o.min_load[i], expected[i], kRel * rig.weight) << "tick " << t << " leg " << i;
  }
  EXPECT_GT(unloading_ticks, 10 * 40);  // ~12 lift-offs per pair in 6 s, 50 ms ramps
  EXPECT_GT(near_liftoff, 10);          // the share reaches (nearly) 0.15 m g
}

TEST(StabilityMargins, OffByDefaultAndEachKeyOnlyInItsGait) {
  // The committed HyQ file (both keys 0): no minimum in either gait. min_opposite_load acts
  // in the crawl only (three feet down), trot_min_stance_load in the trot only.
  for (const Gait g : {Gait::kCrawl, Gait::kTrot}) {
    ControllerParams committed = hyqParams();
    ASSERT_EQ(committed.min_opposite_load, 0);
    ASSERT_EQ(committed.trot_min_stance_load, 0);
    ControllerParams other = committed;
    if (g == Gait::kCrawl)
      other.trot_min_stance_load = 0.15;
    else
      other.min_opposite_load = 0.1;
    for (const ControllerParams& p : {committed, other}) {
      Rig rig(p, g, g == Gait::kCrawl ? Scalar(0.15) : Scalar(0.25));
      for (int t = 0; t < 3000; ++t) {
        rig.tick();
        for (int i = 0; i < kNFeet; ++i) ASSERT_EQ(rig.out.min_load[i], 0) << t;
      }
    }
  }
}

}  // namespace
}  // namespace wbc
