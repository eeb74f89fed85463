// Swing collision reflex, the rough-ground trot and crawl apexes and the swing lead (issue 8;
// params.hpp swing_reflex_*, rough_step_height, rough_crawl_step_height, swing_lead): the
// swing profile with a delayed or an early-ending advance (gait/swing.hpp), the reflex's
// detection gates and its re-planned swing in the walking pattern generator. HyQ's generated
// model and robots/hyq/params.yaml; no simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <type_traits>

#include "app/params_yaml.hpp"
#include "estimation/estimation.hpp"
#include "gait/swing.hpp"
#include "gait/walking_pattern_generator.hpp"
#include "registry.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

constexpr double kPi = 3.14159265358979323846;
// eq. 26 / 29 evaluated in the firmware Scalar against double: float rounds to ~1e-7
// relative (2e-8 on the 0.8 m/s velocities), double agrees to the last bits.
constexpr double kPosTol = std::is_same_v<Scalar, float> ? 1e-6 : 1e-12;
constexpr double kVelTol = std::is_same_v<Scalar, float> ? 1e-6 : 1e-10;
constexpr double kFdTol = std::is_same_v<Scalar, float> ? 5e-4 : 1e-4;  // central difference

/// Step of the central differences below [s]: float takes a wider one against cancellation
/// (1e-7 x 0.2 m / 2e) and the looser kFdTol.
Scalar differenceStep(Scalar T_sw) { return T_sw * (std::is_same_v<Scalar, float> ? 1e-3 : 1e-5); }

/// swingPoint's x rate at `t` by a central difference of its x over +-e [m/s].
double xRateByDifference(Scalar L, Scalar h, Scalar f, Scalar t, Scalar e, Scalar rise,
                         Scalar lead) {
  Vec3 pa, pb, va, vb;
  swingPoint(L, h, f, t - e, 0.1, pa, va, rise, lead);
  swingPoint(L, h, f, t + e, 0.1, pb, vb, rise, lead);
  return (pb.x() - pa.x()) / (2 * e);
}

TEST(SwingPoint, RiseZeroIsEq26) {
  const Scalar L = 0.2, h = 0.1, f = 2.5;
  for (int k = 0; k <= 40; ++k) {
    const Scalar t = Scalar(k) / 40 / f;
    Vec3 p, v;
    swingPoint(L, h, f, t, 0.1, p, v);
    const double a = kPi * f * t;
    EXPECT_NEAR(p.x(), L / 2 * (1 - std::cos(a)), kPosTol);
    EXPECT_NEAR(p.z(), h * std::sin(a), kPosTol);
    EXPECT_NEAR(v.x(), kPi * f * L / 2 * std::sin(a), kVelTol);
    EXPECT_NEAR(v.z(), kPi * f * h * std::cos(a), kVelTol);
  }
}

TEST(SwingPoint, RiseHoldsTheAdvanceThenReachesTheFootholdWithConsistentVelocity) {
  const Scalar L = 0.2, h = 0.15, f = 3.0, rise = 0.3, T = 1 / f;
  Vec3 p, v, p0, v0;
  double x_prev = -1;
  for (int k = 0; k <= 300; ++k) {
    const Scalar t = T * Scalar(k) / 300;
    swingPoint(L, h, f, t, 0.1, p, v, rise);
    swingPoint(L, h, f, t, 0.1, p0, v0);  // eq. 26
    EXPECT_NEAR(p.z(), p0.z(), kPosTol);  // height profile unchanged
    if (t <= rise * T) {
      EXPECT_EQ(p.x(), 0.0);  // no advance while rising
      EXPECT_EQ(v.x(), 0.0);
    }
    EXPECT_GE(p.x(), x_prev - kPosTol);  // monotone advance
    x_prev = p.x();
    // velocity = derivative of the position (central difference; not across the start of
    // the advance, where x'' jumps from 0)
    const Scalar e = differenceStep(T);
    if (k > 0 && k < 300 && std::fabs(t - rise * T) > 2 * e) {
      EXPECT_NEAR(v.x(), xRateByDifference(L, h, f, t, e, rise, 0), kFdTol);
    }
  }
  swingPoint(L, h, f, T, 0.1, p, v, rise);
  EXPECT_NEAR(p.x(), L, kPosTol);  // same foothold at T_sw
  EXPECT_NEAR(v.x(), 0.0, kVelTol);
}

