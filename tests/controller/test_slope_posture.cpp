// Slope posture (issue 8 round 6; §7 "the posture may need to be tuned per terrain";
// params.hpp slope_*): past slope_spread_start of estimated terrain pitch, an uphill stance
// spread of the virtual footholds, a trunk pitch reference moved towards level, and the
// rough-terrain timing share. Runs the walking pattern generator on robots/hyq/params.yaml
// with a given terrain normal (no simulator).
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "app/params_yaml.hpp"
#include "estimation/estimation.hpp"
#include "gait/rough_terrain.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "registry.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

using test::hyqParams;

/// Unit normal in H of a terrain rising by `pitch` [rad] along x of H (uphill for > 0).
Vec3 normalOfPitch(double pitch) { return Vec3(-std::sin(pitch), 0, std::cos(pitch)); }

struct TrotResult {
  WpgOutput out;
  /// Each leg's swing reference (W) on its first swing tick and 0.12 T_sw later.
  std::array<Vec3, kNFeet> p_liftoff{}, p_early{};
  std::array<int, kNFeet> swing_ticks{};
  /// The swing reference of each leg on the tick its first swing ended (T_sw: the planned
  /// foothold, eq. 19-27), in W relative to the base.
  std::array<Vec3, kNFeet> W_p_touchdown{};
  std::array<bool, kNFeet> seen{};
};

/// HyQ at q_nominal, level, trotting in place (v_d = 0) on a plane of normal `H_n` through
/// the measured feet; a
/// swing foot reports contact only once its swing time is over (kReaching), so each swing
/// runs its whole eq. 26 profile to the planned foothold.
TrotResult trotOn(const ControllerParams& p, const Vec3& H_n, double seconds) {
  test::NominalWpg rig;
  if (!test::makeNominalWpg("hyq", p, rig)) return {};
  WalkingPatternGenerator& wpg = rig.wpg;
  const ModelKinematics& kin = rig.kin;
  BaseState& base = rig.base;
  // The measured feet on that plane (the roughness is their height off it: 0 here).
  for (int i = 0; i < kNFeet; ++i) base.H_p_foot[i].z() -= base.H_p_foot[i].x() * H_n.x() / H_n.z();
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = Gait::kTrot;
  wi.height_des = p.nominal_height;
  wi.H_n_terrain = H_n;
  TrotResult r;
  std::array<LegState, kNFeet> prev{};
  for (int k = 0; k < static_cast<int>(seconds / wi.dt); ++k) {
    for (int i = 0; i < kNFeet; ++i)
      wi.contact[i] = r.out.state[i] == LegState::kStance || r.out.state[i] == LegState::kReaching;
    wpg.update(wi, base, kin, p.q_nominal, r.out);
    const int early_ticks = static_cast<int>(0.12 / r.out.trot_frequency / wi.dt);
    for (int i = 0; i < kNFeet; ++i) {
      if (!r.seen[i] && r.out.state[i] == LegState::kSwingUp) {
        if (r.swing_ticks[i] == 0) r.p_liftoff[i] = r.out.W_p_foot_des[i];
        if (r.swing_ticks[i] == early_ticks) r.p_early[i] = r.out.W_p_foot_des[i];
        ++r.swing_ticks[i];
      }
      if (!r.seen[i] && prev[i] == LegState::kSwingDown && r.out.state[i] == LegState::kReaching) {
        r.W_p_touchdown[i] = r.out.W_p_foot_des[i];
        r.seen[i] = true;
      }
      prev[i] = r.out.state[i];
    }
  }
  return r;
}

TEST(SlopePosture, HyqHasItOnPastTheStart) {
  const ControllerParams p = hyqParams();
  EXPECT_GT(p.slope_stance_spread, 0);
  EXPECT_GT(p.slope_pitch_relief, 0);
  EXPECT_GT(p.slope_timing_pitch_high, p.slope_timing_pitch_low);
  // 10 deg slopes (0.175 rad) stay below the start: their posture is the one before.
  EXPECT_GT(p.slope_spread_start, 0.18);
  EXPECT_GE(p.slope_timing_pitch_low, p.slope_spread_start);
}

