#pragma once
// firmware/gait: the joint ranges the controller plans and brakes within (issue 8,
// tests/suite/README.md "The straight-knee guard"). Computed once, at configure time, from
// the generated model; nothing here runs on the tick.

#include <array>

#include "model/robot_model.hpp"

namespace wbc {

/// The URDF joint ranges, with each knee kept `knee_margin` on its nominal side of the
/// straight leg wherever the URDF's knee range includes that singularity [rad]; a knee
/// whose URDF stop is short of straight keeps the URDF's range, whatever the margin.
/// Used for the postural references (WPG, less joint_reference_margin) and the
/// joint-limit-aware eq. 12 box of the QP; the safety's joint-limit check keeps the URDF's.
struct JointRange {
  VecJ q_min = VecJ::Zero();  ///< [rad]
  VecJ q_max = VecJ::Zero();  ///< [rad]
  /// Knee angle of the straight leg within half a turn of q_nominal's knee, inside the URDF
  /// range, per leg (valid where knee_guarded) [rad].
  std::array<Scalar, kNFeet> knee_straight{};
  std::array<bool, kNFeet> knee_guarded{};  ///< the guard tightened this knee's range
};

/// Where the leg `leg` is straight: the knee angle, searched from q_nominal's knee towards
/// `dir` (+1 up, -1 down) within [q_lo, q_hi] and at most pi from it, at which
/// det(B_J_leg) first changes sign (the hip joints at q_nominal; the knee's straight angle
/// does not depend on them) with the hip-to-foot distance longer than at q_nominal. Steps
/// of 5 mrad, the last on the search's end, then bisection to
/// about 1e-6 rad. false: no straight leg in the range (the URDF's knee stop keeps the leg
/// off it), the first sign change towards `dir` is another singular posture (the leg
/// shorter than nominal: the foot near the hip), or q_nominal's knee is outside the range
/// or singular.
bool findStraightKnee(const RobotModel& model, const VecJ& q_nominal, int leg, int dir, Scalar q_lo,
                      Scalar q_hi, Scalar& knee_straight);

/// The ranges above for `model` at `q_nominal`; knee_margin <= 0 gives the URDF's [rad]. A
/// continuous knee (a range over a turn) is cut on both sides of the nominal knee: the
/// straight leg recurs a turn away.
JointRange controlJointRange(const RobotModel& model, const VecJ& q_nominal, Scalar knee_margin);

}  // namespace wbc
