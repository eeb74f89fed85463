// Step-up adaptation (issue 8, session 6; params.hpp step_up_*): a riser read from the feet's
// own measured motion, relative to the stance feet, adapts the next swings (apex, rise first).
// HyQ's generated model and robots/hyq/params.yaml; the measured feet are scripted per tick
// (no simulator): a front foot that climbs arms its same-side hind leg, a stance foot that
// slides back down off an edge adapts its own next swing, and neither a foot sinking straight
// down nor the base rising or sinking under all four feet adapts anything.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "app/params_yaml.hpp"
#include "estimation/estimation.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "registry.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

using test::hyqParams;

/// The step-up keys as measured for HyQ (robots/hyq/params.yaml; set here so the tests do not
/// follow a retuned file).
ControllerParams stepUpOn() {
  ControllerParams p = hyqParams();
  p.step_up_threshold = 0.07;
  p.step_up_clearance = 0.04;
  p.step_up_rise = 0.15;
  p.step_up_swings = 6;
  p.step_up_replan_reach = 0;  // the riser re-plan and its retry have their own tests below
  p.step_up_replan_retry = false;
  return p;
}

/// Foot offsets in H added to the nominal feet, per leg, as a function of the tick's time and
/// of the legs' states (what the scripted terrain does to the measured feet).
using Script = std::function<void(double t, const WpgOutput& out, std::array<Vec3, kNFeet>& d)>;

struct Swings {
  /// Apex of each swing, per leg, in lift-off order [m]; and how far its x reference moved from
  /// the lift-off over the first 0.1 T_sw [m] (0: it rises first; eq. 26 alone advances it by
  /// L/2 (1 - cos(0.1 pi)), 2.5 % of the step).
  std::array<std::vector<double>, kNFeet> apex;
  std::array<std::vector<double>, kNFeet> advance;
};

/// The WPG's input of a trot at 0.25 m/s (command = measured velocity), 1 ms ticks.
WpgInput trotInput(const ControllerParams& p) {
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = Gait::kTrot;
  wi.H_v_des = Vec2(0.25, 0);
  wi.H_v_kin = wi.H_v_des;
  wi.height_des = p.nominal_height;
  return wi;
}

/// HyQ trotting at 0.25 m/s (command = measured velocity), touch-down as soon as detection is
/// on; `script` moves the measured feet. Runs `seconds` and records every swing.
Swings trot(const ControllerParams& p, const Script& script, double seconds) {
  test::NominalWpg rig;
  if (!test::makeNominalWpg("hyq", p, rig)) return {};
  WalkingPatternGenerator& wpg = rig.wpg;
  const ModelKinematics& kin = rig.kin;
  BaseState& base = rig.base;
  const std::array<Vec3, kNFeet> nominal = base.H_p_foot;
  WpgInput wi = trotInput(p);
  WpgOutput out;
  Swings s;
  std::array<double, kNFeet> t_lift{};
  std::array<double, kNFeet> x_lift{};
  std::array<bool, kNFeet> swinging{};
  std::array<Vec3, kNFeet> d;
  d.fill(Vec3::Zero());  // (Eigen does not zero-initialise)
  for (int k = 0; k < static_cast<int>(seconds / wi.dt); ++k) {
    const double t = k * wi.dt;
    script(t, out, d);
    for (int i = 0; i < kNFeet; ++i) {
      base.H_p_foot[i] = nominal[i] + d[i];
      wi.contact[i] = out.state[i] == LegState::kSwingDown || out.state[i] == LegState::kReaching;
    }
    wpg.update(wi, base, kin, p.q_nominal, out);
    const double T_sw = 1.0 / out.trot_frequency;
    for (int i = 0; i < kNFeet; ++i) {
      const bool sw = out.state[i] != LegState::kStance;
      if (sw && !swinging[i]) {
        t_lift[i] = t;
        x_lift[i] = out.W_p_foot_des[i].x();
        s.apex[i].push_back(out.swing_height[i]);
        s.advance[i].push_back(0.0);
      }
      if (sw && t - t_lift[i] < 0.1 * T_sw)
        s.advance[i].back() =
            std::fmax(s.advance[i].back(), std::fabs(out.W_p_foot_des[i].x() - x_lift[i]));
      swinging[i] = sw;
    }
  }
  return s;
}