TEST(SlopePosture, TrunkPitchMovesTowardsLevelByTheExcessOnly) {
  constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-6 : 1e-12;
  // 20 deg up (pitch < 0: nose up in this project's convention) and down.
  EXPECT_NEAR(slopeTrunkPitch(-0.35, 1.0, 0.23, 0.2), -0.35 + 0.23 * 0.15, kTol);
  EXPECT_NEAR(slopeTrunkPitch(0.35, 1.0, 0.23, 0.2), 0.35 - 0.23 * 0.15, kTol);
  EXPECT_NEAR(slopeTrunkPitch(0.35, 0.5, 0.23, 0.2), 0.175 - 0.23 * 0.15, kTol);
  // Below the start, and with relief 0, exactly trunk_alignment x pitch (§4.6).
  EXPECT_EQ(slopeTrunkPitch(Scalar(-0.15), 1, Scalar(0.23), Scalar(0.2)), Scalar(-0.15));
  EXPECT_EQ(slopeTrunkPitch(Scalar(0.35), Scalar(0.8), 0, Scalar(0.2)), Scalar(0.8) * Scalar(0.35));
  EXPECT_NEAR(terrainPitchAlongX(normalOfPitch(0.35)), 0.35, kTol);
  EXPECT_NEAR(terrainPitchAlongX(normalOfPitch(-0.35)), 0.35, kTol);
  EXPECT_NEAR(terrainPitchAlongX(Vec3(0, std::sin(0.3), std::cos(0.3))), 0.0, kTol);  // roll
}

TEST(SlopePosture, SteepSlopeTakesTheRoughTiming) {
  const ControllerParams p = hyqParams();
  ASSERT_GT(p.rough_trot_frequency, p.trot.swing_frequency);
  // Flat footholds (roughness 0) on a 20 deg plane: the rough timing anyway.
  EXPECT_DOUBLE_EQ(trotOn(p, normalOfPitch(0.35), 2.0).out.trot_frequency, p.rough_trot_frequency);
  EXPECT_DOUBLE_EQ(trotOn(p, normalOfPitch(-0.35), 2.0).out.trot_frequency, p.rough_trot_frequency);
  // 10 deg: the paper's 2 Hz.
  EXPECT_DOUBLE_EQ(trotOn(p, normalOfPitch(0.175), 2.0).out.trot_frequency, p.trot.swing_frequency);
  // Inside the band: in between.
  const double mid = 0.5 * (p.slope_timing_pitch_low + p.slope_timing_pitch_high);
  const double f_mid = trotOn(p, normalOfPitch(mid), 2.0).out.trot_frequency;
  EXPECT_GT(f_mid, p.trot.swing_frequency + 0.1);
  EXPECT_LT(f_mid, p.rough_trot_frequency - 0.1);
  // Off (high <= low).
  ControllerParams off = p;
  off.slope_timing_pitch_high = off.slope_timing_pitch_low;
  EXPECT_DOUBLE_EQ(trotOn(off, normalOfPitch(0.35), 2.0).out.trot_frequency,
                   p.trot.swing_frequency);
}

TEST(SlopePosture, UphillSpreadMovesFrontFootholdsForwardAndHindOnesBack) {
  ControllerParams p = hyqParams();
  p.slope_timing_pitch_high = p.slope_timing_pitch_low;  // the same timing in both runs
  ControllerParams off = p;
  off.slope_stance_spread = 0;
  const double pitch = 0.35;
  const TrotResult on_up = trotOn(p, normalOfPitch(pitch), 2.0);
  const TrotResult off_up = trotOn(off, normalOfPitch(pitch), 2.0);
  const double spread = p.slope_stance_spread * (pitch - p.slope_spread_start);
  ASSERT_GT(spread, 0.05);
  for (int i = 0; i < kNFeet; ++i) {
    ASSERT_TRUE(on_up.seen[i] && off_up.seen[i]) << i;
    const Vec3 d = on_up.W_p_touchdown[i] - off_up.W_p_touchdown[i];
    const double sign = i < 2 ? 1.0 : -1.0;  // LF RF forward, LH RH backward
    // Along the 20 deg plane (the swing frame of eq. 27): x in H is the spread to within
    // cos(20 deg), y unchanged.
    EXPECT_GT(sign * d.x(), 0.9 * spread) << i;
    EXPECT_LT(sign * d.x(), 1.001 * spread) << i;
    EXPECT_NEAR(d.y(), 0.0, 1e-3) << i;
  }
  // Downhill the footholds are the ones without it.
  const TrotResult on_down = trotOn(p, normalOfPitch(-pitch), 2.0);
  const TrotResult off_down = trotOn(off, normalOfPitch(-pitch), 2.0);
  for (int i = 0; i < kNFeet; ++i)
    EXPECT_TRUE(on_down.W_p_touchdown[i].isApprox(off_down.W_p_touchdown[i])) << i;
  // 10 deg up (below the start): the same footholds too.
  EXPECT_TRUE(trotOn(p, normalOfPitch(0.175), 2.0)
                  .W_p_touchdown[0]
                  .isApprox(trotOn(off, normalOfPitch(0.175), 2.0).W_p_touchdown[0]));
}

