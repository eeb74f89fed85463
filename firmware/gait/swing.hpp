// firmware/gait — foothold planner (paper §3.2, eq. 19-25) and elliptic swing
// trajectory (§3.3, eq. 26-29).
//
// Room: firmware core (tick path). Header-only pure functions.
// Frames: everything robo-centric. H is the horizontal frame at the base origin
// (W rotated by the base yaw); the swing frame S has its origin at the lift-off
// foot, the yaw of H plus psi_s, and the terrain roll/pitch.
#pragma once

#include <cmath>

#include "common/rotation.hpp"
#include "common/types.hpp"

namespace wbc {

/// Result of the foothold planner for one swinging leg.
struct Foothold {
  Vec2 H_dL = Vec2::Zero();  ///< total foot displacement dL_bar_xy in H, eq. 23 [m]
  Scalar step_length = 0;    ///< L_s, eq. 24 [m]
  Scalar step_heading = 0;   ///< psi_s, eq. 25 [rad], w.r.t. the x axis of H
};

/// Eq. 19-25. `H_v_des` desired base velocity (vx, vy) in H [m/s]; `yaw_rate_des` [rad/s];
/// `f_sw` swing frequency [Hz]; `H_p_hip` the swinging leg's hip in H [m];
/// `H_p_vf` its virtual foothold x_f^0 in H [m]; `H_p_foot` the current foot x_f in H [m].
/// The step is clamped to `max_step` [m] (leg workspace).
inline Foothold planFoothold(const Vec2& H_v_des, Scalar yaw_rate_des, Scalar f_sw,
                             const Vec3& H_p_hip, const Vec2& H_p_vf, const Vec2& H_p_foot,
                             Scalar max_step) {
  const Vec2 dL_xy0 = H_v_des / f_sw;  // eq. 19
  const Vec2 dL_h0 =
      Vec2(-yaw_rate_des * H_p_hip.y(), yaw_rate_des * H_p_hip.x()) / f_sw;  // eq. 20
  const Vec2 dL_xy = dL_h0 + dL_xy0;                                         // eq. 21
  const Vec2 vf = H_p_vf - H_p_foot;                                         // eq. 22
  Foothold f;
  f.H_dL = dL_xy + vf;  // eq. 23
  const Scalar n = f.H_dL.norm();
  if (n > max_step) f.H_dL *= max_step / n;
  f.step_length = f.H_dL.norm();                        // eq. 24
  f.step_heading = std::atan2(f.H_dL.y(), f.H_dL.x());  // eq. 25
  return f;
}

/// The swing-frame rotation H_R_S of eq. 27 is swingFrameOnTerrain() (gait/rough_terrain.hpp).

/// Point of the swing in the swing frame S at time t since lift-off [s] (eq. 26) and its
/// time derivative (eq. 29). Beyond t = T_sw the foot keeps reaching down at the
/// touch-down speed until `max_reach` [m] below the lift-off height (§3.3).
///
/// `rise` in [0, 1) delays the advance along x (swing collision reflex, issue 8): x follows
/// eq. 26's profile over the fraction [rise, 1] of the swing and stays at 0 before, so a foot
/// that ran into a riser first rises (z is eq. 26 unchanged) and only then moves over it.
/// `lead` in [0, 1) ends the advance early (issue 8, params.hpp swing_lead): x follows the
/// profile over [rise, 1 - lead] and stays at step_length after, so the last part of the
/// descent is along z of S alone and a foot that meets the ground early (a raised patch)
/// still lands at its foothold rather than short of it. The advance keeps at least 0.1 T_sw
/// (or all that rise leaves, if less): lead gives way to rise, and x's peak speed stays
/// within 10x eq. 26's. rise = lead = 0 is eq. 26 itself, and lead = 0 its code path.
inline void swingPoint(Scalar step_length, Scalar step_height, Scalar f_sw, Scalar t,
                       Scalar max_reach, Vec3& S_p, Vec3& S_v, Scalar rise = 0, Scalar lead = 0) {
  constexpr Scalar kPi = Scalar(3.14159265358979323846);
  const Scalar T_sw = Scalar(1) / f_sw;
  if (t <= T_sw) {
    const Scalar a = kPi * f_sw * t;
    S_p = Vec3(0, 0, step_height * std::sin(a));               // eq. 26
    S_v = Vec3(0, 0, kPi * f_sw * step_height * std::cos(a));  // eq. 29
    const Scalar span = std::fmax(1 - rise - lead, std::fmin(Scalar(0.1), 1 - rise));
    const Scalar t_x = t - rise * T_sw;  // time since x started to advance
    if (lead > 0 && t_x >= span * T_sw) {
      S_p.x() = step_length;
    } else if (t_x > 0) {
      const Scalar w = kPi * f_sw / span;  // eq. 26's x profile over the shorter span
      S_p.x() = step_length / 2 * (1 - std::cos(w * t_x));
      S_v.x() = w * step_length / 2 * std::sin(w * t_x);
    }
  } else {
    const Scalar v_down = kPi * f_sw * step_height;  // |dz/dt| at t = T_sw
    const Scalar z = -v_down * (t - T_sw);
    if (z > -max_reach) {
      S_p = Vec3(step_length, 0, z);
      S_v = Vec3(0, 0, -v_down);
    } else {
      S_p = Vec3(step_length, 0, -max_reach);
      S_v = Vec3::Zero();
    }
  }
}

}  // namespace wbc
