#include "gait/walking_pattern_generator.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "gait/rough_terrain.hpp"
#include "gait/trot_support.hpp"

namespace wbc {

namespace {

/// Solves J qd = xd with a damped inverse near singularities (stretched leg).
Vec3 legInverse(const Mat3& J, const Vec3& xd) {
  constexpr Scalar kDamping2 = Scalar(1e-4);  // (0.01 m)^2: only matters near singular poses
  const Mat3 JJt = J * J.transpose() + kDamping2 * Mat3::Identity();
  return J.transpose() * JJt.inverse() * xd;
}

Scalar clamp(Scalar x, Scalar lo, Scalar hi) { return std::fmin(hi, std::fmax(lo, x)); }

/// Stance duration T_st of a gait with duty factor `duty` at swing frequency `f_sw` [Hz] [s].
Scalar stanceTime(Scalar duty, Scalar f_sw) { return duty / (f_sw * (1 - duty)); }

/// Touch-down ahead of x_f^0 per unit v_d of a trot's symmetric inverted-pendulum orbit over
/// a stance `T_st` [s]: tau tanh(T_st / (2 tau)) [s], tau = sqrt(h/g) given as `tau` [s].
Scalar trotNeutralTime(Scalar T_st, Scalar tau) { return tau * std::tanh(T_st / (2 * tau)); }

/// Vertical height gained by a displacement `H_d` above the terrain plane of unit normal `H_n`
/// (both in H) [m]: H_d.z() less the plane's own rise along H_d's xy (H_d.z() on flat ground).
Scalar heightOffPlane(const Vec3& H_d, const Vec3& H_n) {
  return H_n.dot(H_d) / std::fmax(H_n.z(), Scalar(1e-3));
}

}  // namespace

void WalkingPatternGenerator::configure(const RobotModel& model, const ControllerParams& params) {
  model_ = &model;
  params_ = &params;
  scheduler_.configure(params.trot, params.crawl, params.load_ramp_time);
  // Virtual footholds x_f^0: the nominal feet with the base level (Fig. 6), shifted so
  // that their centre lies under the robot's centre of mass at the nominal posture (a
  // constant of the model, not an estimate). Otherwise every diagonal support line of the
  // trot misses the CoM by the trunk's CoM offset and the robot tips about it each step.
  ModelInput in;
  in.q = params.q_nominal;
  ModelKinematics k;
  ModelDynamics d;
  model.dynamics(in, k, d);
  // With v = (W_v_B, W_omega_B, qd) the linear momentum is m (v - c x omega), so the
  // base block of M holds m [c]x: M(1,5) = m c_x, M(0,5) = -m c_y.
  const Scalar m = d.M(0, 0);
  const Vec2 B_c(d.M(1, 5) / m, -d.M(0, 5) / m);
  Vec2 centre = Vec2::Zero();
  for (int i = 0; i < kNFeet; ++i) centre += k.B_p_foot[i].head<2>() / Scalar(kNFeet);
  for (int i = 0; i < kNFeet; ++i) H_p_vf_[i] = k.B_p_foot[i].head<2>() + (B_c - centre);
  B_c_ = B_c;
  // The joint ranges the references stay inside (params.hpp knee_straight_margin).
  range_ = controlJointRange(model, params.q_nominal, params.knee_straight_margin);
  // Time constant of the linear inverted pendulum at the nominal height, sqrt(h / g) [s].
  tau_lip_ = std::sqrt(params.nominal_height / model.constants->gravity);
  // The crawl's lateral sway: its shape and touch-down offsets depend on the crawl's timing
  // only (the scheduler changes the trot's at run time, never the crawl's).
  crawl_sway_shape_ = crawlSwayShape(params.crawl);
  for (int i = 0; i < kNFeet; ++i) {
    const Scalar touchdown = params.crawl.liftoff_phase[i] + (1 - params.crawl.duty_factor) +
                             params.crawl_lateral_sway_lead;
    Scalar unused_rate = 0;
    crawlSway(crawl_sway_shape_, touchdown, params.crawl_lateral_sway, crawl_sway_touchdown_[i],
              unused_rate);
  }
}

void WalkingPatternGenerator::reset(const VecJ& q_measured) {
  scheduler_.reset();
  for (auto& l : legs_) l = Leg{};
  q_des_ = q_measured;
  switch_wait_ = 0;
  roughness_ = 0;
  rough_share_ = 0;
  ttl_prev_.fill(Scalar(-1));
  trot_hold_time_ = 0;
  v_scale_ = 1;
  dv_mean_.setZero();
  speed_boost_.setZero();
  p_prev_valid_ = false;
  scheduler_.setTrotTiming(params_->trot.swing_frequency, params_->trot.duty_factor);
}

void WalkingPatternGenerator::update(const WpgInput& in, const BaseState& base,
                                     const ModelKinematics& kin, const VecJ& q_measured,
                                     WpgOutput& out) {
  const ControllerParams& p = *params_;
  const RobotConstants& rc = *model_->constants;

  // ---- gait scheduler (§3.1) ----
  std::array<bool, kNFeet> in_stance{};
  for (int i = 0; i < kNFeet; ++i) in_stance[i] = legs_[i].state == LegState::kStance;
  // With the triangle sway (crawl_sway), a switch between two walking gaits waits one swing period
  // first, the sway released, so the first trot stance does not inherit the sway velocity.
  Gait request = in.gait;
  const Gait current = scheduler_.gait();
  if (request != current && request != Gait::kStand && current != Gait::kStand &&
      p.crawl_sway > 0) {
    switch_wait_ += in.dt;
    if (switch_wait_ < Scalar(1) / scheduler_.params(current).swing_frequency) request = current;
  } else {
    switch_wait_ = 0;
  }
  // Rough-terrain trot timing (issue 8, §7): a shorter stance on rough ground, where the
  // footholds are off and the diagonal's inverted pendulum amplifies the error over it,
  // or (rough_trot_duty > 0.5) a four-feet phase at each diagonal switch.
  Scalar rough_s = bandShare(roughness_, p.roughness_low, p.roughness_high);
  // Slope timing (params.hpp slope_timing_pitch_*): a steep estimated slope takes the rough
  // share too (the roughness decays on a uniform slope, the plane fits its footholds).
  const Scalar slope_pitch = terrainPitchAlongX(in.H_n_terrain);
  // The four-feet phase (rough_trot_duty) takes the roughness share, faded out on slopes
  // (params.hpp slope_duty_pitch_*).
  const Scalar duty_s =
      rough_s * (1 - bandShare(slope_pitch, p.slope_duty_pitch_low, p.slope_duty_pitch_high));
  rough_s = std::fmax(rough_s,
                      bandShare(slope_pitch, p.slope_timing_pitch_low, p.slope_timing_pitch_high));
  if (p.rough_trot_frequency > 0) {
    const Scalar s = rough_s;
    rough_share_ = s;
    const Scalar duty = p.rough_trot_duty > 0 ? p.rough_trot_duty : p.trot.duty_factor;
    scheduler_.setTrotTiming(
        p.trot.swing_frequency + s * (p.rough_trot_frequency - p.trot.swing_frequency),
        p.trot.duty_factor + duty_s * (duty - p.trot.duty_factor));
  }
  // Trot's next support line (issue 8, gait/trot_support.hpp): the CoM relative to the base
  // origin in H (model constant through the IMU attitude), and the lift-off hold: while the
  // predicted CoM is more than trot_hold_offset off the next support diagonal, the
  // scheduler sees that diagonal as not yet down and waits (bounded by trot_hold_max).
  const Vec2 H_c = (base.W_R_H.transpose() * base.W_R_B * Vec3(B_c_.x(), B_c_.y(), 0)).head<2>();
  const bool trotting = current == Gait::kTrot && request == Gait::kTrot;
  std::array<bool, kNFeet> sched_stance = in_stance;
  out.trot_hold = false;
  if (trotting && p.trot_hold_offset > 0 && trot_hold_time_ < p.trot_hold_max) {
    Vec2 off;
    int support_leg = 0;
    const Scalar T_sw = Scalar(1) / scheduler_.params(Gait::kTrot).swing_frequency;
    const Vec2 v_pred = in.H_v_des + p.trot_sway_kin_weight * (in.H_v_kin - in.H_v_des);
    if (trotNextSupportOffset(base.H_p_foot, in_stance, ttl_prev_, H_c, v_pred, T_sw, off,
                              &support_leg) &&
        off.norm() > p.trot_hold_offset) {
      // Mark one leg of the next support pair as still in the air: the scheduler waits.
      sched_stance[support_leg] = false;
      out.trot_hold = true;
    }
  }
  scheduler_.update(in.dt, request, sched_stance, out.schedule);
  ttl_prev_ = out.schedule.time_to_liftoff;
  bool any_liftoff = false;
  for (int i = 0; i < kNFeet; ++i) any_liftoff = any_liftoff || out.schedule.liftoff[i];
  if (any_liftoff || !trotting) {
    trot_hold_time_ = 0;
  } else if (out.trot_hold && out.schedule.held) {
    trot_hold_time_ += in.dt;
  }
  const GaitParams& gp =
      scheduler_.params(out.schedule.gait == Gait::kStand ? in.gait : out.schedule.gait);
  const Scalar f_now = gp.swing_frequency;  // for the swings that start this tick

  // Step-up adaptation (params.hpp step_up_*): how far each foot moved relative to the
  // stance feet since its last lift-off or touch-down (leg kinematics in H, whose z is along
  // gravity: a base moving or turning moves every stance foot alike, a foot sliding off an
  // edge or swinging moves alone). A swing's climb is then measured on the ground, not on a
  // base that rose or sank meanwhile.
  if (p.step_up_threshold > 0 && p_prev_valid_) {
    for (int i = 0; i < kNFeet; ++i) {
      // The ground's motion in H: that of the stance feet down for kSettle already (a foot
      // sliding off an edge or falling after a touch-down in the air, eq. 18 misreading
      // another foot's impact, moves in the first 0.1 s), or of all stance feet if none is;
      // their mean, with three their median per axis.
      constexpr Scalar kSettle = Scalar(0.1);
      bool settled = false;
      for (int j = 0; j < kNFeet; ++j)
        settled = settled || (j != i && in_stance[j] && legs_[j].t_stance >= kSettle);
      std::array<Vec3, kNFeet - 1> d{};
      int n = 0;
      for (int j = 0; j < kNFeet; ++j)
        if (j != i && in_stance[j] && (!settled || legs_[j].t_stance >= kSettle))
          d[n++] = base.H_p_foot[j] - legs_[j].H_p_prev;
      if (n == 0) continue;
      const Vec3 d_ground =
          n == 3 ? Vec3(d[0].cwiseMin(d[1]).cwiseMax(d[0].cwiseMax(d[1]).cwiseMin(d[2])))
                 : Vec3(n == 1 ? d[0] : Vec3((d[0] + d[1]) / 2));
      legs_[i].H_slip += (base.H_p_foot[i] - legs_[i].H_p_prev) - d_ground;
      // A front stance foot sliding back down off an edge (the riser spans the path): with
      // step_up_across the other front leg's next swing is adapted to it as well, read as it
      // happens (before this one's own next lift-off); the height passed on grows with the
      // slide until the other leg lifts off.
      Leg& l = legs_[i];
      if (p.step_up_across && i < 2 && in_stance[i]) {
        const Scalar sink = -heightOffPlane(l.H_slip, in.H_n_terrain);
        const Scalar back = -l.H_slip.head<2>().dot(l.H_u_step);
        Leg& other = legs_[1 - i];
        if (sink > p.step_up_threshold && back > sink / 2) {
          if (!l.slide_read) {
            other.step_up_height =
                other.step_up_left > 0 ? std::fmax(other.step_up_height, sink) : sink;
            other.step_up_left = std::max(other.step_up_left, 1);
            other.replan_armed = true;
            l.slide_read = true;
          } else if (other.step_up_left > 0) {
            other.step_up_height = std::fmax(other.step_up_height, sink);
          }
        }
      }
    }
  }

  // A swing re-planned from where the foot is (collision reflex, riser re-plan): the same
  // foothold, eq. 19-25 re-plan it from the new lift-off, backed off along the travel
  // direction, up to the swing's apex H_z_apex, in swing_reflex_duration of its T_sw; the
  // reference restarts at the measured leg (it stops pushing into the obstacle).
  const auto replanSwing = [&](Leg& l, int i) {
    l.H_p_liftoff = base.H_p_foot[i];
    l.H_p_liftoff.head<2>() -= p.swing_reflex_backoff * l.H_u_step;
    l.step_height = std::fmax(gp.step_height, l.H_z_apex - l.H_p_liftoff.z());
    l.t_swing = 0;
    l.f_sw = l.f_sw_liftoff / p.swing_reflex_duration;
    l.state = LegState::kSwingUp;
    q_des_.segment<3>(3 * i) = q_measured.segment<3>(3 * i);
  };

  // ---- per-leg state machine (Fig. 5) with haptic touch-down (§3.3, §4.3) ----
  for (int i = 0; i < kNFeet; ++i) {
    Leg& l = legs_[i];
    out.blind_touchdown[i] = false;
    // eq. 18's force on the foot against the (last) swing's travel direction, in H.
    const Vec3 H_F = base.W_R_H.transpose() * in.W_F_foot[i];
    out.swing_back_force[i] = -H_F.head<2>().dot(l.H_u_step);
    if (l.state == LegState::kStance) {
      l.t_stance += in.dt;
      if (out.schedule.liftoff[i]) {
        l.state = LegState::kSwingUp;
        l.t_swing = 0;
        l.f_sw = f_now;  // a swing keeps its timing to the end (no jump in eq. 26)
        l.f_sw_liftoff = f_now;
        l.H_p_liftoff = base.H_p_foot[i];
        l.step_height = gp.step_height;
        // Rough ground (the same roughness scale as the trot timing): a higher trot apex,
        // and in the crawl its own (rough_crawl_step_height; tests/suite/README.md "Rough-ground
        // crawl apex and the crawl's foothold feedback": 10 cm riser).
        if (p.rough_step_height > gp.step_height && out.schedule.gait == Gait::kTrot)
          l.step_height += rough_s * (p.rough_step_height - gp.step_height);
        if (p.rough_crawl_step_height > gp.step_height && out.schedule.gait == Gait::kCrawl)
          l.step_height += rough_s * (p.rough_crawl_step_height - gp.step_height);
        l.reflexes = 0;
        l.reach = 0;
        l.adapted_height = 0;
        l.t_contact = 0;  // the touch-down hold counts this swing's contact only
        // Rough-ground rise (rough_swing_rise): the trot swing rises before it advances.
        l.rise =
            out.schedule.gait == Gait::kTrot && i >= 2 ? rough_s * p.rough_swing_rise : Scalar(0);
        // Swing lead (swing_lead): the swing reaches its foothold's x early; not on slopes
        // (slope_lead_pitch_*).
        l.lead = (1 - bandShare(slope_pitch, p.slope_lead_pitch_low, p.slope_lead_pitch_high)) *
                 p.swing_lead;
        // Step-up adaptation: a riser read from this foot's own slide off an edge (it sank and
        // slid back against its last travel direction: a foot that sank straight down had
        // touched down on nothing, eq. 18 misreading another foot's impact), or (hind) from
        // the same-side front foot's climb (or, step_up_across, from the other front foot's
        // slide); the apex clears that height and the swing rises before it advances. A front
        // foot's climb counts where it stood at its next lift-off (touch-down height less the
        // sink), so a touch-down in the air or on a riser edge it slid off arms nothing.
        if (p.step_up_threshold > 0) {
          const Scalar sink = -heightOffPlane(l.H_slip, in.H_n_terrain);
          const Scalar back = -l.H_slip.head<2>().dot(l.H_u_step);
          Scalar h = sink > p.step_up_threshold && back > sink / 2 ? sink : Scalar(0);
          const Scalar stood = l.climb - sink;
          if (i < 2 && stood > p.step_up_threshold) {
            Leg& hind = legs_[i + 2];
            hind.step_up_height =
                hind.step_up_left > 0 ? std::fmax(hind.step_up_height, stood) : stood;
            hind.step_up_left = p.step_up_swings;
            hind.replan_armed = true;  // one riser re-plan per riser read (and retries)
          }
          if (i >= 2 && stood > p.step_up_threshold) l.step_up_left = 0;  // it is up
          // The riser re-plan is for a riser read ahead of the foot (a front foot's climb or
          // slide), not for this foot's own slide (behind it, and on rough ground most often).
          Scalar h_ahead = 0;
          if (l.step_up_left > 0) {
            h_ahead = l.step_up_height;
            h = std::fmax(h, l.step_up_height);
            --l.step_up_left;
          }
          if (h > 0) {
            l.step_height = std::fmax(l.step_height, h + p.step_up_clearance);
            l.rise = std::fmax(l.rise, p.step_up_rise);
            l.adapted_height = h_ahead;
          }
        }
        l.climb = 0;
        l.H_slip.setZero();
        l.H_z_apex = l.H_p_liftoff.z() + l.step_height;
        // The swing starts from where the leg is, not from the stance reference (which
        // the contact task may have held away from it): no torque step at lift-off.
        q_des_.segment<3>(3 * i) = q_measured.segment<3>(3 * i);
      }
    } else {
      l.t_swing += in.dt;
      const Scalar f_sw = l.f_sw;
      const Scalar T_sw = Scalar(1) / f_sw;
      if (l.state == LegState::kSwingUp && l.t_swing >= T_sw / 2) l.state = LegState::kSwingDown;
      if (l.state == LegState::kSwingDown && l.t_swing >= T_sw) l.state = LegState::kReaching;
      // Swing collision reflex (issue 8, params.hpp): the foot pushed back against its travel
      // direction before the end of the swing ran into something (a riser, a box). Checked
      // before the touch-down below: the first contact on a step edge is a corner contact,
      // force mostly backwards, which eq. 18's normal component would take for a foothold.
      if (p.swing_reflex_force > 0 && l.reflexes < p.swing_reflex_max &&
          l.t_swing >= (l.reflexes > 0 ? std::fmax(p.swing_reflex_start, p.swing_reflex_rise)
                                       : p.swing_reflex_start) *
                           T_sw &&
          l.t_swing < (l.reflexes > 0 ? Scalar(0.75) : p.swing_reflex_phase) * T_sw &&
          out.swing_back_force[i] > p.swing_reflex_force &&
          out.swing_back_force[i] > p.swing_reflex_ratio * H_F.dot(in.H_n_terrain)) {
        ++l.reflexes;
        l.H_z_apex += p.swing_reflex_height;  // apex raised above the last one
        replanSwing(l, i);
        continue;
      }
      const bool detect = l.state == LegState::kSwingDown || l.state == LegState::kReaching;
      // Past the deepest reach and another half swing: no ground found, stand anyway.
      const Scalar reach_time =
          p.max_reach_depth / (Scalar(3.14159265358979) * f_sw * l.step_height);
      const bool give_up = l.t_swing > T_sw + reach_time + T_sw / 2;
      // Touch-down hold (params.hpp touchdown_hold_time): the contact must last, half a
      // tick of tolerance so that a hold of n ticks is n ticks whatever the rounding of dt.
      l.t_contact = in.contact[i] ? l.t_contact + in.dt : Scalar(0);
      const bool touched = in.contact[i] && l.t_contact + in.dt / 2 >= p.touchdown_hold_time;
      // Riser re-plan (params.hpp step_up_replan_reach): an adapted swing stopped between the
      // low ground and the riser's top (its shank on the edge) goes once more, over the edge
      // (once per riser read, again after a failed one with step_up_replan_retry);
      // only while walking along a command (the reach is along it).
      const Scalar up = heightOffPlane(l.H_slip, in.H_n_terrain);  // since lift-off [m]
      const bool in_band = up > l.adapted_height / 4 && up < 3 * l.adapted_height / 4;
      // Retry (step_up_replan_retry): a re-planned hind swing stopped in the band again, while
      // the other hind leg is adapted too (both front feet climbed: a riser across the path,
      // not one high spot of rough ground), arms the re-plan for this leg's next adapted swing.
      // in_band holds only for an adapted swing (adapted_height > 0); legs_[5 - i] is the
      // other hind leg (LH <-> RH).
      if (i >= 2 && detect && touched && p.step_up_replan_retry && l.reach > 0 && in_band &&
          (legs_[5 - i].adapted_height > 0 || legs_[5 - i].step_up_left > 0))
        l.replan_armed = true;
      if (detect && touched && p.step_up_replan_reach > 0 && l.adapted_height > 0 && l.reach == 0 &&
          l.replan_armed && out.schedule.gait != Gait::kStand && in.H_v_des.norm() > Scalar(1e-3)) {
        if (in_band) {
          l.reach = p.step_up_replan_reach;
          l.replan_armed = false;
          // The apex stays the adapted one (at least the read height plus step_up_clearance
          // above the first lift-off).
          l.t_contact = 0;
          l.rise = std::fmax(l.rise, p.swing_reflex_rise);
          replanSwing(l, i);
          continue;
        }
      }
      if ((detect && touched) || give_up) {
        out.blind_touchdown[i] = give_up && !in.contact[i];
        // Roughness: this foothold's height off the terrain plane (normal H_n_terrain)
        // through each foot already down (leg kinematics, H axes, same tick).
        Scalar e = 0;
        int n_down = 0;
        for (int j = 0; j < kNFeet; ++j) {
          if (j == i || !in_stance[j]) continue;
          e += in.H_n_terrain.dot(base.H_p_foot[i] - base.H_p_foot[j]) / in.H_n_terrain.z();
          ++n_down;
        }
        if (n_down > 0)
          roughness_ += p.roughness_filter * (std::abs(e / Scalar(n_down)) - roughness_);
        // Step-up adaptation: this swing's rise on the ground, off the estimated terrain plane
        // (a slope's rise over a step is no riser).
        l.climb = heightOffPlane(l.H_slip, in.H_n_terrain);
        l.H_slip.setZero();
        l.slide_read = false;
        l.state = LegState::kStance;
        l.t_stance = 0;
        // Terrain-consistent: the reference restarts where the foot touched (§3.3).
        q_des_.segment<3>(3 * i) = q_measured.segment<3>(3 * i);
      }
    }
  }

  // ---- CLIK at the reference posture (eq. 30-32) ----
  ref_in_.W_q_B = base.W_q_B;
  ref_in_.q = q_des_;
  model_->kinematics(ref_in_, ref_kin_);
  const Scalar dH_z = in.height_des - base.height;  // eq. 32
  // Eq. 32's height correction as a vertical rate of the stance references, bounded where
  // it raises the base (params.hpp height_rise_rate_max: eq. 17's height steps when the
  // stance set changes). The stance feet stop a rising base only by pushing less than its
  // weight, losing friction; a sinking base they stop by pushing more, so lowering is
  // left unbounded.
  const Scalar v_height_raw = p.clik_gain * dH_z;  // > 0 raises the base [m/s]
  const Scalar v_height =
      p.height_rise_rate_max > 0 ? std::fmin(v_height_raw, p.height_rise_rate_max) : v_height_raw;
  // Standing still: a velocity command moves nothing until the gait steps (otherwise the
  // stance references would slide under a robot that does not step).
  const bool stepping = out.schedule.gait != Gait::kStand;
  const Vec2 v_cmd = stepping ? in.H_v_des : Vec2::Zero();
  const Scalar yaw_rate_des = stepping ? in.yaw_rate_des : Scalar(0);
  // Three-legged gaits (crawl): every support triangle has the nominal CoM on its edge (a
  // diagonal), so the stance references sway the base towards the centroid of the feet
  // that stay down for the next swing (fraction crawl_sway of the way). Kinematic only:
  // no CoM estimate, no trajectory; with crawl_sway = 0 this is the paper's posture.
  const bool three_legged = gp.duty_factor > Scalar(0.7) && out.schedule.gait != Gait::kStand;
  Vec2 sway = Vec2::Zero();
  if (three_legged && p.crawl_sway > 0 && switch_wait_ == 0) {
    int next = -1;
    Scalar best = Scalar(1e9);
    for (int i = 0; i < kNFeet; ++i) {
      const Scalar ttl = legs_[i].state == LegState::kStance ? out.schedule.time_to_liftoff[i]
                                                             : Scalar(-2);  // swinging now
      if (ttl < best && ttl > Scalar(-3)) {
        best = ttl;
        next = i;
      }
    }
    if (next >= 0) {
      Vec2 all = Vec2::Zero(), tri = Vec2::Zero();
      for (int i = 0; i < kNFeet; ++i) {
        all += H_p_vf_[i] / Scalar(kNFeet);
        if (i != next) tri += H_p_vf_[i] / Scalar(kNFeet - 1);
      }
      sway = p.crawl_sway * (tri - all);
    }
  }
  // Lateral sway of a crawl without a four-feet phase (crawl_lateral_sway, gait/crawl_sway.hpp):
  // the triangle sway above needs a phase with all four feet down to move the CoM, HyQ's
  // duty 0.75 crawl has none. The stance references carry the sway's rate (feed-forward;
  // the centring pull alone lags it) and the virtual footholds are planned for the sway at
  // the touch-down, so the feet's pattern stays centred on the unswayed base.
  Vec2 lat_sway = Vec2::Zero(), lat_sway_rate = Vec2::Zero();
  std::array<Scalar, kNFeet> lat_sway_touchdown{};
  // A gait switch does not wait for it (the wait above is the triangle sway's): HyQ's crawl
  // -> trot fell with the lateral sway dropped, or faded out, over one swing period before
  // the switch (the crawl unswayed at the new v_d ran forward and sideways into the trot);
  // switched at once, the trot starts with the sway's lateral speed (<= 2 pi A f_cycle).
  if (three_legged && out.schedule.gait == Gait::kCrawl && p.crawl_lateral_sway > 0) {
    const Scalar f_cycle = gp.swing_frequency * (1 - gp.duty_factor);  // cycles per s [1/s]
    Scalar y = 0, dy_dphase = 0;
    if (crawlSway(crawl_sway_shape_, out.schedule.phase + p.crawl_lateral_sway_lead,
                  p.crawl_lateral_sway, y, dy_dphase)) {
      lat_sway.y() = y;
      // The rate is the phase's: none while the clock waits for a late touch-down.
      lat_sway_rate.y() = out.schedule.held ? Scalar(0) : dy_dphase * f_cycle;
      lat_sway_touchdown = crawl_sway_touchdown_;
    }
  }
  const Scalar centre_gain =
      three_legged ? std::fmax(p.stance_centering_gain, p.sway_gain) : p.stance_centering_gain;
  const Scalar yaw_rate = base.W_omega_B.z();
  // Stance tracking gain, with the rough timing's share of rough_stance_tracking_xy (a
  // longer stance wanders further from the foot, the same argument as for the crawl).
  Vec3 k_track = p.stance_tracking_gain;
  if (p.rough_stance_tracking_xy > 0 && !three_legged)
    k_track.head<2>() += rough_share_ * (Vec2::Constant(p.rough_stance_tracking_xy) -
                                         p.stance_tracking_gain.head<2>());
  // Slope posture (params.hpp slope_stance_spread): the virtual footholds of this tick, on
  // a steep estimated uphill pitch the front pair moved forward and the hind pair backward
  // in H (the midpoints of both diagonals, the trot's support lines, stay where they are).
  const bool uphill = in.H_n_terrain.x() < 0;  // the terrain rises along x of H
  const Scalar spread =
      uphill ? p.slope_stance_spread * slopeExcess(slope_pitch, p.slope_spread_start) : Scalar(0);
  // Slope lean (params.hpp slope_lean; the paper's footnote 9, "make the robot lean forward
  // when climbing up a ramp"): on a steep estimated pitch all four virtual footholds move
  // downhill along x of H, so the trunk leans into the slope over its feet.
  const Scalar lean = p.slope_lean * slopeExcess(slope_pitch, p.slope_lean_start);
  const Scalar lean_x = uphill ? -lean : lean;
  std::array<Vec2, kNFeet> H_p_vf = H_p_vf_;
  for (int i = 0; i < kNFeet; ++i)
    H_p_vf[i].x() += (i < 2 ? spread : -spread) + lean_x;  // LF RF | LH RH
  // Trailing-leg governor (params.hpp trail_slow_*), in the trot: how far a stance foot is
  // behind where the plan has it by now, along the command (leg kinematics only), scales the
  // velocity the stance references sweep at and the footholds plan for; rate-limited so
  // that neither jumps. The plan: touch-down at the neutral point v_d tau tanh(T_st / 2 tau)
  // ahead of x_f^0 (eq. 19 with the foothold correction below), then the sweep at -v_d for
  // t_stance (at most T_st; the four-feet phase holds a leg down longer). Not in the crawl:
  // three feet carry the base there (tests/suite/README.md "The trailing-leg governor": 10 cm up,
  // crawl, more runs short of 3 m).
  Scalar v_scale_target = 1;
  const Scalar v_cmd_norm = v_cmd.norm();
  if (p.trail_slow_stop > p.trail_slow_start && v_cmd_norm > Scalar(1e-3) && !three_legged &&
      out.schedule.gait == Gait::kTrot) {
    const Scalar T_st = stanceTime(gp.duty_factor, gp.swing_frequency);
    const Scalar neutral = trotNeutralTime(T_st, tau_lip_);
    Scalar behind_plan = 0;
    for (int i = 0; i < kNFeet; ++i) {
      if (!in_stance[i]) continue;
      const Scalar trail = (H_p_vf[i] - base.H_p_foot[i].head<2>()).dot(v_cmd) / v_cmd_norm;
      const Scalar planned = v_cmd_norm * (std::fmin(legs_[i].t_stance, T_st) - neutral);
      behind_plan = std::fmax(behind_plan, trail - planned);
    }
    v_scale_target = 1 - bandShare(behind_plan, p.trail_slow_start, p.trail_slow_stop);
  }
  constexpr Scalar kVScaleTime = Scalar(0.1);  // full range in this time [s]
  v_scale_ += clamp(v_scale_target - v_scale_, -in.dt / kVScaleTime, in.dt / kVScaleTime);
  // Speed loop (params.hpp crawl_speed_gain, trot_speed_gain): in the crawl three feet carry
  // the base, and the stance references pulled towards the measured feet
  // (stance_tracking_gain) give way to the lag they meet, so the crawl walks short of v_d
  // (HyQ 8 % on flat: 3.32 m of 3.6 m); the trot on rough ground loses speed to its slipping
  // feet and short steps (HyQ +-6 cm: 10 of 300 runs short of 3 m, tests/suite/README.md "HyQ's
  // trot speed loop"). The integral of the speed error from the stance legs' kinematics (the
  // crawl's lateral sway's commanded rate taken out) is added to the velocity the sweep carries and
  // the footholds plan for (their feedback dv below then reads v_kin against the boosted
  // v_d), bounded by the gait's *_speed_boost_max |v_cmd|. The error is against v_cmd, not
  // the governor's v_scale v_cmd: the loop makes up what the governor held back, and a
  // governor at 0 leaves the plan at most the bound. It integrates while the clock waits for
  // a late touch-down too: the crawl makes up the wait (held there, HyQ's flat crawl 3.63 ->
  // 3.43 m of 3.6 m). A lower bound than the last tick's (a switch between the gaits, a
  // smaller command, rough then flat ground) and every gait without its loop (a zero
  // command) fade the boost over kVScaleTime like the governor's share, so v_d does not
  // jump; standing drops it at once (nothing sweeps a robot that does not step).
  const bool walking = stepping && v_cmd_norm > Scalar(1e-3);
  const bool crawl_loop =
      walking && p.crawl_speed_gain > 0 && three_legged && out.schedule.gait == Gait::kCrawl;
  const bool trot_loop =
      walking && p.trot_speed_gain > 0 && !three_legged && out.schedule.gait == Gait::kTrot;
  const Scalar fade = std::fmax(Scalar(0), 1 - in.dt / kVScaleTime);
  if (!stepping) {
    speed_boost_.setZero();
  } else if (crawl_loop || trot_loop) {
    const Scalar n_prev = speed_boost_.norm();
    // The trot's loop takes the rough share (rough ground or a steep slope, like its timing
    // and apex): on flat ground the trot walks at v_d (HyQ 0.005 m/s off), and a boost there
    // pushes a fast trot past what it can walk (HyQ's 0.5 m/s trot fell with it: 0.461 m/s
    // walked without); going from rough to flat ground the bound shrinks and the fade takes
    // the boost down.
    const Scalar share = crawl_loop ? Scalar(1) : rough_s;
    const Scalar gain = crawl_loop ? p.crawl_speed_gain : p.trot_speed_gain;
    const Scalar boost_max = crawl_loop ? p.crawl_speed_boost_max : p.trot_speed_boost_max;
    speed_boost_ += in.dt * share * gain * (v_cmd - (in.H_v_kin - lat_sway_rate));
    const Scalar bound = share * boost_max * v_cmd_norm;
    // At most the bound, or (above it: a lower bound than the last tick's) the last norm
    // faded, so the boost comes down to a new bound over kVScaleTime.
    const Scalar allowed = std::fmax(bound, fade * n_prev);
    const Scalar n = speed_boost_.norm();
    if (!std::isfinite(n) || !std::isfinite(allowed))
      speed_boost_.setZero();  // not finite (a non-finite v_kin): dropped, not kept
    else if (n > allowed)
      speed_boost_ *= allowed / n;
  } else {
    speed_boost_ *= fade;
  }
  out.speed_boost = speed_boost_;
  const Vec2 v_des = v_scale_ * v_cmd + speed_boost_;
  out.v_scale = v_scale_;
  // Speed error from the stance legs' kinematics (the foothold corrections below).
  // The lateral sway is commanded motion, not a speed error.
  const Vec2 dv = in.H_v_kin - v_des - lat_sway_rate;
  // Mean speed error of the trot (params.hpp foothold_mean_velocity_gain): low-passed
  // v_kin - v_d, held at zero outside the trot.
  if (stepping && !three_legged && p.foothold_mean_velocity_gain > 0)
    dv_mean_ += (in.dt / std::fmax(p.foothold_mean_velocity_time, in.dt)) * (dv - dv_mean_);
  else
    dv_mean_.setZero();
  // Trot four-feet phase (issue 8, gait/trot_support.hpp): the stance references move the
  // base towards the line of the diagonal that carries the next swing (a trot version of
  // the crawl's sway; the feet's references move the opposite way in H).
  Vec2 H_v_support = Vec2::Zero();
  out.support_offset = Vec2::Zero();
  if (!three_legged && stepping && out.schedule.gait == Gait::kTrot) {
    Vec2 off;
    const Scalar T_sw = Scalar(1) / scheduler_.params(Gait::kTrot).swing_frequency;
    const Vec2 v_pred = v_des + p.trot_sway_kin_weight * (in.H_v_kin - v_des);
    if (trotNextSupportOffset(base.H_p_foot, in_stance, out.schedule.time_to_liftoff, H_c, v_pred,
                              T_sw, off)) {
      out.support_offset = off;
      if (p.trot_sway_gain > 0)
        H_v_support =
            -p.trot_sway_gain * deadbandAndBound(off, p.trot_sway_deadband, p.trot_sway_max);
    }
  }
  VecJ qd_des = VecJ::Zero();
  for (int i = 0; i < kNFeet; ++i) {
    Leg& l = legs_[i];
    const Mat3 W_J = base.W_R_B * ref_kin_.B_J_leg[i];
    const Vec3 W_p_ref = base.W_R_B * ref_kin_.B_p_foot[i];  // FK of the reference posture
    Vec3 W_xd = Vec3::Zero();
    Vec3 W_pd = W_p_ref;
    if (l.state == LegState::kStance) {
      // eq. 31: stance legs stretch or retract to track the height (z). In xy the stance
      // reference moves backwards under the base at the desired base twist, so the postural
      // task (the paper's "elastic linkage", §1.2) carries the base at v_d between the feet
      // rather than pulling it back to where the feet touched down; a weak pull towards the
      // virtual foothold keeps the stance centred over many steps (it averages to zero over
      // a stance that is symmetric about x_f^0).
      //
      // A foot on the ground stays put in W while the trunk turns at the reference rate
      // omega_d (yaw rate and roll/pitch/yaw offsets, the same omega_d as eq. 8), so the
      // reference, held in B by q_des, turns back by -omega_d x p: the postural task then
      // agrees with the orientation task instead of resisting every orientation ramp.
      const Vec3 H_p_ref = base.W_R_H.transpose() * W_p_ref;
      const Vec3 H_omega =
          base.W_R_H.transpose() * in.W_omega_offset_des + Vec3(0, 0, yaw_rate_des);
      const Vec3 H_v_turn = -H_omega.cross(H_p_ref);
      // Leg workspace (issue 8): the sweep under the base stops outward at
      // foothold_workspace_radius from x_f^0 (long stances on rough terrain).
      const Vec2 H_v_sweep = boundStanceSweep(-v_des + H_v_turn.head<2>(), H_p_ref.head<2>(),
                                              H_p_vf[i], p.foothold_workspace_radius);
      const Vec2 centre = centre_gain * (H_p_vf[i] - sway - lat_sway - H_p_ref.head<2>());
      //
      // The reference is also pulled towards the measured foot (stance_tracking_gain): a
      // stance lasts long in a crawl, and an open-loop reference would wander from the foot
      // by the integral of (v_d - v) over it, leaving the posture task to push the legs
      // against the ground instead of carrying the base.
      const Vec3 H_track = k_track.cwiseProduct(base.H_p_foot[i] - H_p_ref);
      const Vec3 H_xd(
          H_v_sweep.x() + centre.x() + H_track.x() + H_v_support.x() - lat_sway_rate.x(),
          H_v_sweep.y() + centre.y() + H_track.y() + H_v_support.y() - lat_sway_rate.y(),
          H_v_turn.z() + H_track.z() - v_height);  // eq. 31-32
      W_xd = base.W_R_H * H_xd;
      W_pd = W_p_ref;  // the stance reference is the posture reference itself
    } else {
      // Robo-centric foothold (eq. 19-25), re-planned every tick from the lift-off foot.
      // The virtual foothold x_f^0 gets the neutral-point correction of a trot (Raibert):
      //  - eq. 19 moves the foot v_d T_sw relative to the base; the symmetric orbit of the
      //    linear inverted pendulum over a stance T_st has the touch-down at
      //    x_f^0 + v_d tau tanh(T_st / (2 tau)), tau = sqrt(h/g), so x_f^0 is shifted by
      //    v_d (tau tanh(T_st / (2 tau)) - T_sw);
      //  - k (v - v_d), with v from the stance legs' kinematics (instantaneous, nothing
      //    integrated, nothing drifts): a two-feet support is an inverted pendulum across
      //    its line and only foot placement can catch it.
      const Scalar f_sw = l.f_sw;
      const Scalar T_sw = Scalar(1) / f_sw;
      const Scalar T_st = stanceTime(gp.duty_factor, f_sw);
      // Three feet down (crawl): the support is a polygon, not a pendulum, and the stance
      // symmetric about x_f^0 needs the kinematic neutral point v_d T_st / 2
      // (crawl_neutral_fraction 0.5 in both robots' params).
      const Scalar neutral = gp.duty_factor > Scalar(0.7) ? T_st * p.crawl_neutral_fraction
                                                          : trotNeutralTime(T_st, tau_lip_);
      const Scalar k_v =
          gp.duty_factor > Scalar(0.7) ? p.crawl_velocity_gain : p.foothold_velocity_gain;
      // Push recovery (issue 8): past a velocity-error threshold the correction grows to
      // the capture-point gain; the corrected foothold stays inside the leg workspace.
      const Scalar k_eff =
          pushFootholdGain(k_v, p.push_gain_scale * tau_lip_, dv.norm(), p.push_velocity_threshold);
      // Riser re-plan (params.hpp step_up_replan_reach): past the edge, along the command.
      const Vec2 H_reach =
          v_cmd_norm > Scalar(1e-3) ? Vec2(l.reach * v_cmd / v_cmd_norm) : Vec2::Zero();
      const Vec2 H_vf =
          boundToWorkspace(H_p_vf[i] + H_reach - Vec2(0, lat_sway_touchdown[i]) + k_eff * dv +
                               p.foothold_mean_velocity_gain * dv_mean_ + (neutral - T_sw) * v_des,
                           H_p_vf[i], p.foothold_workspace_radius);
      const Foothold fh =
          planFoothold(v_des, yaw_rate_des, f_sw, base.W_R_H.transpose() * kin.W_p_hip[i], H_vf,
                       l.H_p_liftoff.head<2>(), p.max_step_length);
      Vec3 S_p, S_v;
      if (fh.step_length > Scalar(1e-6))
        l.H_u_step = Vec2(std::cos(fh.step_heading), std::sin(fh.step_heading));
      swingPoint(fh.step_length, l.step_height, f_sw, l.t_swing, p.max_reach_depth, S_p, S_v,
                 l.reflexes > 0 ? p.swing_reflex_rise : l.rise, l.lead);
      const Mat3 H_R_S = swingFrameOnTerrain(fh.step_heading, in.H_n_terrain);
      const Vec3 H_pd = l.H_p_liftoff + H_R_S * S_p;
      W_pd = base.W_R_H * H_pd;                            // eq. 27
      const Vec3 W_vd = base.W_R_H * (H_R_S * S_v) +       // eq. 28: W_R_S S_xdot
                        Vec3(0, 0, yaw_rate).cross(W_pd);  //   + W_Rdot_S S_x
      W_xd = W_vd + p.clik_gain * (W_pd - W_p_ref);        // eq. 30
    }
    const Vec3 qd_leg = legInverse(W_J, W_xd);
    qd_des.segment<3>(3 * i) = qd_leg;
    out.W_p_foot_des[i] = W_pd;
    out.W_v_foot_des[i] = W_xd;
  }
  // q_a,d by integration (§3.4), kept inside the joint limits (by joint_reference_margin:
  // a reference at the limit itself lets the tracking overshoot trip the joint-limit fault)
  // and the knees off the straight leg (range_, joint_range.hpp).
  for (int j = 0; j < kNj; ++j) {
    const Scalar lo = range_.q_min[j], hi = range_.q_max[j];
    const Scalar m = std::fmin(p.joint_reference_margin, (hi - lo) / 4);
    q_des_[j] = clamp(q_des_[j] + qd_des[j] * in.dt, lo + m, hi - m);
  }

  // ---- outputs, with the smooth loading/unloading of the F_z bound (§4.2, §6) ----
  for (int i = 0; i < kNFeet; ++i) {
    const Leg& l = legs_[i];
    out.reflexes[i] = l.reflexes;
    out.swing_height[i] = l.step_height;
    out.state[i] = l.state;
    out.stance[i] = l.state == LegState::kStance;
    Scalar s = 0;
    if (out.stance[i]) {
      const Scalar ramp = p.load_ramp_time;
      s = ramp > 0 ? clamp(l.t_stance / ramp, 0, 1) : Scalar(1);
      const Scalar ttl = out.schedule.time_to_liftoff[i];
      if (ttl >= 0 && ramp > 0) s = std::fmin(s, clamp(ttl / ramp, 0, 1));
    }
    out.load_scale[i] = s;
  }
  // §6: while a leg unloads and swings in a gait with three feet down (crawl), keep a
  // minimum load on its diagonally opposite leg; the QP must then move the CoM into the
  // support triangle instead of balancing on its edge.
  const Scalar weight = rc.total_mass * rc.gravity;
  for (int i = 0; i < kNFeet; ++i) {
    const int opposite = 3 - i;  // LF<->RH, RF<->LH
    const Scalar unloaded = Scalar(1) - out.load_scale[opposite];
    out.min_load[i] = (three_legged && out.stance[i] && out.schedule.gait != Gait::kStand)
                          ? unloaded * p.min_opposite_load * weight
                          : Scalar(0);
  }
  // §6 in a trot (issue 8): while a diagonal pair unloads before its swing, each leg of the
  // pair that stays down keeps a minimum load, so the QP shifts the CoM towards the
  // staying diagonal before the other one lets go.
  if (!three_legged && stepping && p.trot_min_stance_load > 0 && p.load_ramp_time > 0) {
    Scalar unloading = 0;
    std::array<bool, kNFeet> about_to_lift{};
    for (int j = 0; j < kNFeet; ++j) {
      const Scalar ttl = out.schedule.time_to_liftoff[j];
      about_to_lift[j] = out.stance[j] && ttl >= 0 && ttl < p.load_ramp_time;
      if (about_to_lift[j]) unloading = std::fmax(unloading, Scalar(1) - out.load_scale[j]);
    }
    for (int i = 0; i < kNFeet; ++i) {
      if (!out.stance[i] || about_to_lift[i]) continue;
      out.min_load[i] = std::fmax(out.min_load[i], unloading * p.trot_min_stance_load * weight);
    }
  }
  for (int i = 0; i < kNFeet; ++i) legs_[i].H_p_prev = base.H_p_foot[i];
  p_prev_valid_ = true;
  out.q_des = q_des_;
  out.qd_des = qd_des;
  out.roughness = roughness_;
  out.trot_frequency = scheduler_.params(Gait::kTrot).swing_frequency;
  out.trot_duty = scheduler_.params(Gait::kTrot).duty_factor;
  out.stance_tracking_gain = k_track;
}

}  // namespace wbc