TEST(SlopeLean, EveryFootholdMovesDownhillByTheExcess) {
  // slope.lean (paper footnote 9; on in robots/anymal/params.yaml, off in HyQ's): all four
  // virtual footholds move downhill along x of H, uphill and downhill alike, so the trunk
  // leans into the slope; nothing changes below lean_start.
  EXPECT_EQ(hyqParams().slope_lean, 0);
  const ControllerParams anymal = test::robotParams("anymal");
  EXPECT_GT(anymal.slope_lean, 0);
  EXPECT_LT(anymal.slope_lean_start, 0.175);  // 10 deg slopes get some of it
  ControllerParams p = hyqParams();
  p.slope_timing_pitch_high = p.slope_timing_pitch_low;  // the same timing in all runs
  p.slope_stance_spread = 0;
  ControllerParams on = p;
  on.slope_lean = 0.2;
  on.slope_lean_start = 0.1;
  for (const double pitch : {0.35, -0.35}) {  // 20 deg up, 20 deg down
    const TrotResult r_on = trotOn(on, normalOfPitch(pitch), 2.0);
    const TrotResult r_off = trotOn(p, normalOfPitch(pitch), 2.0);
    const double lean = 0.2 * (0.35 - 0.1);
    const double downhill = pitch > 0 ? -1.0 : 1.0;  // along x of H
    for (int i = 0; i < kNFeet; ++i) {
      ASSERT_TRUE(r_on.seen[i] && r_off.seen[i]) << i;
      const Vec3 d = r_on.W_p_touchdown[i] - r_off.W_p_touchdown[i];
      // Along the 20 deg plane (the swing frame of eq. 27): within cos(20 deg) in x of H.
      EXPECT_GT(downhill * d.x(), 0.9 * lean) << pitch << " " << i;
      EXPECT_LT(downhill * d.x(), 1.001 * lean) << pitch << " " << i;
      EXPECT_NEAR(d.y(), 0.0, 1e-3) << pitch << " " << i;
    }
  }
  // 3 deg (below the start): the same footholds.
  const TrotResult r_on = trotOn(on, normalOfPitch(0.05), 2.0);
  const TrotResult r_off = trotOn(p, normalOfPitch(0.05), 2.0);
  for (int i = 0; i < kNFeet; ++i)
    EXPECT_TRUE(r_on.W_p_touchdown[i].isApprox(r_off.W_p_touchdown[i])) << i;
}

TEST(RoughSwingRise, HindTrotSwingsRiseBeforeTheyAdvanceOnRoughGround) {
  // gait.rough_swing_rise (off in robots/hyq/params.yaml; tests/suite/README.md "Slope posture":
  // HyQ's 10 cm step, a hind foot against the riser face): with the rough share at 1 (here from the
  // slope timing on 20 deg up) a hind swing's x stays at its lift-off for rise x T_sw, while a
  // front swing advances from its start (eq. 26).
  ControllerParams p = hyqParams();
  EXPECT_EQ(p.rough_swing_rise, 0);
  ControllerParams on = p;
  on.rough_swing_rise = 0.15;
  const TrotResult r_on = trotOn(on, normalOfPitch(0.35), 2.0);
  const TrotResult r_off = trotOn(p, normalOfPitch(0.35), 2.0);
  // The advance is along the plane (x of the swing frame, eq. 27); z rises along its normal.
  const Vec3 tangent(std::cos(0.35), 0, std::sin(0.35));
  for (int i = 0; i < kNFeet; ++i) {
    ASSERT_GT(r_on.swing_ticks[i], 50) << i;
    const double adv_on = tangent.dot(r_on.p_early[i] - r_on.p_liftoff[i]);
    const double adv_off = tangent.dot(r_off.p_early[i] - r_off.p_liftoff[i]);
    const double sign = i < 2 ? 1.0 : -1.0;  // the spread moves hind footholds backward
    EXPECT_GT(sign * adv_off, 1e-3) << i;    // eq. 26 advances from the start
    if (i < 2)
      EXPECT_NEAR(adv_on, adv_off, 1e-9) << i;  // front swings unchanged
    else
      EXPECT_NEAR(adv_on, 0.0, 1e-6) << i;  // hind: not yet advancing at 0.12 T_sw
  }
}

}  // namespace
}  // namespace wbc