constexpr int kLF = 0, kRF = 1, kLH = 2, kRH = 3;

/// A swing that rises first has not advanced at all over its first 0.1 T_sw (x of eq. 26 held
/// at 0 exactly); one of eq. 26 moves by 2.5 % of its step.
bool risesFirst(double advance) { return advance < 1e-7; }

/// Leg `i`'s swings equal in both runs (apex, advance).
void expectSameSwings(const Swings& a, const Swings& b, int i) {
  ASSERT_EQ(a.apex[i].size(), b.apex[i].size()) << i;
  for (std::size_t k = 0; k < a.apex[i].size(); ++k) {
    EXPECT_EQ(a.apex[i][k], b.apex[i][k]) << i << " " << k;
    EXPECT_EQ(a.advance[i][k], b.advance[i][k]) << i << " " << k;
  }
}

ControllerParams off(ControllerParams p) {
  p.step_up_threshold = 0;
  return p;
}

TEST(StepUp, FlatGroundReadsNothingOnOrOff) {
  const ControllerParams p = off(hyqParams());  // robots/hyq/params.yaml has it on
  const Script none = [](double, const WpgOutput&, std::array<Vec3, kNFeet>&) {};
  const Swings s = trot(p, none, 5.0);
  const Swings s_on = trot(stepUpOn(), none, 5.0);
  for (int i = 0; i < kNFeet; ++i) {
    ASSERT_GE(s.apex[i].size(), 4u) << i;
    for (std::size_t k = 0; k < s.apex[i].size(); ++k)
      EXPECT_EQ(s.apex[i][k], p.trot.step_height) << i << " " << k;  // flat: the paper's apex
    expectSameSwings(s, s_on, i);                                    // nothing read on flat
  }
}

/// LF's first swing lands on a 10 cm step (its foot rises 0.1 m over that swing and stays).
Script lfStepsUp() {
  return [phase = 0](double, const WpgOutput& out, std::array<Vec3, kNFeet>& d) mutable {
    const bool swinging = out.state[kLF] != LegState::kStance;
    if (phase == 0 && swinging) phase = 1;
    if (phase == 1 && !swinging) phase = 2;
    if (phase == 1) d[kLF].z() = std::fmin(0.1, d[kLF].z() + 0.002);
  };
}

TEST(StepUp, AFrontFootThatClimbedAdaptsTheSameSideHindSwings) {
  const ControllerParams p = stepUpOn();
  // 4 s: the climb makes the ground read rough, and HyQ's rough duty 0.6 (a 0.83 s trot
  // cycle at 3 Hz) leaves LH 3 swings in 3 s.
  const Swings s = trot(p, lfStepsUp(), 4.0);
  const Swings s_off = trot(off(p), lfStepsUp(), 4.0);
  ASSERT_GE(s.apex[kLH].size(), 4u);
  ASSERT_EQ(s.apex[kLH].size(), s_off.apex[kLH].size());
  // LF's climb counts at its next lift-off (where it stood); LH's swings after that clear the
  // climb plus the clearance and rise first (off: the rough-ground apex, advancing at once);
  // the other legs' swings are those of the run without the adaptation.
  int adapted = 0;
  for (std::size_t k = 0; k < s.apex[kLH].size(); ++k) {
    EXPECT_LE(s_off.apex[kLH][k], p.rough_step_height + 1e-6) << k;
    EXPECT_FALSE(risesFirst(s_off.advance[kLH][k])) << k;
    if (s.apex[kLH][k] >= 0.1 + p.step_up_clearance - 1e-3) {
      ++adapted;
      EXPECT_TRUE(risesFirst(s.advance[kLH][k])) << k;
    } else {
      EXPECT_FALSE(risesFirst(s.advance[kLH][k])) << k;
    }
  }
  EXPECT_GE(adapted, 2);
  for (int i : {kLF, kRF, kRH}) expectSameSwings(s, s_off, i);
}