TEST(SwingPoint, LeadEndsTheAdvanceEarlyAndDescendsAlongZOnly) {
  const Scalar L = 0.25, h = 0.1, f = 2.5, lead = 0.2, T = 1 / f;
  Vec3 p, v, p0, v0;
  double x_prev = -1;
  for (int k = 0; k <= 300; ++k) {
    const Scalar t = T * Scalar(k) / 300;
    swingPoint(L, h, f, t, 0.1, p, v, 0, lead);
    swingPoint(L, h, f, t, 0.1, p0, v0);  // eq. 26
    EXPECT_NEAR(p.z(), p0.z(), kPosTol);  // height profile unchanged
    EXPECT_NEAR(v.z(), v0.z(), kVelTol);
    EXPECT_GE(p.x(), x_prev - kPosTol);  // monotone advance
    x_prev = p.x();
    if (t >= (1 - lead) * T) {
      EXPECT_EQ(p.x(), L);  // at the foothold: the rest is a descent along z
      EXPECT_EQ(v.x(), 0.0);
    } else {
      // x is eq. 26's profile compressed to [0, 1 - lead] T_sw: ahead of eq. 26 everywhere
      const double a = kPi * f * t / (1 - lead);
      EXPECT_NEAR(p.x(), L / 2 * (1 - std::cos(a)), kPosTol);
      EXPECT_NEAR(v.x(), kPi * f / (1 - lead) * L / 2 * std::sin(a), kVelTol);
      if (k > 0) {
        EXPECT_GT(p.x(), p0.x());
      }
    }
    // velocity = derivative of the position (central difference). Not across the end of the
    // advance, where x'' jumps from -12 m/s^2 to 0 and the difference is off by x'' e / 4
    // (1.2e-3 m/s at float's step); x' is 0 on both sides there (the EXPECT_EQ above and the
    // profile's sin(pi) before it).
    const Scalar e = differenceStep(T);
    if (k > 0 && k < 300 && std::fabs(t - (1 - lead) * T) > 2 * e) {
      EXPECT_NEAR(v.x(), xRateByDifference(L, h, f, t, e, 0, lead), kFdTol) << t;
    }
  }
  // A touch-down at 0.8 T_sw (a patch 0.59 h above lift-off) lands at the foothold with the
  // lead, 0.90 of the step without it.
  swingPoint(L, h, f, Scalar(0.8) * T, 0.1, p, v, 0, lead);
  swingPoint(L, h, f, Scalar(0.8) * T, 0.1, p0, v0);
  EXPECT_NEAR(p.x(), L, kPosTol);
  EXPECT_NEAR(p0.x() / L, 0.5 * (1 - std::cos(0.8 * kPi)), kPosTol);
  // Reaching past T_sw is unchanged.
  swingPoint(L, h, f, Scalar(1.1) * T, 0.1, p, v, 0, lead);
  swingPoint(L, h, f, Scalar(1.1) * T, 0.1, p0, v0);
  EXPECT_EQ(p, p0);
  EXPECT_EQ(v, v0);
}

