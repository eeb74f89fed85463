// codegen — the quadruped tree that wbc-codegen reads out of a URDF.
//
// Host only (urdfdom, Eigen, std). The URDF is reduced to 13 rigid bodies:
// the base (root link plus every link fixed to it) and, per leg LF, RF, LH, RH,
// the HAA, HFE and KFE bodies (each the child link of a revolute joint plus
// every link fixed below it, e.g. foot frames). All quantities are in SI units.
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace wbc::codegen {

/// A fatal problem with the input. `what()` is the full one-line message
/// (file name and offending element included).
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One rigid body after merging fixed joints. Frames: the body frame is the
/// URDF frame of its first (non-fixed-joint) link.
struct Body {
  std::string link;                                 ///< URDF link that owns the body frame
  std::vector<std::string> merged;                  ///< links fixed to it (incl. `link`)
  double mass = 0.0;                                ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();    ///< centre of mass in the body frame [m]
  Eigen::Matrix3d I_com = Eigen::Matrix3d::Zero();  ///< inertia about com, body axes [kg m^2]
  // Joint from the parent body (unused for the base).
  std::string joint;                                    ///< URDF joint name
  bool continuous = false;                              ///< URDF "continuous" (no position limits)
  Eigen::Matrix3d P_R_J = Eigen::Matrix3d::Identity();  ///< body frame at q=0 in parent body axes
  Eigen::Vector3d P_p_J = Eigen::Vector3d::Zero();  ///< joint origin in the parent body frame [m]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit joint axis in the body frame
  double q_min = 0.0, q_max = 0.0;                  ///< [rad]; +-inf for continuous joints
  double effort = 0.0;                              ///< [N m]
  double velocity = 0.0;                            ///< [rad/s]
};

/// The reduced model: bodies[0] is the base, bodies[1 + 3 * leg + j] is joint
/// j (HAA, HFE, KFE) of leg `leg` (LF, RF, LH, RH).
struct QuadrupedModel {
  std::string file;        ///< URDF path as given
  std::string robot_name;  ///< <robot name=...>
  std::array<Body, 13> bodies;
  std::array<std::string, 4> feet;              ///< foot link names, LF..RH
  std::array<Eigen::Vector3d, 4> foot_in_body;  ///< foot frame origin in its KFE body frame [m]
  std::vector<std::string> warnings;            ///< non-fatal findings (already worded)
  double gravity = 9.81;                        ///< [m/s^2]

  double totalMass() const;
};

struct LoadOptions {
  std::array<std::string, 4> feet;  ///< empty strings: detect the 4 leaf links
  bool strict = false;              ///< warnings become errors
};

/// Parses and validates `path`. Throws ModelError with one clear message.
QuadrupedModel loadQuadruped(const std::string& path, const LoadOptions& opt);

/// Rotation about unit `axis` by `q` (exact for coordinate axes).
Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double q);

}  // namespace wbc::codegen