/// After RF's first touch-down its foot slides `back` m backwards and 0.12 m down within
/// 50 ms (off a riser edge), then stays.
Script rfSlides(double back) {
  // phase 0 before, 1 in the first swing, 2 sliding, 3 done
  return [back, phase = 0, ticks = 0](double, const WpgOutput& out,
                                      std::array<Vec3, kNFeet>& d) mutable {
    if (phase == 0 && out.state[kRF] != LegState::kStance) phase = 1;
    if (phase == 1 && out.state[kRF] == LegState::kStance) phase = 2;
    if (phase == 2) {
      d[kRF] += Vec3(Scalar(-back), 0, Scalar(-0.12)) / 50;
      if (++ticks == 50) phase = 3;
    }
  };
}

TEST(StepUp, AFootThatSlidBackDownOffAnEdgeAdaptsItsNextSwing) {
  const ControllerParams p = stepUpOn();
  const Swings s = trot(p, rfSlides(0.1), 3.0);
  const Swings s_off = trot(off(p), rfSlides(0.1), 3.0);
  ASSERT_GE(s.apex[kRF].size(), 3u);
  EXPECT_EQ(s.apex[kRF][0], p.trot.step_height);
  EXPECT_NEAR(s.apex[kRF][1], 0.12 + p.step_up_clearance, 0.005);  // the slide read as a riser
  EXPECT_TRUE(risesFirst(s.advance[kRF][1]));
  EXPECT_FALSE(risesFirst(s_off.advance[kRF][1]));
  EXPECT_LT(s.apex[kRF][2], s.apex[kRF][1]);  // the next one is not (nothing new read)
  EXPECT_FALSE(risesFirst(s.advance[kRF][2]));
  for (int i : {kLF, kLH, kRH}) expectSameSwings(s, s_off, i);
}

TEST(StepUp, AcrossAFrontFootsSlideAdaptsTheOtherFrontLegsNextSwing) {
  ControllerParams p = stepUpOn();
  p.step_up_across = true;
  const Swings s = trot(p, rfSlides(0.1), 3.0);
  const Swings s_off = trot(off(p), rfSlides(0.1), 3.0);
  // LF lifts off after RF's slide and before RF's next lift-off: adapted to the slide's full
  // 0.12 m; RF's own next swing as without step_up_across; the hind legs not.
  ASSERT_GE(s.apex[kLF].size(), 3u);
  int lf_adapted = 0;
  for (std::size_t k = 0; k < s.apex[kLF].size(); ++k)
    if (risesFirst(s.advance[kLF][k])) {
      ++lf_adapted;
      EXPECT_NEAR(s.apex[kLF][k], 0.12 + p.step_up_clearance, 0.005) << k;
      EXPECT_FALSE(risesFirst(s_off.advance[kLF][k])) << k;
    }
  EXPECT_EQ(lf_adapted, 1);
  EXPECT_NEAR(s.apex[kRF][1], 0.12 + p.step_up_clearance, 0.005);
  for (int i : {kLH, kRH}) expectSameSwings(s, s_off, i);
}

TEST(StepUp, AFootSinkingStraightDownOrTheBaseMovingAdaptsNothing) {
  const ControllerParams p = stepUpOn();
  // Straight down: a touch-down in the air (eq. 18 misread), the foot then falls to the ground.
  const Swings s = trot(p, rfSlides(0.0), 3.0);
  const Swings s_off = trot(off(p), rfSlides(0.0), 3.0);
  for (int i = 0; i < kNFeet; ++i) expectSameSwings(s, s_off, i);
  // The base rises 0.15 m and sinks again under all four feet (every foot moves alike in H).
  const Script base_moves = [](double t, const WpgOutput&, std::array<Vec3, kNFeet>& d) {
    const double z = -0.15 * std::sin(3.14159265358979 * t / 3.0);
    for (auto& di : d) di.z() = Scalar(z);
  };
  const Swings sb = trot(p, base_moves, 3.0);
  const Swings sb_off = trot(off(p), base_moves, 3.0);
  for (int i = 0; i < kNFeet; ++i) {
    expectSameSwings(sb, sb_off, i);
    for (std::size_t k = 0; k < sb.apex[i].size(); ++k)
      EXPECT_EQ(sb.apex[i][k], p.trot.step_height) << i << " " << k;
  }
}