TEST(SwingPoint, LeadGivesWayToRiseAndKeepsATenthOfTheSwingToAdvance) {
  const Scalar L = 0.2, h = 0.1, f = 2.0, T = 1 / f;
  Vec3 p, v;
  // rise 0.6 + lead 0.5 leaves no span: the advance takes [0.6, 0.7] T_sw.
  swingPoint(L, h, f, Scalar(0.6) * T, 0.1, p, v, Scalar(0.6), Scalar(0.5));
  EXPECT_EQ(p.x(), 0.0);
  swingPoint(L, h, f, Scalar(0.65) * T, 0.1, p, v, Scalar(0.6), Scalar(0.5));
  EXPECT_NEAR(p.x(), L / 2, kPosTol);
  // (the phase w t_x runs 10x faster here, 63 rad/s: float's 3e-8 s rounding of t at 0.33 s
  // makes 2e-6 rad, 2e-7 m and 6e-6 m/s)
  constexpr double kFastTol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-9;
  EXPECT_NEAR(v.x(), kPi * f / 0.1 * L / 2, kFastTol);
  swingPoint(L, h, f, Scalar(0.71) * T, 0.1, p, v, Scalar(0.6), Scalar(0.5));
  EXPECT_EQ(p.x(), L);
  // rise 0.95 (past 0.9): the span is what is left, 0.05 T_sw, and the foothold is met at T_sw.
  swingPoint(L, h, f, T, 0.1, p, v, Scalar(0.95), Scalar(0.3));
  EXPECT_NEAR(p.x(), L, kPosTol);
  swingPoint(L, h, f, Scalar(0.975) * T, 0.1, p, v, Scalar(0.95), Scalar(0.3));
  EXPECT_NEAR(p.x(), L / 2, kFastTol);
}

using test::hyqParams;

/// HyQ at q_nominal trotting at 0.25 m/s command and measured velocity (the feet do not move:
/// measured feet fixed); swing feet report contact as soon as detection is on. `force(t)`
/// gives eq. 18's force on LF in W during its first swing (t since its lift-off).
struct Rig {
  const RobotModel* model = findRobotModel("hyq");
  WalkingPatternGenerator wpg;
  ModelKinematics kin;
  BaseState base;
  WpgInput wi;
  WpgOutput out;
  ControllerParams p;
  explicit Rig(const ControllerParams& params) : p(params) {
    wpg.configure(*model, p);
    wpg.reset(p.q_nominal);
    ModelInput in;
    in.q = p.q_nominal;
    model->kinematics(in, kin);
    updateBaseState(Quat::Identity(), Vec3::Zero(), kin, {true, true, true, true}, base);
    wi.dt = 0.001;
    wi.gait = Gait::kTrot;
    wi.H_v_des = Vec2(0.25, 0);
    wi.H_v_kin = wi.H_v_des;  // the base moves as commanded (the feet here do not)
    wi.height_des = p.nominal_height;
  }
  /// Runs until LF's first swing ends (touch-down) or `max_s`; returns LF's highest foot
  /// reference z (W, relative to the base) over that swing and its lowest x after `t_hit`.
  template <class F>
  void firstLfSwing(F force, double max_s, double& z_max, int& reflexes, double& x_min_after,
                    double t_hit) {
    z_max = -1e9;
    x_min_after = 1e9;
    reflexes = 0;
    bool swinging = false;
    double t0 = 0;
    for (int k = 0; k < static_cast<int>(max_s / wi.dt); ++k) {
      const double t = k * wi.dt;
      for (int i = 0; i < kNFeet; ++i) {
        wi.contact[i] = out.state[i] == LegState::kSwingDown || out.state[i] == LegState::kReaching;
        wi.W_F_foot[i] = Vec3::Zero();
      }
      if (swinging) wi.W_F_foot[0] = force(t - t0);
      wpg.update(wi, base, kin, p.q_nominal, out);
      if (!swinging && out.state[0] == LegState::kSwingUp) {
        swinging = true;
        t0 = t;
      }
      if (swinging) {
        z_max = std::fmax(z_max, out.W_p_foot_des[0].z());
        if (t - t0 > t_hit) x_min_after = std::fmin(x_min_after, out.W_p_foot_des[0].x());
        reflexes = out.reflexes[0];
        if (out.state[0] == LegState::kStance) return;
      }
    }
  }
};

