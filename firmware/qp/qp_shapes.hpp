// firmware/qp — the QP shapes of the controller's stacks (paper eq. 13-15).
#pragma once

#include "qp/qp_solver.hpp"

namespace wbc::qp {

inline constexpr int kS1Vars = 30;           ///< 18 joint accelerations + 12 contact forces
inline constexpr int kS1MaxEq = 6;           ///< floating-base dynamics rows (eq. 4)
inline constexpr int kS1MaxIneq = 16 + 12;   ///< 4 friction rows per foot (eq. 10) + 12 torque rows
inline constexpr int kS3MaxEq = 6 + 12 + 3;  ///< eq. 4 + contact (12) + orientation (3) priorities

using S1Problem = Problem<kS1Vars, kS1MaxEq, kS1MaxIneq>;
using S1Workspace = Workspace<kS1Vars, kS1MaxEq, kS1MaxIneq>;
using S1Result = Result<kS1Vars, kS1MaxEq, kS1MaxIneq>;
/// S1 as solved (firmware/wbc/base_elimination.hpp): eq. 4's 6 base rows solved for the 6
/// base accelerations, which leaves 24 variables [joint qdd (12); F (12)], no equality and
/// the base-acceleration bounds (eq. 12) as 6 more inequality rows.
inline constexpr int kS1rVars = kS1Vars - kS1MaxEq;        ///< 24
inline constexpr int kS1rMaxIneq = kS1MaxIneq + kS1MaxEq;  ///< 34
using S1rProblem = Problem<kS1rVars, 0, kS1rMaxIneq>;
using S1rWorkspace = Workspace<kS1rVars, 0, kS1rMaxIneq>;
using S1rResult = Result<kS1rVars, 0, kS1rMaxIneq>;
using S3Problem = Problem<kS1Vars, kS3MaxEq, kS1MaxIneq>;
using S3Workspace = Workspace<kS1Vars, kS3MaxEq, kS1MaxIneq>;
using S3Result = Result<kS1Vars, kS3MaxEq, kS1MaxIneq>;

}  // namespace wbc::qp