/// The riser re-plan (params.hpp step_up_replan_reach): LF climbs 10 cm (lfStepsUp), so LH's
/// next swings are adapted; during the first of them LH's measured foot rises `hang` m and
/// stays there (0.05: its shank on the riser's edge, the foot in the air). Counts LH's
/// re-plans (back to SwingUp from a descent, with no stance between) and records the x of its
/// reference on the last tick of the first re-planned swing [m] (at the touch-down the reference
/// restarts at the measured foot). LH's contact comes at the end of each swing, at its foothold.
struct Replans {
  int count = 0;
  double x_touchdown = 0;
  double x_next = 0;  ///< the same for LH's next swing (its foothold as planned again) [m]
};

/// LF climbs 10 cm during its first swing (lfStepsUp); with `rf_too`, RF as well during its own
/// first swing (a riser across the path: both hind legs are then adapted).
Script frontsStepUp(bool rf_too) {
  return [lf = lfStepsUp(), rf_too, phase = 0](double t, const WpgOutput& out,
                                               std::array<Vec3, kNFeet>& d) mutable {
    lf(t, out, d);
    if (!rf_too) return;
    const bool swinging = out.state[kRF] != LegState::kStance;
    if (phase == 0 && swinging) phase = 1;
    if (phase == 1 && !swinging) phase = 2;
    if (phase == 1) d[kRF].z() = std::fmin(0.1, d[kRF].z() + 0.002);
  };
}

/// `replanned_at` >= 0: the re-planned swing of a hang rises to this height instead [m] (0.1:
/// it lands on the step).
Replans lhHangs(const ControllerParams& p, double hang, bool every_adapted_swing = false,
                bool rf_climbs = false, double replanned_at = -1) {
  test::NominalWpg rig;
  if (!test::makeNominalWpg("hyq", p, rig)) return {};
  BaseState& base = rig.base;
  const std::array<Vec3, kNFeet> nominal = base.H_p_foot;
  WpgInput wi = trotInput(p);
  WpgOutput out;
  std::array<Vec3, kNFeet> d;
  d.fill(Vec3::Zero());
  Script lf = frontsStepUp(rf_climbs);
  Replans r;
  LegState prev = LegState::kStance;
  double x_prev = 0;
  int lh_phase = 0;          // 0 before its first adapted swing, 1 in it, 2 after
  int replans_in_swing = 0;  // re-plans of LH's current swing (since its last stance)
  for (int k = 0; k < 4000; ++k) {
    lf(k * wi.dt, out, d);
    const bool lh_swinging = out.state[kLH] != LegState::kStance;
    if (lh_phase == 0 && lh_swinging && out.swing_height[kLH] >= 0.1 + p.step_up_clearance - 1e-3)
      lh_phase = 1;
    if (lh_phase == 1 && !lh_swinging) lh_phase = 2;
    if (lh_phase == 1) {
      const bool replanned = out.state[kLH] != LegState::kStance && replans_in_swing > 0;
      const double z = replanned && replanned_at >= 0 ? replanned_at : hang;
      d[kLH].z() = std::fmin(Scalar(z), d[kLH].z() + Scalar(0.002));
    }
    // Every adapted swing: after each touch-down the foot falls back to the ground, and the
    // next adapted swing hangs again.
    if (every_adapted_swing && lh_phase == 2) {
      d[kLH].z() = 0;
      if (lh_swinging && out.swing_height[kLH] >= 0.1 + p.step_up_clearance - 1e-3) lh_phase = 1;
    }
    for (int i = 0; i < kNFeet; ++i) {
      base.H_p_foot[i] = nominal[i] + d[i];
      wi.contact[i] = out.state[i] == LegState::kSwingDown || out.state[i] == LegState::kReaching;
    }
    // LH touches down at the end of its swing (kReaching), where its reference is the foothold.
    wi.contact[kLH] = out.state[kLH] == LegState::kReaching;
    rig.wpg.update(wi, base, rig.kin, p.q_nominal, out);
    const LegState now = out.state[kLH];
    if ((prev == LegState::kSwingDown || prev == LegState::kReaching) &&
        now == LegState::kSwingUp) {
      ++r.count;
      ++replans_in_swing;
    }
    if (now == LegState::kStance) replans_in_swing = 0;
    if (prev != LegState::kStance && now == LegState::kStance && r.count == 1) {
      if (r.x_touchdown == 0)
        r.x_touchdown = x_prev;
      else if (r.x_next == 0)
        r.x_next = x_prev;
    }
    prev = now;
    x_prev = out.W_p_foot_des[kLH].x();
  }
  return r;
}