ControllerParams reflexOn() {
  ControllerParams p = hyqParams();
  p.swing_reflex_force = 35;
  p.swing_reflex_ratio = 0.7;
  return p;
}

TEST(SwingReflex, NominalForcesDoNotFireIt) {
  const ControllerParams p = reflexOn();
  double z, x;
  int n;
  // No force; the lift-off transient (60 N backwards in the first 0.1 T_sw); a touch-down
  // on flat ground (34 N back with 64 N normal, the largest measured on the flat trot);
  // a foot pushed forward.
  const Scalar T = 1 / p.trot.swing_frequency;
  const auto none = [](double) { return Vec3::Zero(); };
  const auto liftoff = [&](double t) { return t < 0.09 * T ? Vec3(-60, 0, 0) : Vec3::Zero(); };
  const auto touchdown = [&](double t) { return t > 0.9 * T ? Vec3(-40, 0, 64) : Vec3::Zero(); };
  const auto forward = [](double) { return Vec3(200, 0, 0); };
  int k = 0;
  for (const auto& f :
       {std::function<Vec3(double)>(none), std::function<Vec3(double)>(liftoff),
        std::function<Vec3(double)>(touchdown), std::function<Vec3(double)>(forward)}) {
    Rig r(p);
    r.firstLfSwing(f, 3.0, z, n, x, 0);
    EXPECT_EQ(n, 0) << "case " << k;
    ++k;
  }
  // Off (force 0): even a riser-sized force does nothing.
  ControllerParams off = p;
  off.swing_reflex_force = 0;
  Rig r(off);
  r.firstLfSwing([](double) { return Vec3(-200, 0, 50); }, 3.0, z, n, x, 0);
  EXPECT_EQ(n, 0);
}

TEST(SwingReflex, ARiserReplansHigherFromBehindTheFootBoundedPerSwing) {
  const ControllerParams p = reflexOn();
  const Scalar T = 1 / p.trot.swing_frequency;
  double z_nom, x_nom, z, x;
  int n_nom, n;
  Rig nominal(p);
  nominal.firstLfSwing([](double) { return Vec3::Zero(); }, 3.0, z_nom, n_nom, x_nom, 0);
  // A riser pushing back 120 N (and up 60 N) from 0.4 T_sw on, for 20 ms.
  const double t_hit = 0.4 * T;
  Rig r(p);
  r.firstLfSwing(
      [&](double t) { return (t > t_hit && t < t_hit + 0.02) ? Vec3(-120, 0, 60) : Vec3::Zero(); },
      3.0, z, n, x, t_hit);
  EXPECT_EQ(n, 1);
  // The re-planned apex is swing_reflex_height above the nominal one (relative to the base;
  // the feet here do not move, so the apex is the lift-off height + step heights).
  EXPECT_NEAR(z, z_nom + p.swing_reflex_height, 0.01);
  // It starts behind the measured foot (back-off) before moving on.
  const Vec3 W_foot = r.base.W_R_B * r.kin.B_p_foot[0];
  EXPECT_LT(x, W_foot.x() - 0.5 * p.swing_reflex_backoff);
  // A riser that keeps pushing: at most swing_reflex_max reflexes in the swing.
  Rig r2(p);
  r2.firstLfSwing([&](double t) { return t > t_hit ? Vec3(-150, 0, 20) : Vec3::Zero(); }, 4.0, z, n,
                  x, t_hit);
  EXPECT_EQ(n, p.swing_reflex_max);
}

