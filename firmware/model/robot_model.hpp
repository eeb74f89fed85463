// firmware/model — the contract between generated robot code and the firmware.
//
// Room: firmware core. wbc-codegen (codegen/) emits, per robot, functions that
// fill these structs with fully unrolled, fixed-size code; the controller only
// ever sees this header. Nothing here allocates.
//
// State convention (paper §2.4.1, DESIGN.md): base position and base linear
// velocity are zero by construction (W is re-attached to the base origin every
// tick), so the model input is the base orientation, the joint angles, the base
// angular velocity and the joint rates. Generalized velocity ordering:
//   v = (W_v_B [0..2], W_omega_B [3..5], qd [6..17]),  W_v_B = 0.
// Columns of every Jacobian follow the same ordering (3 linear, 3 angular, 12 joints).
#pragma once

#include "common/types.hpp"

namespace wbc {

/// Inputs of the generated model. Units: rad, rad/s.
struct ModelInput {
  Quat W_q_B = Quat::Identity();  ///< base orientation, B -> W
  VecJ q = VecJ::Zero();          ///< joint angles [rad]
  Vec3 W_omega_B = Vec3::Zero();  ///< base angular velocity in W [rad/s]
  VecJ qd = VecJ::Zero();         ///< joint rates [rad/s]
};

/// Kinematics only (cheap): what estimation, CLIK and contact detection need.
struct ModelKinematics {
  Mat3 W_R_B = Mat3::Identity();  ///< base orientation as a rotation matrix
  std::array<Vec3, kNFeet> B_p_foot =
      zeroArray<Vec3, kNFeet>();  ///< foot positions in B, from the base origin [m]
  std::array<Vec3, kNFeet> W_p_foot =
      zeroArray<Vec3, kNFeet>();  ///< foot positions in W (= W_R_B * B_p_foot) [m]
  std::array<Vec3, kNFeet> B_p_hip = zeroArray<Vec3, kNFeet>();  ///< HAA joint origins in B [m]
  std::array<Vec3, kNFeet> W_p_hip = zeroArray<Vec3, kNFeet>();  ///< HAA joint origins in W [m]
  std::array<Mat3, kNFeet> B_J_leg =
      zeroArray<Mat3, kNFeet>();  ///< d(B_p_foot)/d(q_leg), 3x3 leg Jacobian in B [m/rad]
};

/// Full model: kinematics + Jacobians + dynamics at (q, v).
struct ModelDynamics {
  std::array<Mat3V, kNFeet> W_J_foot =
      zeroArray<Mat3V, kNFeet>();      ///< foot linear-velocity Jacobians in W (3x18)
  Mat3V W_J_base_ang = Mat3V::Zero();  ///< base angular-velocity Jacobian in W (3x18)
  std::array<Vec3, kNFeet> W_Jdv_foot =
      zeroArray<Vec3, kNFeet>();  ///< Jdot*v of each foot in W [m/s^2]
  MatV M = MatV::Zero();          ///< joint-space inertia (CRBA) [kg, kg m, kg m^2]
  VecV h = VecV::Zero();          ///< gravity + Coriolis/centrifugal (RNEA, qdd=0) [N, N m]
  VecV g = VecV::Zero();          ///< gravity alone (RNEA, v=0, qdd=0) [N, N m]
};

/// Compile-time facts about one robot (emitted as constexpr data).
struct RobotConstants {
  const char* name;                            ///< robot name (e.g. "hyq")
  std::array<const char*, kNj> joint_names;    ///< URDF joint names, LF..RH, HAA..KFE
  std::array<const char*, kNFeet> foot_names;  ///< URDF foot link names
  std::array<Scalar, kNj> q_min;               ///< joint lower limits [rad]
  std::array<Scalar, kNj> q_max;               ///< joint upper limits [rad]
  std::array<Scalar, kNj> qd_max;              ///< joint velocity limits [rad/s]
  std::array<Scalar, kNj> tau_max;             ///< joint effort limits [N m]
  Scalar total_mass;                           ///< whole robot [kg]
  Scalar base_mass;                            ///< base body incl. fixed children [kg]
  Scalar gravity;                              ///< magnitude of gravity used [m/s^2], along -z of W
};

/// One generated robot: constants + function pointers (no virtual dispatch, no heap).
struct RobotModel {
  const RobotConstants* constants;
  /// Fills `out` (rotation, foot and hip positions, leg Jacobians).
  void (*kinematics)(const ModelInput& in, ModelKinematics& out);
  /// Fills `kin` and `dyn` in one pass (shares the forward kinematics).
  void (*dynamics)(const ModelInput& in, ModelKinematics& kin, ModelDynamics& dyn);
};

}  // namespace wbc
