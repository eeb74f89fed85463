// firmware/wbc — stack S1 without its equality block: eq. 4's base rows solved for the
// base accelerations (issue 7).
//
// Room: firmware core (tick path). Fixed-size, no heap, no exceptions.
//
// Eq. 4 (the 6 unactuated rows of eq. 3) reads  M_bb a_b + [M_bj  -J_c,b^T] y = -h_b  with
// x = [a_b (6); y], y = [joint qdd (12); F (12)]. M_bb, the composite inertia of the whole
// robot about the base, is symmetric positive definite, so the rows fix the base
// accelerations as an affine function of y:
//   a_b = T y + t,   T = -M_bb^-1 [M_bj  -J_c,b^T],   t = -M_bb^-1 h_b.
// Substituting it turns S1 (eq. 15) into an equality-free QP in y with the same optimum:
// cost [T; I]^T H [T; I], every inequality row c^T x = (c_b^T T + c_y^T) y + c_b^T t, and the
// base-acceleration bounds of eq. 12 become 6 general rows T y in [lb_b - t, ub_b - t]. The
// active-set solver then works on 24 instead of 30 variables, with no equality rows to
// enter on every tick (measured: tests/timing/README.md
// "Session 6: S1 without its equality block").
#pragma once

#include "qp/qp_shapes.hpp"
#include "wbc/tasks.hpp"

namespace wbc {

inline constexpr int kNb = kNeqDyn;    ///< base accelerations eliminated (6)
inline constexpr int kNy = kNx - kNb;  ///< variables left (24)
static_assert(kNy == qp::kS1rVars, "the reduced S1 shape must match the elimination");

/// The affine map a_b = T y + t of eq. 4 (header comment) and the cost's constant part.
struct BaseElimination {
  Eigen::Matrix<qp::Real, kNb, kNy> T =
      Eigen::Matrix<qp::Real, kNb, kNy>::Zero();  ///< [1/s^2 per unit of y]
  Eigen::Matrix<qp::Real, kNb, 1> t =
      Eigen::Matrix<qp::Real, kNb, 1>::Zero();  ///< [m/s^2, rad/s^2]
  qp::Real objective_offset = 0;  ///< 1/2 t^T H_bb t + f_b^T t, so objectives match S1's
  int n_ineq_x = 0;               ///< S1 inequality rows; the base-bound rows follow them
};

/// Builds the equality-free problem `py` from S1's `px` (its first kNeqDyn equality rows
/// are eq. 4, and it has no others). Returns false, leaving `py` unusable, if M_bb (the
/// first 6 columns of those rows) is not positive definite or px is not of that form.
bool eliminateBase(const qp::S1Problem& px, qp::S1rProblem& py, BaseElimination& e);

/// x = [T y + t; y].
void recoverX(const BaseElimination& e, const Eigen::Matrix<qp::Real, kNy, 1>& y,
              Eigen::Matrix<qp::Real, kNx, 1>& x);

}  // namespace wbc