TEST(RoughStepHeight, FlatKeepsTheTrotApexRoughGroundRaisesIt) {
  ControllerParams p = hyqParams();
  ASSERT_GT(p.rough_step_height, p.trot.step_height);
  // LF-RH feet `dz` above RF-LH (as test_rough_gait): apex of LF's swings after 6 s.
  const auto apexAfter = [&](const ControllerParams& q, double dz) {
    Rig r(q);
    r.base.H_p_foot[0].z() += dz;
    r.base.H_p_foot[3].z() += dz;
    double z_max = -1e9;
    for (int k = 0; k < 6000; ++k) {
      for (int i = 0; i < kNFeet; ++i)
        r.wi.contact[i] =
            r.out.state[i] == LegState::kSwingDown || r.out.state[i] == LegState::kReaching;
      r.wpg.update(r.wi, r.base, r.kin, q.q_nominal, r.out);
      if (k > 4000) z_max = std::fmax(z_max, r.out.W_p_foot_des[0].z());
    }
    return z_max - (r.base.W_R_B * r.kin.B_p_foot[0]).z() - dz;  // apex above the LF foot
  };
  EXPECT_NEAR(apexAfter(p, 0.0), p.trot.step_height, 0.01);
  EXPECT_NEAR(apexAfter(p, 0.03), p.rough_step_height, 0.01);
  p.rough_step_height = 0;
  EXPECT_NEAR(apexAfter(p, 0.03), p.trot.step_height, 0.01);
}

TEST(SwingLead, TheSwingIsAtItsFootholdBeforeItsEndExceptOnSlopes) {
  // gait.swing_lead (off in robots/hyq/params.yaml): LF's swing reference is at its
  // foothold's x by (1 - lead) T_sw; with the key off eq. 26's profile is 5 % of the step short
  // of it at 0.85 T_sw. On a slope past slope.lead_pitch_high the key changes nothing. Contact
  // only past T_sw (kReaching), so each swing runs its whole profile.
  ControllerParams p = hyqParams();
  ASSERT_EQ(p.swing_lead, 0);
  ControllerParams on = p;
  on.swing_lead = 0.2;
  on.slope_lead_pitch_low = 0.12;
  on.slope_lead_pitch_high = 0.17;
  // LF's reference x (W, relative to the base) at lift-off, 0.85 T_sw and T_sw of its last
  // swing in 6 s, on a terrain plane of normal H_n (the feet level: only eq. 27's swing frame
  // and the slope fade see it).
  struct Swing {
    double x_liftoff = 0, x_085 = 0, x_end = 0;
  };
  const auto lastSwing = [](const ControllerParams& q, const Vec3& H_n) {
    Rig r(q);
    r.wi.H_n_terrain = H_n;
    Swing s, cur;
    int ticks = -1;
    for (int k = 0; k < 6000; ++k) {
      for (int i = 0; i < kNFeet; ++i)
        r.wi.contact[i] =
            r.out.state[i] == LegState::kStance || r.out.state[i] == LegState::kReaching;
      const LegState before = r.out.state[0];
      r.wpg.update(r.wi, r.base, r.kin, q.q_nominal, r.out);
      const double x = r.out.W_p_foot_des[0].x();
      if (before == LegState::kStance && r.out.state[0] == LegState::kSwingUp) {
        ticks = 0;
        cur.x_liftoff = x;
      }
      if (ticks < 0) continue;
      ++ticks;  // ticks since the lift-off tick, that one counted as 1
      const int T_ticks = static_cast<int>(std::lround(1 / (r.out.trot_frequency * r.wi.dt)));
      if (ticks == static_cast<int>(std::lround(0.85 * T_ticks))) cur.x_085 = x;
      if (r.out.state[0] == LegState::kReaching) {
        cur.x_end = x;
        s = cur;
        ticks = -1;
      }
    }
    return s;
  };
  const Vec3 flat(0, 0, 1);
  const Swing s_on = lastSwing(on, flat), s_off = lastSwing(p, flat);
  const double step = s_off.x_end - s_off.x_liftoff;
  ASSERT_GT(step, 0.05);
  EXPECT_NEAR(s_on.x_085, s_on.x_end, 1e-3 * step);   // at the foothold
  EXPECT_NEAR(s_on.x_end, s_off.x_end, 1e-3 * step);  // the same foothold
  // eq. 26: 0.5 (1 - cos(0.85 pi)) = 0.945 of the step; the tolerance is the tick at which
  // 0.85 T_sw is sampled (the count starts on the lift-off tick: 0.14 % of the step per tick
  // at 2 Hz) and the foothold re-planned every tick.
  EXPECT_NEAR((s_off.x_085 - s_off.x_liftoff) / step, 0.945, 0.004);
  // 20 deg up (0.35 rad, past lead_pitch_high): the key changes nothing; 0.145 rad (mid-fade):
  // half the lead, between the two.
  const Vec3 up(-std::sin(0.35), 0, std::cos(0.35));
  const Swing up_on = lastSwing(on, up), up_off = lastSwing(p, up);
  EXPECT_EQ(up_on.x_085, up_off.x_085);
  EXPECT_EQ(up_on.x_end, up_off.x_end);
  const Vec3 mid(-std::sin(0.145), 0, std::cos(0.145));
  const Swing mid_on = lastSwing(on, mid), mid_off = lastSwing(p, mid);
  EXPECT_GT(mid_on.x_085, mid_off.x_085 + 0.01 * step);
  EXPECT_LT(mid_on.x_085, mid_on.x_end - 0.005 * step);
}

