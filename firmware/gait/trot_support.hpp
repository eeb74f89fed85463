// firmware/gait — the trot's next support line (issue 8, helper C session 5; not in the paper).
//
// Room: firmware core (tick path). Header-only pure functions, no heap, no exceptions.
// Each two-feet stance of a trot is an inverted pendulum across its diagonal: the contact
// forces have no moment about the support line, so once a diagonal has lifted off the
// base's offset from the line of the other one can only grow (tests/suite/README.md "Rough-terrain
// trot timing"). A trot with a four-feet phase (rough_trot_duty > 0.5) can still move the base
// while all four feet are down; these functions give the offset to remove then, from leg
// kinematics only (feet in H from the base origin, eq. 16; no ground truth, no base
// position estimate). Frames: H is W rotated by the base yaw, origin at the base.
#pragma once

#include <array>
#include <cmath>

#include "common/types.hpp"

namespace wbc {

/// Vector [m] from the point `H_c` to its projection on the line through `H_a` and `H_b`
/// (xy of H). Zero if the two points coincide (no line).
inline Vec2 offsetToLine(const Vec2& H_c, const Vec2& H_a, const Vec2& H_b) {
  const Vec2 u = H_b - H_a;
  const Scalar n2 = u.squaredNorm();
  if (!(n2 > Scalar(1e-8))) return Vec2::Zero();
  const Vec2 r = H_c - H_a;
  return (H_a + u * (r.dot(u) / n2)) - H_c;
}

/// In a trot's four-feet phase: the vector [m, H xy] from where the CoM will be in the
/// middle of the next swing, if the base moves on at `H_v_des` [m/s], to the line through
/// the feet of the diagonal that will then carry the robot (the pair lifting off later).
/// `H_c` is the CoM's place relative to the base origin (a model constant rotated into
/// H) [m], `H_p_foot` the measured feet from the base origin in H [m], `time_to_liftoff`
/// the scheduler's [s] (< 0: swinging), `T_sw` the next swing's duration [s]. Returns
/// false (and zero) unless all four feet are down and a lift-off is scheduled; then
/// `support_leg`, if given, is the first leg (LF 0 / RF 1) of the next support diagonal
/// (RF-LH or LF-RH). On flat
/// ground with symmetric footholds the offset is near zero: the nominal trot crosses its
/// support line in the middle of the swing.
inline bool trotNextSupportOffset(const std::array<Vec3, kNFeet>& H_p_foot,
                                  const std::array<bool, kNFeet>& stance,
                                  const std::array<Scalar, kNFeet>& time_to_liftoff,
                                  const Vec2& H_c, const Vec2& H_v_des, Scalar T_sw, Vec2& H_offset,
                                  int* support_leg = nullptr) {
  H_offset = Vec2::Zero();
  for (int i = 0; i < kNFeet; ++i)
    if (!stance[i] || time_to_liftoff[i] < 0) return false;
  // Diagonals: LF-RH (0, 3) and RF-LH (1, 2). The pair lifting first swings next; the
  // other one is the next support.
  const Scalar t_a = std::fmin(time_to_liftoff[0], time_to_liftoff[3]);
  const Scalar t_b = std::fmin(time_to_liftoff[1], time_to_liftoff[2]);
  const bool a_lifts = t_a <= t_b;
  const int s0 = a_lifts ? 1 : 0;
  const int s1 = a_lifts ? 2 : 3;
  if (support_leg != nullptr) *support_leg = s0;
  const Scalar t_mid = std::fmin(t_a, t_b) + T_sw / 2;
  H_offset = offsetToLine(H_c + H_v_des * t_mid, H_p_foot[s0].head<2>(), H_p_foot[s1].head<2>());
  return true;
}

/// `v` shortened by the dead band `deadband` [m] and then limited to length `max` [m]
/// (max <= 0: unlimited); zero inside the dead band.
inline Vec2 deadbandAndBound(const Vec2& v, Scalar deadband, Scalar max) {
  const Scalar n = v.norm();
  if (!(n > deadband) || !(n > 0)) return Vec2::Zero();
  Scalar len = n - deadband;
  if (max > 0) len = std::fmin(len, max);
  return v * (len / n);
}

}  // namespace wbc
