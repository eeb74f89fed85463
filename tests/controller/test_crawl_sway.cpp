// tests/controller — the crawl's lateral sway (gait/crawl_sway.hpp, gait.crawl_lateral_sway):
// the profile against its closed form for HyQ's sequence, its sign for any sequence, its
// rate against a finite difference, and the WPG's use of it (stance references, footholds).
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "gait/crawl_sway.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

using test::hyqParams;

constexpr double kPi = 3.141592653589793;
// float builds: the profile's trigonometry in single precision.
constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-12;  // relative

GaitParams crawl(std::array<Scalar, kNumLegs> liftoff, Scalar duty) {
  GaitParams g;
  g.swing_frequency = 2.5;
  g.duty_factor = duty;
  g.liftoff_phase = liftoff;
  return g;
}

TEST(CrawlSway, HyqSequenceSwaysAsMinusASineOfThePhase) {
  // LH 0, LF 0.25, RH 0.5, RF 0.75 (robots/hyq/params.yaml), duty 0.75: the left legs swing
  // in [0, 0.5), the right ones in [0.5, 1), so the first harmonic of the sides is sin(2 pi phi).
  const GaitParams g = crawl({0.25, 0.75, 0.0, 0.5}, 0.75);
  const double A = 0.02;
  for (int k = 0; k <= 64; ++k) {
    const double phi = k / 64.0;
    Scalar y = 0, dy = 0;
    ASSERT_TRUE(crawlSway(g, Scalar(phi), Scalar(A), y, dy));
    EXPECT_NEAR(y, -A * std::sin(2 * kPi * phi), A * kTol) << phi;
    EXPECT_NEAR(dy, -2 * kPi * A * std::cos(2 * kPi * phi), 2 * kPi * A * kTol) << phi;
  }
}

TEST(CrawlSway, AwayFromTheSwingingSideForAnySequence) {
  // In the middle of each leg's swing the base is on the other side (y of H is left), for
  // HyQ's and ANYmal's sequence (duty 0.75 and 0.8: the same harmonic, shifted by 0.025), the
  // sides in the other order (LF LH RF RH: a cosine component) and a sequence at no quarter
  // phases (LF .1, LH .35, RF .6, RH .85 at duty 0.8).
  for (const GaitParams& g :
       {crawl({0.25, 0.75, 0.0, 0.5}, 0.75), crawl({0.25, 0.75, 0.0, 0.5}, 0.8),
        crawl({0.0, 0.5, 0.25, 0.75}, 0.75), crawl({0.1, 0.6, 0.35, 0.85}, 0.8)}) {
    for (int i = 0; i < kNumLegs; ++i) {
      const bool left = i == 0 || i == 2;
      const Scalar mid = g.liftoff_phase[i] + (1 - g.duty_factor) / 2;
      Scalar y = 0, dy = 0;
      ASSERT_TRUE(crawlSway(g, mid, Scalar(0.03), y, dy));
      if (left)
        EXPECT_LT(y, -0.01) << "leg " << i;
      else
        EXPECT_GT(y, 0.01) << "leg " << i;
    }
  }
}

TEST(CrawlSway, RateIsTheDerivativeOfTheOffset) {
  // An asymmetric sequence (no closed form used): central difference of y against dy/dphi.
  const GaitParams g = crawl({0.1, 0.6, 0.35, 0.85}, 0.8);
  const double h = std::is_same_v<Scalar, float> ? 1e-3 : 1e-6;
  for (int k = 0; k < 20; ++k) {
    const double phi = 0.05 * k + 0.013;
    Scalar y0 = 0, y1 = 0, dy = 0, unused = 0;
    ASSERT_TRUE(crawlSway(g, Scalar(phi - h), Scalar(0.03), y0, unused));
    ASSERT_TRUE(crawlSway(g, Scalar(phi + h), Scalar(0.03), y1, unused));
    ASSERT_TRUE(crawlSway(g, Scalar(phi), Scalar(0.03), unused, dy));
    const double fd = (double(y1) - double(y0)) / (2 * h);
    // float: y's rounding (6e-8 x 0.03) over 2 h dominates; double: h^2 y''' / 6.
    const double tol = std::is_same_v<Scalar, float> ? 2e-3 : 1e-7;
    EXPECT_NEAR(dy, fd, tol) << phi;
  }
}

