// firmware/common — small rotation helpers used by estimation, gait and WBC.
//
// Room: firmware core (tick path). Header-only, no heap, no exceptions.
// Euler angles are roll-pitch-yaw about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include <cmath>

#include "common/types.hpp"

namespace wbc {

/// Rotation about z by `yaw` [rad].
inline Mat3 rotZ(Scalar yaw) {
  const Scalar c = std::cos(yaw), s = std::sin(yaw);
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

/// R = Rz(yaw) Ry(pitch) Rx(roll).
inline Mat3 rotRpy(Scalar roll, Scalar pitch, Scalar yaw) {
  const Scalar cr = std::cos(roll), sr = std::sin(roll);
  const Scalar cp = std::cos(pitch), sp = std::sin(pitch);
  const Scalar cy = std::cos(yaw), sy = std::sin(yaw);
  Mat3 R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

/// Angular velocity in W [rad/s] of R = Rz(yaw) Ry(pitch) Rx(roll) (rotRpy) when the angles
/// change at (roll_rate, pitch_rate, yaw_rate) [rad/s]:
///   W_omega = yaw_rate z + Rz(yaw) (pitch_rate y + Ry(pitch) roll_rate x).
inline Vec3 omegaFromRpyRates(Scalar pitch, Scalar yaw, Scalar roll_rate, Scalar pitch_rate,
                              Scalar yaw_rate) {
  const Scalar cp = std::cos(pitch), sp = std::sin(pitch);
  const Scalar cy = std::cos(yaw), sy = std::sin(yaw);
  return Vec3(cy * cp * roll_rate - sy * pitch_rate, sy * cp * roll_rate + cy * pitch_rate,
              -sp * roll_rate + yaw_rate);
}

/// (roll, pitch, yaw) [rad] of R = Rz(yaw) Ry(pitch) Rx(roll); pitch in [-pi/2, pi/2].
inline Vec3 rpyFromRotation(const Mat3& R) {
  const Scalar pitch = std::asin(std::fmax(Scalar(-1), std::fmin(Scalar(1), -R(2, 0))));
  const Scalar roll = std::atan2(R(2, 1), R(2, 2));
  const Scalar yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(roll, pitch, yaw);
}

/// Yaw [rad] of the horizontal frame H of a base orientation W_R_B: the heading
/// of the base x axis projected on the ground plane (paper Fig. 1).
inline Scalar headingYaw(const Mat3& W_R_B) { return std::atan2(W_R_B(1, 0), W_R_B(0, 0)); }

/// Orientation error of paper footnote 8 (Yuan 1988):
///   alpha_e = q_a * conj(q_d) = [eta_a eta_d + eps_a.eps_d,
///                                eta_d eps_a - eta_a eps_d - eps_a x eps_d],
///   e_o = 2 acos(eta_e) eps_e / |eps_e|   (axis-angle of the error, in W) [rad].
/// The shorter of the two equivalent rotations is returned (eta_e >= 0).
inline Vec3 quaternionError(const Quat& q_actual, const Quat& q_desired) {
  const Scalar eta_a = q_actual.w(), eta_d = q_desired.w();
  const Vec3 eps_a = q_actual.vec(), eps_d = q_desired.vec();
  Scalar eta_e = eta_a * eta_d + eps_a.dot(eps_d);
  Vec3 eps_e = eta_d * eps_a - eta_a * eps_d - eps_a.cross(eps_d);
  if (eta_e < 0) {  // q and -q are the same rotation: take the short way round
    eta_e = -eta_e;
    eps_e = -eps_e;
  }
  const Scalar n = eps_e.norm();
  if (n < Scalar(1e-12)) return Scalar(2) * eps_e;  // small-angle limit of 2 acos(eta) eps/|eps|
  return Scalar(2) * std::acos(std::fmin(eta_e, Scalar(1))) * eps_e / n;
}

/// Wraps an angle to (-pi, pi] [rad].
inline Scalar wrapAngle(Scalar a) {
  constexpr Scalar kPi = Scalar(3.14159265358979323846);
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

}  // namespace wbc