TEST(StepUp, AnAdaptedSwingStoppedHalfWayUpIsReplannedOnceFurtherForward) {
  ControllerParams p = stepUpOn();
  p.step_up_replan_reach = 0.08;
  const Replans on = lhHangs(p, 0.05);
  EXPECT_EQ(on.count, 1);  // once: the re-planned swing's own touch-down is not re-planned
  // The same with the smallest reach: the re-planned foothold is `reach` further forward.
  ControllerParams tiny = p;
  tiny.step_up_replan_reach = 0.001;
  const Replans ref = lhHangs(tiny, 0.05);
  ASSERT_EQ(ref.count, 1);
  EXPECT_NEAR(on.x_touchdown - ref.x_touchdown, 0.08 - 0.001, 0.005);
  // The reach is that swing's only: LH's next foothold is planned as without it.
  ASSERT_NE(on.x_next, 0);
  EXPECT_NEAR(on.x_next, ref.x_next, 0.005);
  // Off, or a touch-down on the low ground (0 m) or on the step (0.1 m): no re-plan.
  p.step_up_replan_reach = 0;
  EXPECT_EQ(lhHangs(p, 0.05).count, 0);
  p.step_up_replan_reach = 0.08;
  EXPECT_EQ(lhHangs(p, 0.0).count, 0);
  EXPECT_EQ(lhHangs(p, 0.1).count, 0);
  // The band: a quarter to three quarters of the read height (LF's 0.1 m).
  EXPECT_EQ(lhHangs(p, 0.02).count, 0);
  EXPECT_EQ(lhHangs(p, 0.03).count, 1);
  EXPECT_EQ(lhHangs(p, 0.07).count, 1);
  EXPECT_EQ(lhHangs(p, 0.08).count, 0);
  // One re-plan per riser read: LF's one climb, so LH's later adapted swings hanging again are
  // not re-planned.
  EXPECT_EQ(lhHangs(p, 0.05, true).count, 1);
  EXPECT_EQ(lhHangs(p, 0.05, true, true).count, 1);  // RF climbing too: the same, retry off
}

TEST(StepUp, TheRetryReplansAgainOnlyWhenBothFrontFeetClimbed) {
  ControllerParams p = stepUpOn();
  p.step_up_replan_reach = 0.08;
  p.step_up_replan_retry = true;
  // LH hangs in every adapted swing, both front feet up (RH adapted too): the re-planned
  // swing stopped in the band again arms the next adapted swing's re-plan, and so on while
  // LH's adapted swings last (step_up_swings = 6, a swing and its re-plan counting as one):
  // 3 re-plans in the rig's 4 s (1 without the retry, the test above).
  EXPECT_EQ(lhHangs(p, 0.05, true, true).count, 3);
  // LF alone climbed (one high spot, RH not adapted): once, as without the retry.
  EXPECT_EQ(lhHangs(p, 0.05, true, false).count, 1);
  // The re-planned swing lands on the step (0.1 m, out of the band): no retry, though LH's
  // later adapted swings hang again.
  EXPECT_EQ(lhHangs(p, 0.05, true, true, 0.1).count, 1);
  // A first adapted swing on the step (0.1 m): nothing to re-plan, nor to retry; one hang
  // only, the later adapted swings on the ground: one re-plan.
  EXPECT_EQ(lhHangs(p, 0.1, true, true).count, 0);
  EXPECT_EQ(lhHangs(p, 0.05, false, true).count, 1);
}

}  // namespace
}  // namespace wbc