TEST(CrawlSway, NoSwayWithoutASideHarmonicOrAmplitude) {
  // A pattern where a left and a right leg always swing together has no left/right
  // harmonic: no sway; nor has a crawl alternating sides (LF, RF, LH, RH a quarter apart:
  // the sides repeat twice per cycle). Amplitude 0: none either.
  for (const GaitParams& g :
       {crawl({0.0, 0.5, 0.5, 0.0}, 0.5), crawl({0.0, 0.25, 0.5, 0.75}, 0.75)}) {
    Scalar y = 1, dy = 1;
    EXPECT_FALSE(crawlSway(g, Scalar(0.3), Scalar(0.03), y, dy));
    EXPECT_EQ(y, 0);
    EXPECT_EQ(dy, 0);
  }
  Scalar y = 1, dy = 1;
  y = dy = 1;
  EXPECT_FALSE(crawlSway(crawl({0.25, 0.75, 0.0, 0.5}, 0.75), Scalar(0.3), Scalar(0), y, dy));
  EXPECT_EQ(y, 0);
  EXPECT_EQ(dy, 0);
}

/// HyQ at q_nominal crawling at 0.15 m/s, the WPG alone (wpg_rig.hpp).
struct CrawlRig : test::WalkingWpg {
  explicit CrawlRig(const ControllerParams& params)
      : WalkingWpg("hyq", params, Gait::kCrawl, Scalar(0.15)) {}
};

TEST(CrawlSway, StanceReferencesCarryTheSwayRate) {
  // First tick of the crawl (the scheduler starts 0.1 s before LH's lift-off, four feet
  // down; the references still at q_nominal in both runs): the stance feet's reference
  // velocity differs along y by the sway's rate, -dy/dt (feed-forward), plus the centring
  // pull towards the swayed footholds, -k_c y, k_c = max(stance_centering_gain, sway_gain)
  // in a crawl. y = -A sin(2 pi (phi + lead)) in closed form at the scheduler's phase, lead
  // 0.04 of a cycle; x, z untouched.
  ControllerParams off = hyqParams();
  off.crawl_lateral_sway = 0;
  // The speed loop off: the rig's base does not sway, so the loop would integrate the sway
  // rate as a speed error and move the references by it.
  off.crawl_speed_gain = 0;
  ControllerParams on = off;
  const double A = 0.02;
  on.crawl_lateral_sway = A;
  on.crawl_lateral_sway_lead = 0.04;
  CrawlRig a(off), b(on);
  a.tick();
  b.tick();
  const double f_cycle = off.crawl.swing_frequency * (1 - off.crawl.duty_factor);
  const double phi = b.out.schedule.phase + on.crawl_lateral_sway_lead;
  const double y = -A * std::sin(2 * kPi * phi);
  const double y_rate = -2 * kPi * f_cycle * A * std::cos(2 * kPi * phi);
  const double k_c = std::fmax(off.stance_centering_gain, off.sway_gain);
  int stance = 0;
  for (int i = 0; i < kNFeet; ++i) {
    ASSERT_EQ(a.out.state[i], b.out.state[i]);
    if (a.out.state[i] != LegState::kStance) continue;
    ++stance;
    const Vec3 d = b.out.W_v_foot_des[i] - a.out.W_v_foot_des[i];
    EXPECT_NEAR(d.y(), -y_rate - k_c * y, 1e-5) << "leg " << i;
    EXPECT_NEAR(d.x(), 0, 1e-9) << "leg " << i;
    EXPECT_NEAR(d.z(), 0, 1e-9) << "leg " << i;
  }
  EXPECT_EQ(stance, 4);
  EXPECT_GT(std::fabs(y_rate), 0.05);  // the sway moves here (phi + lead near 0)
}

