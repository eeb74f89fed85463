#include "gait/joint_range.hpp"

#include <cmath>

namespace wbc {

namespace {

/// Leg `leg` with its knee at `knee` (the other joints at `q`): det(B_J_leg) [m^3/rad^3]
/// and the distance from its hip (HAA origin) to its foot [m].
void legAt(const RobotModel& model, const VecJ& q, int leg, Scalar knee, Scalar& det,
           Scalar& length) {
  ModelInput in;
  in.q = q;
  in.q[3 * leg + 2] = knee;
  ModelKinematics k;
  model.kinematics(in, k);
  const auto l = static_cast<std::size_t>(leg);
  det = k.B_J_leg[l].determinant();
  length = (k.B_p_foot[l] - k.B_p_hip[l]).norm();
}

Scalar legDet(const RobotModel& model, const VecJ& q, int leg, Scalar knee) {
  Scalar det = 0, length = 0;
  legAt(model, q, leg, knee, det, length);
  return det;
}

}  // namespace

bool findStraightKnee(const RobotModel& model, const VecJ& q_nominal, int leg, int dir, Scalar q_lo,
                      Scalar q_hi, Scalar& knee_straight) {
  constexpr Scalar kStep = Scalar(0.005);  // [rad]
  constexpr Scalar kPi = Scalar(3.14159265358979);
  const Scalar q0 = q_nominal[3 * leg + 2];
  if (!(q0 >= q_lo && q0 <= q_hi)) return false;  // a nominal knee outside its range: not ours
  Scalar d0 = 0, length0 = 0;
  legAt(model, q_nominal, leg, q0, d0, length0);
  if (!(std::abs(d0) > 0)) return false;  // q_nominal itself singular: nothing to keep
  // The search ends at the range's end, or half a turn from the nominal knee; its last step
  // lands on the end itself.
  const Scalar end = dir > 0 ? std::fmin(q_hi, q0 + kPi) : std::fmax(q_lo, q0 - kPi);
  const int steps = static_cast<int>(std::ceil(std::abs(end - q0) / kStep));
  Scalar a = q0;  // last angle on the nominal side
  for (int n = 1; n <= steps; ++n) {
    const Scalar b = n == steps ? end : q0 + static_cast<Scalar>(dir * n) * kStep;
    if (legDet(model, q_nominal, leg, b) * d0 > 0) {
      a = b;
      continue;
    }
    // Sign change in (a, b]: bisect to about 1e-6 rad.
    Scalar lo = a, hi = b;
    for (int it = 0; it < 13; ++it) {
      const Scalar mid = Scalar(0.5) * (lo + hi);
      if (legDet(model, q_nominal, leg, mid) * d0 > 0)
        lo = mid;
      else
        hi = mid;
    }
    // Not every sign change is the straight leg: with the knee folded back the foot passes
    // near the hip (our ANYmal's knees at -2.57 rad, inside its URDF range), the leg shorter
    // than nominal. The straight leg is longer.
    Scalar det = 0, length = 0;
    legAt(model, q_nominal, leg, Scalar(0.5) * (lo + hi), det, length);
    if (!(length > length0)) return false;
    knee_straight = Scalar(0.5) * (lo + hi);
    return true;
  }
  return false;
}

JointRange controlJointRange(const RobotModel& model, const VecJ& q_nominal, Scalar knee_margin) {
  constexpr Scalar kTwoPi = Scalar(6.28318530717959);
  const RobotConstants& rc = *model.constants;
  JointRange r;
  for (int j = 0; j < kNj; ++j) {
    r.q_min[j] = rc.q_min[static_cast<std::size_t>(j)];
    r.q_max[j] = rc.q_max[static_cast<std::size_t>(j)];
  }
  if (!(knee_margin > 0)) return r;
  for (int i = 0; i < kNFeet; ++i) {
    const int kj = 3 * i + 2;
    const auto li = static_cast<std::size_t>(i);
    // A knee bends one way from straight; the nominal posture says which. The straight leg
    // recurs every turn, so a knee range over a turn wide (a continuous joint: the
    // published ANYmal B's +-9.42 rad) meets it on the other side too, at straight -+ 2 pi:
    // the range is cut on both sides, and the nominal knee stays inside it.
    for (int dir = -1; dir <= 1; dir += 2) {
      Scalar straight = 0;
      if (!findStraightKnee(model, q_nominal, i, dir, r.q_min[kj], r.q_max[kj], straight)) continue;
      const Scalar near = straight - static_cast<Scalar>(dir) * knee_margin;  // this side's bound
      const Scalar far = straight - static_cast<Scalar>(dir) * (kTwoPi - knee_margin);
      const Scalar hi = dir > 0 ? near : far, lo = dir > 0 ? far : near;
      r.q_max[kj] = std::fmax(q_nominal[kj], std::fmin(r.q_max[kj], hi));
      r.q_min[kj] = std::fmin(q_nominal[kj], std::fmax(r.q_min[kj], lo));
      r.knee_straight[li] = straight;
      r.knee_guarded[li] = true;
      break;  // within half a turn of the nominal knee, the straight leg is on one side only
    }
  }
  return r;
}

}  // namespace wbc
