// firmware/gait — rough-terrain pieces of the walking pattern generator (issue 8):
// the swing frame on an estimated terrain plane (eq. 27) and the push-recovery
// foothold correction bounded by the leg workspace.
//
// Room: firmware core (tick path). Header-only pure functions, no heap, no exceptions.
// Frames: H is the horizontal frame (W rotated by the base yaw); the swing frame S has
// its x axis along the step heading psi_s projected on the terrain plane and its z axis
// along the terrain normal (paper §3.3: "aligned with the terrain").
#pragma once

#include <cmath>

#include "common/rotation.hpp"
#include "common/types.hpp"
#include "estimation/terrain_estimator.hpp"

namespace wbc {

/// H_R_S for step heading `psi` [rad] (w.r.t. the x axis of H) on a terrain of unit normal
/// `H_n` (in H): Rz(psi) Ry(pitch_s) Rx(roll_s) with the terrain's roll/pitch taken in the
/// heading frame, so that S's z axis is the normal and its x axis lies in the plane along
/// the heading. For H_n = e_z this is Rz(psi) (the flat swing frame of eq. 27).
inline Mat3 swingFrameOnTerrain(Scalar psi, const Vec3& H_n) {
  const Vec3 P_n = rotZ(-psi) * H_n;  // normal in the heading frame
  Scalar roll = 0, pitch = 0;
  terrainRollPitch(P_n, roll, pitch);
  return rotZ(psi) * rotRpy(roll, pitch, 0);
}

/// Gain of the foothold velocity correction k (v_kin - v_d) [s]: the nominal `k_nominal`
/// below `threshold` [m/s] of velocity error, rising smoothly (over one more threshold) to
/// `k_push` = push_gain_scale * sqrt(h/g) when a push has made the error large. A capture
/// point placed at v * sqrt(h/g) from the CoM stops a linear inverted pendulum; the
/// nominal gain is kept lower in ordinary walking so the stride does not chase the
/// stance-leg velocity ripple.
inline Scalar pushFootholdGain(Scalar k_nominal, Scalar k_push, Scalar velocity_error,
                               Scalar threshold) {
  if (!(k_push > k_nominal) || !(threshold > 0)) return k_nominal;
  const Scalar s = std::fmin(Scalar(1), std::fmax(Scalar(0), velocity_error / threshold - 1));
  return k_nominal + (k_push - k_nominal) * s * s * (3 - 2 * s);  // smoothstep
}

/// Keeps a planned foothold `H_p` within `radius` [m] of the leg's virtual foothold
/// `H_p_vf` (in H, xy): the reachable part of the leg workspace around its nominal foot.
inline Vec2 boundToWorkspace(const Vec2& H_p, const Vec2& H_p_vf, Scalar radius) {
  const Vec2 d = H_p - H_p_vf;
  const Scalar n = d.norm();
  if (n <= radius) return H_p;
  return H_p_vf + d * (radius / n);
}

/// Velocity `H_v_feet` [m/s] at which a stance leg's reference sweeps under the base (the
/// commanded twist, eq. 31 in xy), limited by the leg workspace (issue 8): no further
/// outward once the reference `H_p_ref` is `radius` [m] from the leg's virtual foothold
/// `H_p_vf`. On rough terrain the gait clock waits for late touch-downs, the stance lasts
/// longer and a sweep that went on would stretch the leg into its joint limits.
inline Vec2 boundStanceSweep(const Vec2& H_v_feet, const Vec2& H_p_ref, const Vec2& H_p_vf,
                             Scalar radius) {
  const Vec2 off = H_p_ref - H_p_vf;
  const Scalar n2 = off.squaredNorm();
  const Scalar outward = H_v_feet.dot(off);
  if (n2 > radius * radius && outward > 0) return H_v_feet - off * (outward / n2);
  return H_v_feet;
}

/// |pitch| [rad] of the terrain along x of H, from its unit normal `H_n` (in H), either
/// sign (uphill or downhill along the heading).
inline Scalar terrainPitchAlongX(const Vec3& H_n) {
  return std::atan2(std::abs(H_n.x()), std::fmax(H_n.z(), Scalar(1e-3)));
}

/// Share in [0, 1] of `x` through the band [low, high] (0 below, 1 above), the form of the
/// params' *_low / *_high pairs; 0 when the band is off (high <= low).
inline Scalar bandShare(Scalar x, Scalar low, Scalar high) {
  return high > low ? std::fmin(Scalar(1), std::fmax(Scalar(0), (x - low) / (high - low)))
                    : Scalar(0);
}

/// How far an inclination `abs_pitch` [rad] is past `start` [rad] (0 below it): the slope
/// posture of issue 8 (params.hpp slope_*) acts on this excess only, so flat ground and
/// inclinations below each key's start keep the posture they had.
inline Scalar slopeExcess(Scalar abs_pitch, Scalar start) {
  return std::fmax(Scalar(0), abs_pitch - start);
}

/// Trunk pitch reference [rad] on an estimated terrain pitch `terrain_pitch` (in H, §4.6):
/// `alignment` x the terrain pitch, moved towards level by `relief` x its excess past
/// `start` (slope posture, params.hpp slope_pitch_relief). Returns alignment x pitch for
/// relief 0.
inline Scalar slopeTrunkPitch(Scalar terrain_pitch, Scalar alignment, Scalar relief, Scalar start) {
  const Scalar r = relief * slopeExcess(std::abs(terrain_pitch), start);
  return alignment * terrain_pitch - std::copysign(r, terrain_pitch);
}

}  // namespace wbc