TEST(CrawlSway, FootholdsArePlannedForTheSwayAtTouchDown) {
  // Each swing ends at its foothold shifted by -y at its touch-down phase plus the lead, y = -A
  // sin(2 pi phi) in closed form: without the lead LH lands (phase 0.25) with the base swayed
  // right by A, so A further left, RH (0.75) A further right, LF and RF (0.5, 1.0), where the
  // sway crosses zero, where they would without it; a lead of 0.04 cycles moves all four
  // (LF's shift 0.25 A, not 0). The rig's base does not sway (measured velocity v_d), so
  // the speed error, v_kin - v_d - dy/dt, reads -dy/dt and with crawl_velocity_gain k moves
  // the foothold by -k dy/dt (dy/dt = -2 pi f A cos(2 pi (phi + lead)), f = f_sw (1 - D)):
  // the rate added instead of subtracted fails the k = 0.05 case. Two contact times:
  //  - contact three ticks before T_sw (the load ramp off: the clock would otherwise wait
  //    for the touch-down from 50 ms before): the last swing tick's reference;
  //  - at T_sw (kReaching): the next lift-off waits for this leg (duty 0.75: no four-feet
  //    phase), the clock is held on the touch-down tick and the sway's rate is zero then,
  //    so the k term is absent.
  for (const bool at_reach : {false, true}) {
    for (const double k : {0.0, 0.05}) {
      ControllerParams off = hyqParams();
      off.crawl_velocity_gain = k;
      off.crawl_lateral_sway = 0;
      off.crawl_speed_gain = 0;  // the unswayed rig reads the sway rate as a speed error
      off.load_ramp_time = 0;    // the clock holds for a lift-off this far ahead: none
      ControllerParams on = off;
      const double A = 0.02;
      on.crawl_lateral_sway = A;
      on.crawl_lateral_sway_lead = 0.04;
      const int T_ticks = static_cast<int>(std::lround(1 / (on.crawl.swing_frequency * 0.001)));
      const auto lastTouchdown = [&](const ControllerParams& q, std::array<double, kNFeet>& y,
                                     std::array<double, kNFeet>& phase) {
        CrawlRig r(q);
        std::array<int, kNFeet> swing_ticks{};
        std::array<double, kNFeet> last_y{}, last_phase{};
        std::array<bool, kNFeet> last_held{};
        for (int t = 0; t < 8000; ++t) {
          for (int i = 0; i < kNFeet; ++i) {
            swing_ticks[i] = r.out.state[i] == LegState::kStance ? 0 : swing_ticks[i] + 1;
            r.wi.contact[i] =
                r.out.state[i] == LegState::kStance ||
                (at_reach ? r.out.state[i] == LegState::kReaching : swing_ticks[i] >= T_ticks - 3);
          }
          const auto before = r.out.state;
          r.r.wpg.update(r.wi, r.r.base, r.r.kin, q.q_nominal, r.out);
          for (int i = 0; i < kNFeet; ++i) {
            if (r.out.state[i] != LegState::kStance) {  // the swing reference of this tick
              last_y[i] = r.out.W_p_foot_des[i].y();
              last_phase[i] = r.out.schedule.phase;
              last_held[i] = r.out.schedule.held;
            } else if (before[i] != LegState::kStance) {  // touched down: its last swing tick
              EXPECT_EQ(last_held[i], at_reach) << "leg " << i;
              y[i] = last_y[i];
              phase[i] = last_phase[i];
            }
          }
        }
      };
      std::array<double, kNFeet> y_off{}, y_on{}, ph_off{}, ph_on{};
      lastTouchdown(off, y_off, ph_off);
      lastTouchdown(on, y_on, ph_on);
      const double f = on.crawl.swing_frequency * (1 - on.crawl.duty_factor);
      const double lead = on.crawl_lateral_sway_lead;
      for (int i = 0; i < kNFeet; ++i) {
        ASSERT_NE(y_off[i], 0) << "leg " << i << " never touched down";
        const double touchdown = on.crawl.liftoff_phase[i] + (1 - on.crawl.duty_factor);
        // The speed error of the touch-down tick (the foothold is re-planned every
        // tick).
        const double y_rate =
            at_reach ? 0.0 : -2 * kPi * f * A * std::cos(2 * kPi * (ph_on[i] + lead));
        const double shift = A * std::sin(2 * kPi * (touchdown + lead)) - k * y_rate;
        // Before T_sw the last swing reference is 2.5e-4 of the step short of the
        // foothold (0.5 (1 - cos(pi 4 / 400))), in both runs, whose steps differ by the
        // shift: up to 5e-6 m; at T_sw it is the foothold (rounding); float builds: 0.3
        // m at 6e-8.
        const double tol = (at_reach ? 1e-9 : 3e-4 * std::fabs(shift)) +
                           (std::is_same_v<Scalar, float> ? 3e-6 : 0);
        EXPECT_NEAR(y_on[i] - y_off[i], shift, tol)
            << "leg " << i << ", k " << k << (at_reach ? ", at T_sw" : ", before T_sw");
      }
    }
  }
}

}  // namespace
}  // namespace wbc