TEST(RoughCrawlStepHeight, InterpolatedOverTheRoughnessBandAndIndependentOfTheTrotKey) {
  // The key's own values (HyQ used 0.1 -> 0.12 m until session 21; its committed crawl apex
  // 0.14 m now leaves the key at 0, off): the mechanism, not a committed setting.
  ControllerParams p = hyqParams();
  p.crawl.step_height = 0.1;
  p.rough_crawl_step_height = 0.12;
  p.crawl_speed_gain = 0;   // the unswayed rig reads HyQ's sway rate as a speed error
  p.rough_step_height = 0;  // the trot's key does not touch the crawl
  // Crawl at 0.15 m/s with the LF-RH feet `dz` above RF-LH: every touch-down then reads
  // |2 dz / 3| off the plane through the three feet down, the filtered roughness tends to
  // it (20 s: about 50 touch-downs). Apex of LF's swings over the last 5 s.
  const auto apexAfter = [&](const ControllerParams& q, double dz) {
    Rig r(q);
    r.wi.gait = Gait::kCrawl;
    r.wi.H_v_des = Vec2(0.15, 0);
    r.wi.H_v_kin = r.wi.H_v_des;
    r.base.H_p_foot[0].z() += dz;
    r.base.H_p_foot[3].z() += dz;
    double z_max = -1e9;
    for (int k = 0; k < 20000; ++k) {
      for (int i = 0; i < kNFeet; ++i)
        r.wi.contact[i] =
            r.out.state[i] == LegState::kSwingDown || r.out.state[i] == LegState::kReaching;
      r.wpg.update(r.wi, r.base, r.kin, q.q_nominal, r.out);
      if (k > 15000) z_max = std::fmax(z_max, r.out.W_p_foot_des[0].z());
    }
    return z_max - (r.base.W_R_B * r.kin.B_p_foot[0]).z() - dz;  // apex above the LF foot
  };
  const double h0 = p.crawl.step_height, h1 = p.rough_crawl_step_height;
  EXPECT_NEAR(apexAfter(p, 0.0), h0, 0.005);
  EXPECT_NEAR(apexAfter(p, 0.03), h1, 0.005);  // roughness 20 mm: past roughness_high
  // Mid-band: roughness (low + high) / 2, half way between the two apexes.
  const double dz_mid = 1.5 * (p.roughness_low + p.roughness_high) / 2;
  EXPECT_NEAR(apexAfter(p, dz_mid), (h0 + h1) / 2, 0.003);
  ControllerParams off = p;
  off.rough_crawl_step_height = 0;
  off.rough_step_height = 0.15;  // and the trot's key alone does not raise the crawl
  EXPECT_NEAR(apexAfter(off, 0.03), h0, 0.005);
}

}  // namespace
}  // namespace wbc
