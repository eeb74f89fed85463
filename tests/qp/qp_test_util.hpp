// tests/qp — shared helpers: random QP generator, an independent KKT checker (does not
// use any solver internals, only the returned x and multipliers), and the ALGLIB reference.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "qp/io/qp_io.hpp"
#include "qp/qp_solver.hpp"

namespace wbc::qp::test {

/// Independent KKT measures of (x, y) for a DenseQp (same sign convention as the solver:
/// H x + f + A_eq^T y_eq + C^T y_ineq + y_bound = 0; y > 0 at an active upper side).
struct Kkt {
  double stationarity = 0;     ///< ||grad L||_inf / max(1, ||Hx||, ||f||, ||A^T y||)
  double primal = 0;           ///< max violation / max(1, |bound|, sum |a_j x_j|)
  double dual_sign = 0;        ///< max wrong-sign multiplier / max(1, ||y||)
  double complementarity = 0;  ///< max |y| * slack / (max(1,|y|) * scale)
  double objective = 0;
  double worst() const {
    return std::max(std::max(stationarity, primal), std::max(dual_sign, complementarity));
  }
};

Kkt checkKkt(const io::DenseQp& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& y_eq,
             const Eigen::VectorXd& y_ineq, const Eigen::VectorXd& y_bound);

/// Options for random strictly convex QPs with a known feasible point.
struct RandomQpOptions {
  int n = 10, n_eq = 2, n_ineq = 8;
  double frac_bounded = 0.7;    ///< share of variables with finite bounds
  double frac_fixed = 0.0;      ///< share of variables fixed (lb = ub)
  double frac_one_sided = 0.3;  ///< share of rows with one infinite side
  double cond_exp = 2.0;        ///< eigenvalues of H in [1, 10^cond_exp]
};
io::DenseQp randomQp(std::mt19937_64& rng, const RandomQpOptions& o);

/// The task data behind an S1 instance, for building the S3 cascade (eq. 13/14).
struct S1Tasks {
  std::vector<Eigen::Matrix<double, 18, 1>> contact_rows;  ///< rows of J_c (stance feet)
  std::vector<double> contact_ref;                         ///< -Jdot v per row
  Eigen::Matrix<double, 3, 18> Ja = Eigen::Matrix<double, 3, 18>::Zero();
  Eigen::Vector3d a_ref = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 12, 1> posture_ref = Eigen::Matrix<double, 12, 1>::Zero();
};
/// S1-shaped (HyQ-like) instance: x = (qdd [18], F [12]). See s1_generator.cpp.
struct S1State {
  double t = 0;  ///< sequence time [s], drives the smooth variation
  std::array<bool, 4> stance{true, true, true, true};
};
io::DenseQp s1Qp(std::mt19937_64& rng, const S1State& state, unsigned model_seed = 7,
                 S1Tasks* tasks = nullptr);
/// Contact schedule of the 1 kHz sequences at tick k (trot or four-feet stand).
S1State s1Schedule(bool trot, int k);
/// The S1 QP (eq. 4, 7-12, 15) from model quantities: M, h (18), foot Jacobians in W
/// (3x18 each), base angular Jacobian, Jdot*v per foot.
io::DenseQp assembleS1(const Eigen::Matrix<double, 18, 18>& M,
                       const Eigen::Matrix<double, 18, 1>& h,
                       const std::array<Eigen::Matrix<double, 3, 18>, 4>& Jc,
                       const Eigen::Matrix<double, 3, 18>& Ja,
                       const std::array<Eigen::Vector3d, 4>& Jdv, const S1State& s,
                       std::mt19937_64& rng, S1Tasks* tasks = nullptr);
/// Same, from the generated HyQ model (wbc_model_hyq) at a perturbed nominal state.
/// Only when WBC_QP_HAVE_HYQ (tests/qp/s1_hyq.cpp).
io::DenseQp s1QpHyq(std::mt19937_64& rng, const S1State& state, S1Tasks* tasks = nullptr);
std::vector<io::DenseQp> s1SequenceHyq(bool trot, int ticks, unsigned seed = 1);
/// 1000-tick (1 kHz) sequence; trot alternates diagonal pairs every `period_ticks`,
/// stand keeps four feet down. Deterministic.
std::vector<io::DenseQp> s1Sequence(bool trot, int ticks, unsigned seed = 1);

/// ALGLIB dense QP reference solve. algo: "ipm" (DENSE-IPM) or "bleic".
struct AlglibResult {
  bool ok = false;
  int termination = 0;
  Eigen::VectorXd x;
  double objective = 0;
};
AlglibResult solveAlglib(const io::DenseQp& qp, const std::string& algo = "ipm",
                         double eps = 1e-12);

double objectiveOf(const io::DenseQp& qp, const Eigen::VectorXd& x);

/// Solve a DenseQp with a fixed-size solver and check its KKT conditions independently.
template <int N, int E, int I>
struct Solved {
  Result<N, E, I> res;
  Kkt kkt;
  bool fits = false;
};

template <int N, int E, int I>
Solved<N, E, I> solveDense(const io::DenseQp& qp, Workspace<N, E, I>& ws,
                           const Settings& st = Settings{}) {
  Problem<N, E, I> p;
  Solved<N, E, I> out;
  out.fits = io::toProblem(qp, p);
  if (!out.fits) return out;
  solve(p, st, ws, out.res);
  const Eigen::VectorXd x = out.res.x.head(qp.n), ye = out.res.y_eq.head(qp.n_eq),
                        yi = out.res.y_ineq.head(qp.n_ineq), yb = out.res.y_bound.head(qp.n);
  out.kkt = checkKkt(qp, x, ye, yi, yb);
  return out;
}

/// Small dense QP builder for hand-made cases.
inline io::DenseQp emptyQp(int n, int n_eq = 0, int n_ineq = 0) {
  io::DenseQp qp;
  qp.n = n;
  qp.n_eq = n_eq;
  qp.n_ineq = n_ineq;
  qp.H.assign(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) qp.H[i * n + i] = 1.0;
  qp.f.assign(n, 0.0);
  qp.A_eq.assign(static_cast<size_t>(n_eq) * n, 0.0);
  qp.b_eq.assign(n_eq, 0.0);
  qp.C.assign(static_cast<size_t>(n_ineq) * n, 0.0);
  qp.c_lo.assign(n_ineq, -INFINITY);
  qp.c_hi.assign(n_ineq, INFINITY);
  qp.lb.assign(n, -INFINITY);
  qp.ub.assign(n, INFINITY);
  return qp;
}

}  // namespace wbc::qp::test
