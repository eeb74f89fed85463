// firmware/qp — fixed-size dense active-set QP solver (issue 3).
//
// Room: firmware core (reached by the 1 kHz tick). Eigen fixed-size storage + std only;
// no heap, no exceptions, no RTTI, no Eigen::Dynamic storage. Everything is sized by
// template parameters; the caller owns every struct (DAQP api.h style:
// problem / settings / workspace / result).
//
// Problem (paper eq. 13 / 15, one level of the iHQP cascade):
//
//   min  1/2 x^T H x + f^T x
//   s.t. A_eq x = b_eq                 (n_eq <= MaxEq rows; may be dependent: S3 cascade)
//        c_lo <= C x <= c_hi           (n_ineq <= MaxIneq two-sided rows, +-inf allowed)
//        lb <= x <= ub                 (simple bounds; lb == ub fixes a variable)
//
// For stack S1 on HyQ: x = (qdd [18], F_c [12]), A_eq = first six rows of eq. 3 (eq. 4),
// C = friction pyramids (eq. 10, 4 rows per stance foot) and, when enabled, the 12 torque
// rows (actuated rows of eq. 3, an addition), bounds = eq. 11 / 12 (Table 2);
// swing-foot forces are fixed at 0 with lb = ub = 0.
//
// ALGORITHM — Goldfarb–Idnani (GI) dual active-set method, with the problem's structure
// exploited. Why GI:
//  * H is strictly convex by construction (lambda = 1e-6 regulariser, eq. 13), so the
//    unconstrained minimiser is a dual-feasible start and no phase-1 is needed; the
//    dual method is finite and reports infeasibility exactly when a violated constraint
//    is linearly dependent on the active ones with no droppable inequality (GI 1983,
//    Step 2(c)), so an infeasible QP terminates in at most |active| + 1 steps.
//  * It works on the factorisation J = L^-T Q, R (L L^T = H, L^-1 N_A = Q [R; 0]) updated
//    by orthogonal transformations only (Powell 1985 numerically stable variant, the
//    structure of quadprog / eiquadprog); the ill-conditioning of H (cond ~ 1e12
//    from the 1e-6 force regulariser) enters once, through L, and is not squared as in
//    the Schur complement A H^-1 A^T of range-space dual methods (DAQP forms M = A R^-1
//    for *all* rows each time H changes — 80 % of its time on this problem, issue 3).
//  * Cost per step is O(n^2) with n = 30 and typically 6 eq + <= 10 active rows at S1.
// Structure exploited:
//  * Fixed variables (lb == ub, e.g. swing-foot forces) are eliminated before
//    factorising: trot S1 has 24 free variables, not 30. Rows left with no free
//    variables are checked once and dropped.
//  * The trailing diagonal block of H (the force block carries only lambda * I) is
//    detected; the Cholesky factor U (H = U^T U) is dense only on the leading 18 x 18.
//  * J is never built while it does not pay: J0 = L^-T = U^-1 is applied by triangular
//    solves, and J = J0 T_1 ... T_m is kept as the list of transformations — one
//    Householder reflector per added constraint (instead of qpgen2's n - q Givens
//    rotations) and 2 x 2 rotations per drop. J^T v and J v then cost ~n_dense^2 / 2 +
//    sum 2 (n - i) instead of n^2 each, and adding a constraint needs no n x n update;
//    J is materialised only when the list gets costlier than the explicit matrix.
//  * Simple bounds are bounds (J^T e_k: a row of J once J is explicit).
//  * Sparse rows (friction pyramids, eq. 10: 2 of 30 entries) use their pattern.
//  * Two-sided rows are one constraint with a side; at most one side is active.
//  * The Cholesky factor of the reduced H is kept in the workspace and reused when the
//    caller says H is unchanged (Settings::reuse_factorization) and the fixed set is the same.
//  * Warm start (default on) is a hot start: the previous active inequalities go into
//    the factors directly, one KKT step gives the minimiser on that set, rows with a
//    negative multiplier are dropped until u >= 0 (Engine::hotStart). The result is a
//    GI S-pair, so GI continues with its invariants intact: a wrong guess costs
//    drops, never correctness.
//  * Dependent equality rows (S3 cascade, eq. 13 / 14): an equality whose normal is in
//    the span of the active ones (||J2^T n|| <= dependency_tol ||J^T n||) is dropped if
//    it is satisfied to tolerance, else the problem is reported kInfeasible.
// Never silently wrong: once no constraint is violated, residuals are computed from the
// returned (x, y) on the ORIGINAL problem. If they miss the tolerance, the KKT system of
// the active set is iteratively refined with the same factors (until 100x inside the
// tolerance, at most Settings::refinement_steps, O(n^2) each), inactive rows are
// re-checked (the loop resumes if one is violated) and the check is repeated.
// kOptimal only if
//   primal residual <= primal_tol (relative to each row's scale),
//   dual residual (stationarity + multiplier signs) <= dual_tol,
//   complementarity <= dual_tol;
// otherwise kNumericalFailure.
//
// References:
//  D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly convex
//    quadratic programs", Math. Programming 27 (1983) 1–33.
//  M.J.D. Powell, "On the quadratic programming algorithm of Goldfarb and Idnani",
//    Math. Programming Study 25 (1985) 46–61.
//  B.A. Turlach, A. Weingessel, quadprog (R / Fortran qpgen2); L. Di Gaspero, QuadProg++;
//    eiquadprog (Eigen port) — structure of the add/delete Givens updates.
//  D. Arnström, A. Bemporad, D. Axehill, "A dual active-set solver for embedded quadratic
//    programming using recursive LDL^T updates", IEEE TAC 67(8) 2022 (DAQP) — API style.
//
// Multiplier convention (as OSQP / DAQP): H x + f + A_eq^T y_eq + C^T y_ineq + y_bound = 0,
// y > 0 where the upper side is active, y < 0 where the lower side is active, y = 0 if
// inactive; y_bound of a fixed variable may have either sign.
//
// Arithmetic is always double: cond(H) ~ 1e12 cannot be handled in float, so the solver
// does not follow wbc::Scalar (a float build converts at the call site).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

namespace wbc::qp {

using Real = double;
inline constexpr Real kInf = std::numeric_limits<Real>::infinity();

/// Outcome of solve(). Only kOptimal carries a solution that passed the final KKT check.
enum class Status : std::uint8_t {
  kOptimal = 0,       ///< KKT residuals within tolerance (checked on the original problem)
  kIterationLimit,    ///< Settings::max_iterations reached; x is the last iterate
  kInfeasible,        ///< constraints inconsistent (incl. inconsistent equalities)
  kInvalidInput,      ///< NaN/inf in data, lb > ub, c_lo > c_hi, row count out of range,
                      ///< H not symmetric or not positive definite on the free variables
  kNumericalFailure,  ///< active set found but the refined solution misses the tolerance
  kBudgetReached,     ///< Settings::step_budget GI steps taken, not converged: x is the GI
                      ///< iterate (minimiser on the working set, equalities met), NOT a
                      ///< failure; the working set is kept for the next warm start
};

/// Human-readable status name (string literal, no allocation).
constexpr const char* statusName(Status s) {
  switch (s) {
    case Status::kOptimal:
      return "optimal";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kBudgetReached:
      return "budget_reached";
  }
  return "unknown";
}

/// Solver settings. Defaults are the controller's.
struct Settings {
  int max_iterations = 200;          ///< GI add/drop steps, always enforced (bounded worst case)
  bool warm_start = true;            ///< try the previous active set first
  bool reuse_factorization = false;  ///< caller promises H unchanged since the last solve()
  Real primal_tol = 1e-9;            ///< violation relative to max(1, |bound|, sum_j |a_j x_j|)
  Real dual_tol = 1e-9;              ///< stationarity / sign / complementarity, relative
  Real dependency_tol = 1e-10;       ///< ||J2^T n|| <= tol * ||J^T n||: n is dependent
  int refinement_steps = 2;          ///< KKT iterative refinement steps on the final active set
  /// Per-solve GI step budget [steps], 0 = unbounded (real-time iteration, issue 7). Steps
  /// counted: equality entries, GI additions, partial steps and drops, and each KKT round
  /// of the hot start (its direct re-entries of the previous set take no step and are not
  /// counted). Once the count reaches the budget no further constraint is started (the one
  /// in progress finishes, and one entry after the hot start is always made): the solve
  /// returns kBudgetReached at a GI S-pair and keeps its working set, so the next solve's
  /// hot start continues from it. max_iterations stays the hard failure limit.
  int step_budget = 0;
};

/// Problem data, caller-owned. Only the first n_eq / n_ineq rows are read.
template <int N, int MaxEq, int MaxIneq>
struct Problem {
  static_assert(N > 0 && MaxEq >= 0 && MaxIneq >= 0, "sizes must be non-negative");
  using VecN = Eigen::Matrix<Real, N, 1>;
  Eigen::Matrix<Real, N, N> H =
      Eigen::Matrix<Real, N, N>::Identity();  ///< symmetric PD on free vars
  VecN f = VecN::Zero();
  int n_eq = 0;
  Eigen::Matrix<Real, MaxEq, N> A_eq = Eigen::Matrix<Real, MaxEq, N>::Zero();
  Eigen::Matrix<Real, MaxEq, 1> b_eq = Eigen::Matrix<Real, MaxEq, 1>::Zero();
  int n_ineq = 0;
  Eigen::Matrix<Real, MaxIneq, N> C = Eigen::Matrix<Real, MaxIneq, N>::Zero();
  Eigen::Matrix<Real, MaxIneq, 1> c_lo = Eigen::Matrix<Real, MaxIneq, 1>::Constant(-kInf);
  Eigen::Matrix<Real, MaxIneq, 1> c_hi = Eigen::Matrix<Real, MaxIneq, 1>::Constant(kInf);
  VecN lb = VecN::Constant(-kInf);
  VecN ub = VecN::Constant(kInf);
};

/// Solution and diagnostics.
template <int N, int MaxEq, int MaxIneq>
struct Result {
  Status status = Status::kInvalidInput;
  int iterations = 0;  ///< GI steps (constraint additions + drops)
  Real objective = 0;  ///< 1/2 x^T H x + f^T x at the returned x
  Eigen::Matrix<Real, N, 1> x = Eigen::Matrix<Real, N, 1>::Zero();
  Eigen::Matrix<Real, MaxEq, 1> y_eq = Eigen::Matrix<Real, MaxEq, 1>::Zero();
  Eigen::Matrix<Real, MaxIneq, 1> y_ineq = Eigen::Matrix<Real, MaxIneq, 1>::Zero();
  Eigen::Matrix<Real, N, 1> y_bound = Eigen::Matrix<Real, N, 1>::Zero();
  Real primal_residual = 0;  ///< max relative constraint violation
  Real dual_residual = 0;    ///< max(relative stationarity, relative multiplier-sign error)
  Real complementarity = 0;  ///< max relative |y_i * slack_i|
  int n_active = 0;          ///< active inequality rows + bounds (excl. fixed variables)
  int n_eq_dropped = 0;      ///< dependent (redundant) equality rows dropped
  int n_free = 0;            ///< variables after eliminating fixed ones
  const char* message = "";  ///< static string: reason for a non-optimal status
};

/// Constraint identifiers used in the workspace active-set arrays (reduced numbering).
namespace detail {
enum : std::int8_t { kInactive = 0, kLower = 1, kUpper = -1, kRedundant = 2, kDeferred = 3 };
}

/// Caller-owned solver memory. Keep one per problem stream (warm start and factorisation
/// reuse live here). Large: declare it static or as a member, not on a small stack.
template <int N, int MaxEq, int MaxIneq>
struct Workspace {
  static constexpr int kMaxCons = MaxEq + MaxIneq + N;
  using MatN = Eigen::Matrix<Real, N, N>;
  using VecN = Eigen::Matrix<Real, N, 1>;
  // Reduced problem (free variables only, in their original order).
  int nf = 0;
  std::array<int, N> free_index{};     ///< reduced -> original variable index
  std::array<int, N> reduced_index{};  ///< original -> reduced index, -1 if fixed
  std::array<std::uint8_t, N> fixed{};
  MatN Hr = MatN::Zero();
  VecN fr = VecN::Zero();
  Eigen::Matrix<Real, N, MaxEq> ArT = Eigen::Matrix<Real, N, MaxEq>::Zero();  ///< reduced A_eq^T
  Eigen::Matrix<Real, MaxEq, 1> br = Eigen::Matrix<Real, MaxEq, 1>::Zero();
  Eigen::Matrix<Real, N, MaxIneq> CrT = Eigen::Matrix<Real, N, MaxIneq>::Zero();  ///< reduced C^T
  Eigen::Matrix<Real, MaxIneq, 1> clo = Eigen::Matrix<Real, MaxIneq, 1>::Zero();
  Eigen::Matrix<Real, MaxIneq, 1> chi = Eigen::Matrix<Real, MaxIneq, 1>::Zero();
  Eigen::Matrix<Real, MaxIneq, 1> c_norm = Eigen::Matrix<Real, MaxIneq, 1>::Zero();
  Eigen::Matrix<Real, MaxEq, 1> a_norm = Eigen::Matrix<Real, MaxEq, 1>::Zero();
  Eigen::Matrix<Real, MaxEq, 1> a_inf = Eigen::Matrix<Real, MaxEq, 1>::Zero();      ///< max |a_ij|
  Eigen::Matrix<Real, MaxIneq, 1> c_inf = Eigen::Matrix<Real, MaxIneq, 1>::Zero();  ///< max |c_ij|
  VecN h_col_inf = VecN::Zero();  ///< max_i |Hr_ij| per column: scale of the H x terms
  /// Nonzero pattern of each reduced row (equalities first, then C rows): friction rows
  /// (eq. 10) touch 2 of 30 variables, so J^T n and C x are computed on the pattern.
  static constexpr int kMaxRows = MaxEq + MaxIneq > 0 ? MaxEq + MaxIneq : 1;
  std::array<int, kMaxRows> nnz{};
  std::array<std::array<int, N>, kMaxRows> nz{};
  // Factorisation (kept for reuse): reduced H = U^T U, U upper triangular on the dense
  // block and diagonal after it; J0 = L^-T = U^-1 is applied by triangular solves, never
  // formed (it is only formed when J has to be materialised). J = J0 Q, R as in GI.
  MatN U = MatN::Zero();
  VecN u_inv_diag = VecN::Zero();
  MatN J = MatN::Zero();
  MatN R = MatN::Zero();
  int n_dense = 0;  ///< leading dense block of Hr; the rest is diagonal
  // J is kept implicitly as J = J0 T_1 ... T_m (T_k a Householder reflector or a 2x2
  // rotation, all symmetric orthogonal) while that is cheaper than the explicit n x n
  // matrix; it is materialised into J when m reaches kMaxOps (or kMaxRefl reflectors) or
  // the cost of one product exceeds 2 n^2. Materialising costs ~2 n (n - i) per reflector
  // (tens of n^2 after a dozen additions), more than the remaining iterations of a solve
  // lose by staying implicit: the worst S1 ticks (18-31 iterations, many drops) run
  // ~15 % fewer instructions with these limits than with m <= n, cost <= n^2.
  static constexpr int kMaxOps = 2 * N;
  static constexpr int kMaxRefl = N;
  int n_ops = 0;
  int n_refl = 0;  ///< reflectors among the ops (each owns a column of op_v)
  bool j_explicit = false;
  int impl_cost = 0;  ///< multiply-adds of one implicit J^T v (or J v) product
  std::array<std::int8_t, kMaxOps> op_kind{};  ///< 0: reflector, 1: rotation
  std::array<int, kMaxOps> op_index{};
  std::array<Real, kMaxOps> op_a{};    ///< reflector beta | rotation cos
  std::array<Real, kMaxOps> op_b{};    ///< rotation sin
  std::array<int, kMaxOps> op_slot{};  ///< reflector: its column of op_v
  MatN op_v = MatN::Zero();            ///< reflector vectors, one per column (rows index..n-1)
  VecN t2 = VecN::Zero();
  bool factor_valid = false;
  std::array<std::uint8_t, N> factor_fixed{};  ///< fixed mask the factorisation was made for
  // Iterate.
  VecN x = VecN::Zero();
  VecN d = VecN::Zero();
  VecN z = VecN::Zero();
  VecN r = VecN::Zero();
  VecN u = VecN::Zero();  ///< GI multipliers of the active set (>= 0 for inequalities)
  VecN t0 = VecN::Zero();
  VecN t1 = VecN::Zero();
  int q = 0;     ///< active-set size
  int q_eq = 0;  ///< leading active entries that are equalities
  std::array<int, N> act_id{};
  std::array<std::int8_t, N> act_side{};
  std::array<std::int8_t, kMaxCons> state{};  ///< per constraint id: detail::kInactive, ...
  // Warm start: previous active inequalities in ORIGINAL numbering
  // (id < MaxIneq: row of C; id >= MaxIneq: bound of variable id - MaxIneq).
  int prev_count = 0;
  bool prev_partial = false;  ///< the previous set is a budget-limited working set
  std::array<int, MaxIneq + N> prev_id{};
  std::array<std::int8_t, MaxIneq + N> prev_side{};
};

namespace detail {

inline bool finite(Real v) { return std::isfinite(v); }
/// Dot product with four accumulators: breaks the add-latency chain of a naive loop
/// (the J^T n products are the inner kernel of every GI step).
inline Real dotN(const Real* a, const Real* b, int n) {
  Real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k) s0 += a[k] * b[k];
  return (s0 + s1) + (s2 + s3);
}
/// y += a x. Restrict-qualified so the compiler vectorises it (J, z, x all live in the
/// same workspace struct, which otherwise defeats its alias analysis).
inline void axpyN(Real* __restrict y, const Real* __restrict x, Real a, int n) {
  for (int k = 0; k < n; ++k) y[k] += a * x[k];
}
/// Fixed-length kernels for the explicit J (issue 7): every column of J is stored with N
/// rows and rows nf..N-1 of the columns in use are kept at zero (materializeJ writes them),
/// so a column operation can run over all N rows with a compile-time trip count — fully
/// unrolled, no remainder loop — and adds exact zeros to the padding of its target. On
/// the worst recorded tick a runtime-length axpy of 30 took ~136 instructions, this one ~77.
/// Every caller passes the start of a column of an N-row Eigen matrix or vector: when
/// N doubles are a multiple of 16 bytes those are 16-byte aligned (Eigen aligns fixed-size
/// objects of such sizes), and saying so lets the compiler fold the loads into the
/// arithmetic: worst recorded solve (fall 4170) 599 636 -> 563 730 instructions.
template <int L>
inline void axpyFixed(Real* __restrict y, const Real* __restrict x, Real a) {
  if constexpr ((L * sizeof(Real)) % 16 == 0) {
    assert(reinterpret_cast<std::uintptr_t>(y) % 16 == 0 &&
           reinterpret_cast<std::uintptr_t>(x) % 16 == 0);
    y = static_cast<Real*>(__builtin_assume_aligned(y, 16));
    x = static_cast<const Real*>(__builtin_assume_aligned(x, 16));
  }
  for (int k = 0; k < L; ++k) y[k] += a * x[k];
}
template <int L>
inline Real dotFixed(const Real* a, const Real* b) {
  if constexpr ((L * sizeof(Real)) % 16 == 0) {
    assert(reinterpret_cast<std::uintptr_t>(a) % 16 == 0 &&
           reinterpret_cast<std::uintptr_t>(b) % 16 == 0);
    a = static_cast<const Real*>(__builtin_assume_aligned(a, 16));
    b = static_cast<const Real*>(__builtin_assume_aligned(b, 16));
  }
  Real s0 = 0, s1 = 0;
  int k = 0;
  for (; k + 2 <= L; k += 2) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
  }
  if (k < L) s0 += a[k] * b[k];
  return s0 + s1;
}
inline Real absr(Real v) { return std::fabs(v); }
inline Real maxr(Real a, Real b) { return a > b ? a : b; }

/// Residuals of (x, y) on the original problem. Shared by solve() and the host tool.
template <int N, int MaxEq, int MaxIneq>
void residualsImpl(const Problem<N, MaxEq, MaxIneq>& p, Result<N, MaxEq, MaxIneq>& res) {
  const auto& x = res.x;
  Real primal = 0, comp = 0, sign_err = 0;
  // Gradient g = H x + f (becomes the stationarity residual below). Its scale uses
  // |H||x| per row so the 1e-6 force block is judged on its own scale.
  Eigen::Matrix<Real, N, 1> g = Eigen::Matrix<Real, N, 1>::Zero();
  Eigen::Matrix<Real, N, 1> habs = Eigen::Matrix<Real, N, 1>::Zero();
  for (int j = 0; j < N; ++j) {  // column (axpy) order: no add-latency chain
    const Real xj = x(j);
    for (int i = 0; i < N; ++i) {
      const Real v = p.H(i, j) * xj;
      g(i) += v;
      habs(i) += absr(v);
    }
  }
  const Real xhx = x.dot(g);
  Real g_scale = 1;
  for (int i = 0; i < N; ++i) {
    g(i) += p.f(i);
    g_scale = maxr(g_scale, maxr(habs(i), absr(p.f(i))));
  }
  Real y_scale = 1;
  for (int i = 0; i < p.n_eq; ++i) {
    Real ax = 0, s = absr(p.b_eq(i));
    for (int j = 0; j < N; ++j) {
      ax += p.A_eq(i, j) * x(j);
      s += absr(p.A_eq(i, j) * x(j));
    }
    primal = maxr(primal, absr(ax - p.b_eq(i)) / maxr(1.0, s));
    for (int j = 0; j < N; ++j) {
      g(j) += p.A_eq(i, j) * res.y_eq(i);
      y_scale = maxr(y_scale, absr(p.A_eq(i, j) * res.y_eq(i)));
    }
  }
  for (int i = 0; i < p.n_ineq; ++i) {
    Real ax = 0, s = 0;
    for (int j = 0; j < N; ++j) {
      ax += p.C(i, j) * x(j);
      s += absr(p.C(i, j) * x(j));
    }
    const Real lo = p.c_lo(i), hi = p.c_hi(i), y = res.y_ineq(i);
    Real sc = s;
    if (finite(lo)) sc = maxr(sc, absr(lo));
    if (finite(hi)) sc = maxr(sc, absr(hi));
    sc = maxr(1.0, sc);
    if (finite(lo)) primal = maxr(primal, (lo - ax) / sc);
    if (finite(hi)) primal = maxr(primal, (ax - hi) / sc);
    // y > 0 needs a finite upper side, y < 0 a finite lower side.
    if (y > 0) {
      if (!finite(hi))
        sign_err = maxr(sign_err, y);
      else
        comp = maxr(comp, y * absr(hi - ax) / (maxr(1.0, y) * sc));
    } else if (y < 0) {
      if (!finite(lo))
        sign_err = maxr(sign_err, -y);
      else
        comp = maxr(comp, -y * absr(ax - lo) / (maxr(1.0, -y) * sc));
    }
    if (y != 0)
      for (int j = 0; j < N; ++j) {
        g(j) += p.C(i, j) * y;
        y_scale = maxr(y_scale, absr(p.C(i, j) * y));
      }
  }
  for (int j = 0; j < N; ++j) {
    const Real lo = p.lb(j), hi = p.ub(j), y = res.y_bound(j), xj = x(j);
    Real sc = absr(xj);
    if (finite(lo)) sc = maxr(sc, absr(lo));
    if (finite(hi)) sc = maxr(sc, absr(hi));
    sc = maxr(1.0, sc);
    if (finite(lo)) primal = maxr(primal, (lo - xj) / sc);
    if (finite(hi)) primal = maxr(primal, (xj - hi) / sc);
    const bool fixed = lo == hi;
    if (!fixed) {
      if (y > 0) {
        if (!finite(hi))
          sign_err = maxr(sign_err, y);
        else
          comp = maxr(comp, y * absr(hi - xj) / (maxr(1.0, y) * sc));
      } else if (y < 0) {
        if (!finite(lo))
          sign_err = maxr(sign_err, -y);
        else
          comp = maxr(comp, -y * absr(xj - lo) / (maxr(1.0, -y) * sc));
      }
    }
    g(j) += y;
    y_scale = maxr(y_scale, absr(y));
  }
  const Real stat_scale = maxr(g_scale, y_scale);
  res.primal_residual = primal > 0 ? primal : 0;
  res.dual_residual = maxr(g.template lpNorm<Eigen::Infinity>(), sign_err) / stat_scale;
  res.complementarity = comp;
  res.objective = 0.5 * xhx + p.f.dot(x);
}

}  // namespace detail

/// Public residual computation (e.g. to re-check a result after copying it around).
template <int N, int MaxEq, int MaxIneq>
void computeResiduals(const Problem<N, MaxEq, MaxIneq>& p, Result<N, MaxEq, MaxIneq>& res) {
  detail::residualsImpl(p, res);
}

/// Forget the warm-start active set and the cached factorisation.
template <int N, int MaxEq, int MaxIneq>
void resetWorkspace(Workspace<N, MaxEq, MaxIneq>& w) {
  w.prev_count = 0;
  w.prev_partial = false;
  w.factor_valid = false;
}

namespace detail {

template <int N, int MaxEq, int MaxIneq>
class Engine {
 public:
  using P = Problem<N, MaxEq, MaxIneq>;
  using W = Workspace<N, MaxEq, MaxIneq>;
  using Res = Result<N, MaxEq, MaxIneq>;

  Engine(const P& p, const Settings& s, W& w, Res& res) : p_(p), s_(s), w_(w), res_(res) {}

  void run() {
    res_.iterations = 0;
    steps_ = 0;
    res_.n_eq_dropped = 0;
    res_.message = "";
    res_.y_eq.setZero();
    res_.y_ineq.setZero();
    res_.y_bound.setZero();
    if (!validate()) {
      finishInvalid();
      return;
    }
    reduce();
    if (!factorize()) {
      res_.status = Status::kInvalidInput;
      res_.message = "H is not positive definite on the free variables";
      finishInvalid();
      return;
    }
    Status st = iterate();
    finish(st);
  }

 private:
  const P& p_;
  const Settings& s_;
  W& w_;
  Res& res_;
  int ne_ = 0, ni_ = 0, nf_ = 0, nfix_ = 0;
  bool assembled_ = false;  ///< res_ holds x, y and residuals of the current iterate
  int steps_ = 0;           ///< GI steps counted against Settings::step_budget
  std::array<int, N> fix_{};
  std::array<int, MaxIneq + N> deferred_{};  ///< rows set aside by enter() (kDeferred)
  int n_deferred_ = 0;

  int idIneq(int i) const { return ne_ + i; }
  int idBound(int k) const { return ne_ + ni_ + k; }

  // ---------------------------------------------------------------- validation
  bool fail(const char* msg) {
    res_.status = Status::kInvalidInput;
    res_.message = msg;
    return false;
  }

  bool validate() {
    ne_ = p_.n_eq;
    ni_ = p_.n_ineq;
    if (ne_ < 0 || ne_ > MaxEq) return fail("n_eq out of range");
    if (ni_ < 0 || ni_ > MaxIneq) return fail("n_ineq out of range");
    // A sum is non-finite iff some entry is NaN/inf (or the data is ~1e308: invalid too);
    // one vectorised reduction instead of N^2 branches.
    if (!finite(p_.H.sum())) return fail("H has NaN/inf");
    // |H_ij| <= max_k H_kk for a PSD matrix, so the diagonal gives the scale in O(N).
    const Real hmax = p_.H.diagonal().cwiseAbs().maxCoeff();
    Real asym = 0;
    for (int j = 0; j < N; ++j)
      for (int i = j + 1; i < N; ++i) asym = maxr(asym, absr(p_.H(i, j) - p_.H(j, i)));
    if (asym > 1e-12 * hmax) return fail("H is not symmetric");
    if (!finite(p_.f.sum())) return fail("f has NaN/inf");
    if (ne_ > 0 && !finite(p_.A_eq.topRows(ne_).sum() + p_.b_eq.head(ne_).sum()))
      return fail("A_eq/b_eq has NaN/inf");
    if (ni_ > 0 && !finite(p_.C.topRows(ni_).sum())) return fail("C has NaN/inf");
    for (int j = 0; j < N; ++j) {
      const Real lo = p_.lb(j), hi = p_.ub(j);
      if (std::isnan(lo) || std::isnan(hi)) return fail("bound is NaN");
      if (lo > hi) return fail("lb > ub");
      if (lo == kInf || hi == -kInf) return fail("bound lb = +inf or ub = -inf");
    }
    for (int i = 0; i < ni_; ++i) {
      const Real lo = p_.c_lo(i), hi = p_.c_hi(i);
      if (std::isnan(lo) || std::isnan(hi)) return fail("c_lo/c_hi is NaN");
      if (lo > hi) return fail("c_lo > c_hi");
      if (lo == kInf || hi == -kInf) return fail("c_lo = +inf or c_hi = -inf");
    }
    return true;
  }

  // ------------------------------------------------- eliminate fixed variables
  void reduce() {
    nf_ = 0;
    for (int j = 0; j < N; ++j) {
      const bool fx = p_.lb(j) == p_.ub(j);
      w_.fixed[j] = fx ? 1 : 0;
      if (fx) {
        w_.reduced_index[j] = -1;
      } else {
        w_.reduced_index[j] = nf_;
        w_.free_index[nf_++] = j;
      }
    }
    w_.nf = nf_;
    res_.n_free = nf_;
    nfix_ = 0;
    for (int j = 0; j < N; ++j)
      if (w_.fixed[j]) fix_[nfix_++] = j;
    if (nfix_ == 0) {
      w_.Hr = p_.H;
      w_.fr = p_.f;
    } else {
      // Free indices come in a few contiguous runs (the fixed ones are whole swing feet):
      // copy H(free, jb) run by run instead of element by element through free_index.
      std::array<int, N> run_start{}, run_len{};
      int nruns = 0;
      for (int a = 0; a < nf_; ++a) {
        const int j = w_.free_index[a];
        if (nruns > 0 && run_start[nruns - 1] + run_len[nruns - 1] == j) {
          ++run_len[nruns - 1];
        } else {
          run_start[nruns] = j;
          run_len[nruns] = 1;
          ++nruns;
        }
      }
      for (int b = 0; b < nf_; ++b) {
        const Real* src = &p_.H(0, w_.free_index[b]);
        Real* dst = &w_.Hr(0, b);
        for (int r = 0; r < nruns; ++r) {
          const Real* sr = src + run_start[r];
          for (int t = 0; t < run_len[r]; ++t) dst[t] = sr[t];
          dst += run_len[r];
        }
        for (int t = nf_; t < N; ++t) w_.Hr(t, b) = 0;  // padding rows (axpyFixed)
      }
      for (int a = 0; a < nf_; ++a) {
        const int ja = w_.free_index[a];
        Real fa = p_.f(ja);
        for (int c = 0; c < nfix_; ++c) fa += p_.H(ja, fix_[c]) * p_.lb(fix_[c]);
        w_.fr(a) = fa;
      }
    }
    for (int i = 0; i < ne_; ++i) {
      Real b = p_.b_eq(i), nrm = 0, ainf = 0;
      for (int c = 0; c < nfix_; ++c) b -= p_.A_eq(i, fix_[c]) * p_.lb(fix_[c]);
      int cnt = 0;
      for (int a = 0; a < nf_; ++a) {
        const Real v = p_.A_eq(i, w_.free_index[a]);
        w_.ArT(a, i) = v;
        nrm += v * v;
        ainf = maxr(ainf, absr(v));
        if (v != 0) w_.nz[i][cnt++] = a;
      }
      for (int a = nf_; a < N; ++a) w_.ArT(a, i) = 0;  // padding rows (axpyFixed)
      w_.nnz[i] = cnt;
      w_.br(i) = b;
      w_.a_norm(i) = std::sqrt(nrm);
      w_.a_inf(i) = ainf;
    }
    for (int i = 0; i < ni_; ++i) {
      Real shift = 0, nrm = 0, cinf = 0;
      for (int c = 0; c < nfix_; ++c) shift += p_.C(i, fix_[c]) * p_.lb(fix_[c]);
      int cnt = 0;
      for (int a = 0; a < nf_; ++a) {
        const Real v = p_.C(i, w_.free_index[a]);
        w_.CrT(a, i) = v;
        nrm += v * v;
        cinf = maxr(cinf, absr(v));
        if (v != 0) w_.nz[ne_ + i][cnt++] = a;
      }
      for (int a = nf_; a < N; ++a) w_.CrT(a, i) = 0;  // padding rows (axpyFixed)
      w_.nnz[ne_ + i] = cnt;
      w_.clo(i) = p_.c_lo(i) - shift;  // -inf stays -inf
      w_.chi(i) = p_.c_hi(i) - shift;
      w_.c_norm(i) = std::sqrt(nrm);
      w_.c_inf(i) = cinf;
    }
  }

  // ------------------------------ Cholesky of the reduced H (J0 = L^-T = U^-1 implicit)
  bool factorize() {
    bool same = w_.factor_valid && s_.reuse_factorization;
    if (same)
      for (int j = 0; j < N; ++j)
        if (w_.fixed[j] != w_.factor_fixed[j]) same = false;
    if (same) return true;
    w_.factor_valid = false;
    const int n = nf_;
    // Trailing diagonal block: the contact-force block of S1 is lambda * I (eq. 13).
    int nd = n;
    while (nd > 0) {
      const int k = nd - 1;
      // Column k (= row k, H symmetric) off the diagonal, contiguous in memory.
      const Real* col = &w_.Hr(0, k);
      bool off = false;
      for (int j = 0; j < n; ++j) off |= (j != k) & (col[j] != 0);
      if (off) break;
      --nd;
    }
    w_.n_dense = nd;
    // H_dense = U^T U with U upper (column-oriented: every inner loop runs down a
    // contiguous column); J0 = L^-T = U^-1.
    auto& U = w_.U;
    auto& inv_diag = w_.u_inv_diag;
    for (int j = 0; j < nd; ++j) {
      for (int i = 0; i < j; ++i)
        U(i, j) = (w_.Hr(i, j) - dotN(&U(0, i), &U(0, j), i)) * inv_diag(i);
      const Real v = w_.Hr(j, j) - dotN(&U(0, j), &U(0, j), j);
      if (!(v > 0) || !finite(v)) return false;
      U(j, j) = std::sqrt(v);
      inv_diag(j) = 1.0 / U(j, j);
    }
    for (int k = nd; k < n; ++k) {
      const Real hkk = w_.Hr(k, k);
      if (!(hkk > 0) || !finite(hkk)) return false;
      U(k, k) = std::sqrt(hkk);
      inv_diag(k) = 1.0 / U(k, k);
    }
    for (int b = 0; b < n; ++b) w_.h_col_inf(b) = w_.Hr.col(b).head(n).cwiseAbs().maxCoeff();
    w_.factor_fixed = w_.fixed;
    w_.factor_valid = true;
    return true;
  }

  // ------------------------------------------------------ constraint access
  // Constraint in GI form: n^T x >= b with n = side * a, b = side * bound.
  Real rowCoef(int id, int a) const { return id < ne_ ? w_.ArT(a, id) : w_.CrT(a, id - ne_); }
  Real rowDot(int id, const Eigen::Matrix<Real, N, 1>& v) const {
    if (id >= ne_ + ni_) return v(id - ne_ - ni_);
    const int cnt = w_.nnz[id];
    if (cnt == nf_) return dotN(id < ne_ ? &w_.ArT(0, id) : &w_.CrT(0, id - ne_), v.data(), cnt);
    Real s = 0;
    const auto& nz = w_.nz[id];
    for (int c = 0; c < cnt; ++c) s += rowCoef(id, nz[c]) * v(nz[c]);
    return s;
  }
  Real rowBound(int id, std::int8_t side) const {
    if (id < ne_) return w_.br(id);
    if (id < ne_ + ni_) return side == kLower ? w_.clo(id - ne_) : w_.chi(id - ne_);
    const int j = w_.free_index[id - ne_ - ni_];
    return side == kLower ? p_.lb(j) : p_.ub(j);
  }
  /// Scale of row id at x: max(1, |bound|, sum |a_j x_j|) — the row's own floating-point scale.
  Real rowScale(int id, Real bound) const {
    Real s = finite(bound) ? absr(bound) : 0;
    if (id < ne_ + ni_) {
      Real t = 0;
      const int cnt = w_.nnz[id];
      const auto& nz = w_.nz[id];
      for (int c = 0; c < cnt; ++c) t += absr(rowCoef(id, nz[c]) * w_.x(nz[c]));
      s = maxr(s, t);
    } else {
      s = maxr(s, absr(w_.x(id - ne_ - ni_)));
    }
    return maxr(1.0, s);
  }
  /// GI slack s = n^T x - b (negative = violated).
  Real slack(int id, std::int8_t side) const {
    const Real ax = rowDot(id, w_.x);
    const Real b = rowBound(id, side);
    return side == kUpper ? b - ax : ax - b;
  }
  /// d = J^T n for constraint (id, side).
  void computeD(int id, std::int8_t side) {
    const int n = nf_;
    if (id >= ne_ + ni_) {
      const int k = id - ne_ - ni_;
      if (w_.j_explicit) {
        for (int j = 0; j < n; ++j) w_.d(j) = side * w_.J(k, j);
        return;
      }
      for (int j = 0; j < n; ++j) w_.t0(j) = j == k ? Real(side) : 0;
      jt(w_.t0.data(), w_.d.data());
      return;
    }
    const int cnt = w_.nnz[id];
    const auto& nz = w_.nz[id];
    if (w_.j_explicit && 2 * cnt <= n) {  // sparse row (eq. 10): gather rows of J
      for (int c = 0; c < cnt; ++c) w_.t0(c) = side * rowCoef(id, nz[c]);
      for (int j = 0; j < n; ++j) {
        Real v = 0;
        for (int c = 0; c < cnt; ++c) v += w_.J(nz[c], j) * w_.t0(c);
        w_.d(j) = v;
      }
      return;
    }
    const Real* col = id < ne_ ? &w_.ArT(0, id) : &w_.CrT(0, id - ne_);
    for (int a = 0; a < n; ++a) w_.t0(a) = side * col[a];
    jt(w_.t0.data(), w_.d.data());
  }

  // ------------------------------------------------- J products (implicit or explicit)
  /// out = J0^T in = U^-T in (forward substitution; column dots are contiguous).
  void j0t(const Real* in, Real* out) const {
    const int n = nf_, nd = w_.n_dense;
    for (int j = 0; j < nd; ++j) out[j] = (in[j] - dotN(&w_.U(0, j), out, j)) * w_.u_inv_diag(j);
    for (int j = nd; j < n; ++j) out[j] = in[j] * w_.u_inv_diag(j);
  }
  /// out = J0 y = U^-1 y (back substitution in axpy form).
  void j0mul(const Real* y, Real* out) const {
    const int n = nf_, nd = w_.n_dense;
    for (int i = 0; i < n; ++i) out[i] = y[i];
    for (int j = nd - 1; j >= 0; --j) {
      out[j] *= w_.u_inv_diag(j);
      axpyN(out, &w_.U(0, j), -out[j], j);
    }
    for (int j = nd; j < n; ++j) out[j] *= w_.u_inv_diag(j);
  }
  /// v <- T_k v (every T_k is symmetric, so the same routine serves J^T and J).
  void applyOp(int k, Real* v) const {
    const int i = w_.op_index[k];
    if (w_.op_kind[k] == 0) {
      const Real* h = &w_.op_v(0, w_.op_slot[k]);
      const int len = nf_ - i;
      const Real sc = w_.op_a[k] * dotN(h + i, v + i, len);
      axpyN(v + i, h + i, -sc, len);
    } else {
      const Real a = v[i], b = v[i + 1], cc = w_.op_a[k], ss = w_.op_b[k];
      v[i] = cc * a + ss * b;
      v[i + 1] = ss * a - cc * b;
    }
  }
  /// out = J^T in.
  void jt(const Real* in, Real* out) const {
    const int n = nf_;
    if (w_.j_explicit) {  // padding rows of J are zero, in[nf..N) finite (zeroed per solve)
      for (int j = 0; j < n; ++j) out[j] = dotFixed<N>(&w_.J(0, j), in);
      return;
    }
    j0t(in, out);
    for (int k = 0; k < w_.n_ops; ++k) applyOp(k, out);
  }
  /// out = J y; y is overwritten.
  void jmul(Real* y, Real* out) const {
    const int n = nf_;
    if (w_.j_explicit) {
      for (int i = 0; i < N; ++i) out[i] = 0;
      for (int j = 0; j < n; ++j)
        if (y[j] != 0) axpyFixed<N>(out, &w_.J(0, j), y[j]);
      return;
    }
    for (int k = w_.n_ops - 1; k >= 0; --k) applyOp(k, y);
    j0mul(y, out);
  }
  /// Right-multiply the explicit J by T_k (column operation).
  void applyOpToJ(int k) {
    const int n = nf_, i = w_.op_index[k];
    auto& J = w_.J;
    if (w_.op_kind[k] == 0) {
      const Real* h = &w_.op_v(0, w_.op_slot[k]);
      auto& wv = w_.t2;
      for (int r = 0; r < N; ++r) wv(r) = 0;
      for (int j = i; j < n; ++j)
        if (h[j] != 0) axpyFixed<N>(wv.data(), &J(0, j), h[j]);
      for (int j = i; j < n; ++j)
        if (h[j] != 0) axpyFixed<N>(&J(0, j), wv.data(), -w_.op_a[k] * h[j]);
    } else {
      const Real cc = w_.op_a[k], ss = w_.op_b[k];
      for (int r = 0; r < N; ++r) {
        const Real a = J(r, i), b = J(r, i + 1);
        J(r, i) = cc * a + ss * b;
        J(r, i + 1) = ss * a - cc * b;
      }
    }
  }
  void materializeJ() {
    const int n = nf_, nd = w_.n_dense;
    // J0 = U^-1: upper triangular on the dense block (column c has rows 0..c only, so
    // the back substitution of e_c starts at row c: nd^3 / 6 multiply-adds instead of the
    // n nd^2 / 2 of n full solves), diagonal after it.
    auto& J = w_.J;
    for (int c = 0; c < n; ++c) {
      Real* col = &J(0, c);
      for (int i = 0; i < N; ++i) col[i] = 0;  // incl. the padding rows (axpyFixed)
      col[c] = w_.u_inv_diag(c);
      if (c >= nd) continue;
      for (int j = c; j > 0; --j) {
        // col[j] is final; eliminate it from rows 0..j-1 (axpy down the contiguous column).
        axpyN(col, &w_.U(0, j), -col[j], j);
        col[j - 1] *= w_.u_inv_diag(j - 1);
      }
    }
    for (int k = 0; k < w_.n_ops; ++k) applyOpToJ(k);
    w_.n_ops = 0;
    w_.n_refl = 0;
    w_.j_explicit = true;
  }
  /// Room for one more implicit op (a reflector if `reflector`), else switch to the
  /// explicit J.
  bool implicitHasRoom(int extra_cost, bool reflector) {
    if (w_.j_explicit) return false;
    const int n = nf_;
    if (w_.n_ops < W::kMaxOps && (!reflector || w_.n_refl < W::kMaxRefl) &&
        w_.impl_cost + extra_cost <= 2 * n * n)
      return true;
    materializeJ();
    return false;
  }

  // ------------------------------------------------------ GI factor updates
  /// Append the constraint whose d = J^T n is in w_.d and whose primal direction
  /// z = J2 d2 is in w_.z. One Householder reflection P on columns q..n-1 maps d2 onto
  /// -sigma e_q (J <- J diag(I, P) keeps J = L^-T Q orthogonal-times-L^-T). Since
  /// J2 v = z + sigma J(:, q) is already known, the update is a single rank-1 update,
  /// n (n - q) flops instead of the (n - q) Givens rotations of qpgen2 (~6 n (n - q)).
  void addToFactor(Real d2n2) {
    const int n = nf_;
    auto& J = w_.J;
    auto& d = w_.d;
    const int q = w_.q;
    const Real d0 = d(q);
    const Real nrm = std::sqrt(d2n2);
    const Real sigma = d0 >= 0 ? nrm : -nrm;
    if (q + 1 < n && implicitHasRoom(2 * (n - q), true)) {
      // Implicit: just record P = I - beta v v^T, v = d2 + sigma e_q.
      const int k = w_.n_ops++;
      w_.op_kind[k] = 0;
      w_.op_index[k] = q;
      w_.op_a[k] = 1.0 / (sigma * (sigma + d0));
      w_.op_slot[k] = w_.n_refl++;
      Real* h = &w_.op_v(0, w_.op_slot[k]);
      h[q] = d0 + sigma;
      for (int j = q + 1; j < n; ++j) h[j] = d(j);
      w_.impl_cost += 2 * (n - q);
    } else if (q + 1 < n) {
      const Real beta = 1.0 / (sigma * (sigma + d0));
      auto& wv = w_.t0;
      for (int k = 0; k < N; ++k) wv(k) = w_.z(k) + sigma * J(k, q);  // padding: 0
      axpyFixed<N>(&J(0, q), wv.data(), -beta * (d0 + sigma));
      for (int j = q + 1; j < n; ++j) {
        const Real c = beta * d(j);
        if (c != 0) axpyFixed<N>(&J(0, j), wv.data(), -c);
      }
    } else {
      // 1x1 reflector = sign flip of the last column.
      if (!w_.j_explicit) materializeJ();
      for (int k = 0; k < n; ++k) J(k, q) = -J(k, q);
    }
    d(q) = -sigma;
    for (int i = 0; i <= q; ++i) w_.R(i, q) = d(i);
    for (int i = q + 1; i < n; ++i) w_.R(i, q) = 0;
    w_.q = q + 1;
  }

  /// Remove active entry at position pos (an inequality) and retriangularise R.
  void dropFromFactor(int pos) {
    auto& R = w_.R;
    auto& J = w_.J;
    int q = w_.q;
    const int id = w_.act_id[pos];
    w_.state[id] = kInactive;
    // R is upper triangular: column i + 1 has rows 0..i + 1 only (rows below stay 0).
    for (int i = pos; i < q - 1; ++i) {
      w_.act_id[i] = w_.act_id[i + 1];
      w_.act_side[i] = w_.act_side[i + 1];
      w_.u(i) = w_.u(i + 1);
      for (int k = 0; k <= i + 1; ++k) R(k, i) = R(k, i + 1);
    }
    for (int k = 0; k < q; ++k) R(k, q - 1) = 0;
    --q;
    w_.q = q;
    for (int j = pos; j < q; ++j) {
      Real cc = R(j, j), ss = R(j + 1, j);
      const Real h = std::sqrt(cc * cc + ss * ss);  // magnitudes are far from overflow
      if (h == 0) continue;
      cc /= h;
      ss /= h;
      R(j + 1, j) = 0;
      if (cc < 0) {
        R(j, j) = -h;
        cc = -cc;
        ss = -ss;
      } else {
        R(j, j) = h;
      }
      const Real xny = ss / (1.0 + cc);
      for (int k = j + 1; k < q; ++k) {
        const Real a = R(j, k), b = R(j + 1, k);
        const Real na = a * cc + b * ss;
        R(j, k) = na;
        R(j + 1, k) = xny * (a + na) - b;
      }
      // J <- J [[cc, ss], [ss, -cc]] on columns j, j+1 (the qpgen2 update, in closed form).
      if (implicitHasRoom(3, false)) {
        const int o = w_.n_ops++;
        w_.op_kind[o] = 1;
        w_.op_index[o] = j;
        w_.op_a[o] = cc;
        w_.op_b[o] = ss;
        w_.impl_cost += 3;
        continue;
      }
      for (int k = 0; k < N; ++k) {  // padding rows: 0 -> 0
        const Real a = J(k, j), b = J(k, j + 1);
        const Real na = a * cc + b * ss;
        J(k, j) = na;
        J(k, j + 1) = xny * (na + a) - b;
      }
    }
  }

  // -------------------------------------------------------------- GI steps
  enum class Step : std::uint8_t { kAdded, kSkipped, kInfeasible, kLimit };

  bool budgetHit() const { return s_.step_budget > 0 && steps_ >= s_.step_budget; }
  /// Bring violated constraint (id, side) into the active set (GI Steps 2–3), including
  /// the partial steps that drop blocking inequalities on the way.
  Step enter(int id, std::int8_t side) {
    const int n = nf_;
    Real u_new = 0;
    for (;;) {
      if (res_.iterations >= s_.max_iterations) return Step::kLimit;
      ++res_.iterations;
      ++steps_;
      if (!w_.j_explicit && res_.iterations > kExplicitAfter) materializeJ();
      const Real s = slack(id, side);
      computeD(id, side);
      const int q = w_.q;
      Real dn2 = 0, d2n2 = 0;
      for (int j = 0; j < n; ++j) dn2 += w_.d(j) * w_.d(j);
      for (int j = q; j < n; ++j) d2n2 += w_.d(j) * w_.d(j);
      const bool dependent = !(d2n2 > s_.dependency_tol * s_.dependency_tol * dn2) || dn2 == 0;
      // z = J2 d2 (primal step direction), r = R^-1 d1 (dual step direction).
      if (dependent) {
        for (int k = 0; k < n; ++k) w_.z(k) = 0;
      } else {
        for (int k = 0; k < n; ++k) w_.t1(k) = k < q ? 0 : w_.d(k);
        jmul(w_.t1.data(), w_.z.data());
      }
      // r = R^-1 d1 by columns (axpy down the contiguous columns of R, not along rows).
      for (int i = 0; i < q; ++i) w_.r(i) = w_.d(i);
      for (int i = q - 1; i >= 0; --i) {
        w_.r(i) /= w_.R(i, i);
        axpyN(w_.r.data(), &w_.R(0, i), -w_.r(i), i);
      }
      // Partial step: largest dual step keeping active inequality multipliers >= 0.
      Real t1 = kInf;
      int l = -1;
      for (int k = w_.q_eq; k < q; ++k)
        if (w_.r(k) > 0) {
          const Real tk = w_.u(k) / w_.r(k);
          if (tk < t1) {
            t1 = tk;
            l = k;
          }
        }
      // Full step; clamped at 0 in case rounding made p satisfied after a partial step.
      const Real t2 = dependent ? kInf : maxr(0.0, -s / d2n2);
      if (dependent && u_new == 0 &&
          absr(s) <= kRoundingSlack * s_.primal_tol * rowScale(id, rowBound(id, side))) {
        // In the span of the active rows and violated only at the rounding level of the
        // active rows it combines (recorded fall tick: 3.5e-9 N on a friction row of an
        // unloaded foot, combination of rows ~1e6 in norm): the GI dual steps for it are
        // ~1e17 and drop good rows until "infeasible". Set it aside until x moves again
        // (undefer); the final residual check on the original problem still covers it.
        defer(id);
        return Step::kSkipped;
      }
      const Real t = t1 < t2 ? t1 : t2;
      if (t == kInf) return Step::kInfeasible;
      if (t2 == kInf) {
        // Dual step only, then drop the blocking inequality and retry.
        for (int k = 0; k < q; ++k) w_.u(k) -= t * w_.r(k);
        u_new += t;
        dropFromFactor(l);
        continue;
      }
      for (int k = 0; k < n; ++k) w_.x(k) += t * w_.z(k);
      for (int k = 0; k < q; ++k) w_.u(k) -= t * w_.r(k);
      u_new += t;
      if (t == t2) {
        addToFactor(d2n2);
        w_.act_id[q] = id;
        w_.act_side[q] = side;
        w_.u(q) = u_new;
        w_.state[id] = side;
        undefer();
        return Step::kAdded;
      }
      dropFromFactor(l);  // partial step: p stays the entering constraint (GI Step 3)
    }
  }

  /// A dependent row violated by less than kRoundingSlack x primal_tol x its scale is
  /// rounding, not a constraint to enter (Engine::enter).
  static constexpr Real kRoundingSlack = 100;
  void defer(int id) {
    w_.state[id] = kDeferred;
    deferred_[n_deferred_++] = id;
  }
  /// x moved (a constraint was added): the rows set aside are candidates again.
  void undefer() {
    for (int k = 0; k < n_deferred_; ++k)
      if (w_.state[deferred_[k]] == kDeferred) w_.state[deferred_[k]] = kInactive;
    n_deferred_ = 0;
  }

  /// Put constraint (id, side) straight into the factors at position q with multiplier 0:
  /// d = J^T n and one Householder reflector, no primal or dual step (the caller follows
  /// with a KKT step). Returns false, changing nothing, if n is dependent on the active
  /// rows (||J2^T n|| <= dependency_tol ||J^T n||).
  bool enterDirect(int id, std::int8_t side) {
    const int n = nf_;
    computeD(id, side);
    const int q = w_.q;
    Real dn2 = 0, d2n2 = 0;
    for (int j = 0; j < n; ++j) dn2 += w_.d(j) * w_.d(j);
    for (int j = q; j < n; ++j) d2n2 += w_.d(j) * w_.d(j);
    if (!(d2n2 > s_.dependency_tol * s_.dependency_tol * dn2) || dn2 == 0) return false;
    if (q + 1 < n && !implicitHasRoom(2 * (n - q), true)) {
      // J is explicit now: addToFactor's rank-1 update needs z = J2 d2.
      for (int j = 0; j < n; ++j) w_.t1(j) = j < q ? 0 : w_.d(j);
      jmul(w_.t1.data(), w_.z.data());
    }
    addToFactor(d2n2);
    w_.act_id[q] = id;
    w_.act_side[q] = side;
    w_.u(q) = 0;
    w_.state[id] = side;
    return true;
  }

  /// A solve still running after this many GI steps is a heavy one (a fall, rough
  /// ground: 20-80 steps): J is materialised then, because once explicit, J^T n of a bound
  /// or a friction row (eq. 10) is a gather of one or two rows of J instead of a product
  /// with the whole op list; most ordinary ticks never reach it. 6 since S1 is solved with
  /// eq. 4 eliminated (no 6 equality steps counted first; 10 before, 16 before that): on the
  /// recorded fall log, budget 15, worst solve 246 k -> 224 k instructions, the mean of the
  /// trot and rough logs unchanged (+0.05 %); it applies under a step budget too.
  static constexpr int kExplicitAfter = 6;

  /// Reduced constraint id of warm-start entry k, or -1 if it does not apply now (row
  /// gone or without free variables, bound of a now fixed variable, already active,
  /// infinite bound on its side).
  int prevToId(int k) const {
    const int pid = w_.prev_id[k];
    int id;
    if (pid < MaxIneq) {
      if (pid >= ni_ || w_.c_norm(pid) == 0) return -1;
      id = idIneq(pid);
    } else {
      const int kr = w_.reduced_index[pid - MaxIneq];
      if (kr < 0) return -1;
      id = idBound(kr);
    }
    if (w_.state[id] != kInactive || !finite(rowBound(id, w_.prev_side[k]))) return -1;
    return id;
  }

  /// Hot start (Settings::warm_start): the previous solve's active inequalities go
  /// straight into the factorisation (d = J^T n and one Householder reflector each, no
  /// primal or dual step), then one KKT step (kktCorrect) moves (x, u) to the minimiser
  /// on that active set. Rows whose multiplier comes out negative are dropped and the
  /// step repeated until every inequality multiplier is >= 0. The result is a GI S-pair
  /// (x minimises the QP subject to a linearly independent active set held as
  /// equalities, u_ineq >= 0), and GI may start from any S-pair as from the
  /// unconstrained minimiser: the dual objective still increases at every step, and the
  /// termination and infeasibility arguments use only the S-pair property (GI 1983,
  /// Sec. 3). A wrong guess costs drops, never correctness. Entering the same rows one
  /// regular GI step each (the earlier warm start) took partial steps and drops on the
  /// way: 30 iterations for 8 final active rows in the worst S1 tick. Every add and
  /// every drop counts as an iteration (Settings::max_iterations).
  Step hotStart() {
    const int n = nf_;
    const int q_start = w_.q;
    std::array<std::int8_t, N> was_violated{};  // at the entry point, by active position
    // None of the previous rows violated where the hot start would begin: the active set
    // has changed (a contact switch, a side flip) and every row would come out negative
    // and be dropped again; plain GI from here is the cheaper path.
    // After a budget-limited solve the set is the continuation of that solve (issue 7):
    // never skipped, or a solve whose working set no longer looks violated from here
    // would start over every tick and make no progress.
    bool any_violated = w_.prev_partial;
    for (int k = 0; k < w_.prev_count && !any_violated; ++k) {
      const int id = prevToId(k);
      if (id < 0) continue;
      const std::int8_t side = w_.prev_side[k];
      any_violated = slack(id, side) < -0.5 * s_.primal_tol * rowScale(id, rowBound(id, side));
    }
    if (!any_violated) return Step::kSkipped;
    // A hot start that will itself pass kExplicitAfter materialises J now, while the op
    // list holds only the equalities' reflectors: applying those costs ~2 n (n - i) each,
    // so J costs less now than after the hot start's own reflectors were added (worst
    // recorded tick: 14 rows hot-started, materialising 76 k -> 25 k instructions).
    if (!w_.j_explicit) {
      int n_hot = 0;
      for (int k = 0; k < w_.prev_count; ++k) n_hot += prevToId(k) >= 0 ? 1 : 0;
      if (res_.iterations + n_hot > kExplicitAfter) materializeJ();
    }
    for (int k = 0; k < w_.prev_count && w_.q < n; ++k) {
      const int id = prevToId(k);
      if (id < 0) continue;
      const std::int8_t side = w_.prev_side[k];
      if (res_.iterations >= s_.max_iterations) return Step::kLimit;
      if (!w_.j_explicit && res_.iterations >= kExplicitAfter) materializeJ();
      const int q = w_.q;
      // Dependent on the rows already in: leave it to GI (it enters later if violated).
      if (!enterDirect(id, side)) continue;
      ++res_.iterations;
      was_violated[q] = slack(id, side) < 0 ? 1 : 0;
    }
    if (w_.q == q_start) return Step::kSkipped;
    for (;;) {
      // A KKT round costs about one GI step (J^T v and J v products): it counts as one.
      ++steps_;
      kktResidual();
      kktCorrect();
      // Restore u_ineq >= 0. Rows that were satisfied where the hot start began are the
      // doubtful part of the guess: drop all of those with u < 0 at once. Only then drop
      // violated ones, one at a time (most negative first), since dropping one changes
      // the signs of the others. Each round costs one KKT step, each drop an iteration.
      int worst = -1;
      bool doubtful = false;
      for (int k = w_.q_eq; k < w_.q; ++k) {
        if (w_.u(k) >= 0) continue;  // NaN fails this test and is dropped too
        if (!was_violated[k]) doubtful = true;
        if (worst < 0 || !(w_.u(k) >= w_.u(worst))) worst = k;
      }
      if (worst < 0) return Step::kAdded;
      // Over the step budget (a fast-changing problem, a wrong guess): every row with
      // u < 0 goes at once, so the phase ends in a few rounds instead of one per row;
      // GI re-enters any of them that is violated afterwards.
      const bool all = budgetHit();
      for (int k = w_.q - 1; k >= w_.q_eq; --k) {
        if (all ? w_.u(k) >= 0 : (doubtful ? (was_violated[k] || w_.u(k) >= 0) : k != worst))
          continue;
        if (res_.iterations >= s_.max_iterations) return Step::kLimit;
        ++res_.iterations;
        ++steps_;
        dropFromFactor(k);
        for (int m = k; m < w_.q; ++m) was_violated[m] = was_violated[m + 1];
      }
    }
  }

  /// Most violated inactive inequality (scaled by row norm); returns false if none.
  bool mostViolated(int& id_out, std::int8_t& side_out) {
    const int n = nf_;
    Real worst = 0;
    id_out = -1;
    const Real tol = 0.5 * s_.primal_tol;
    for (int i = 0; i < ni_; ++i) {
      const int id = idIneq(i);
      if (w_.state[id] != kInactive || w_.c_norm(i) == 0) continue;
      // C x on the row's pattern when it is sparse (eq. 10: 3 of 24-30 entries), with a
      // fixed-length dot over the zero-padded column of C^T when it is not (the torque and
      // eliminated base rows): the gather costs ~5 instructions per entry against ~1.
      // The scale sum |c_j x_j| is only needed for a row that is violated.
      const int cnt = w_.nnz[id];
      const auto& nz = w_.nz[id];
      Real ax = 0;
      if (4 * cnt > nf_) {
        ax = dotFixed<N>(&w_.CrT(0, i), w_.x.data());
      } else {
        for (int c = 0; c < cnt; ++c) ax += w_.CrT(nz[c], i) * w_.x(nz[c]);
      }
      const Real lo = w_.clo(i), hi = w_.chi(i);
      if (!(ax < lo) && !(ax > hi)) continue;
      const bool below = ax < lo;
      const Real v = below ? lo - ax : ax - hi;
      const Real v_scaled = v / w_.c_norm(i);
      // Not more violated than the best so far: the row cannot win, whatever its scale.
      // Tested before the scale sum (a gather over the row), the same choice either way.
      if (!(v_scaled > worst)) continue;
      Real sc = 0;
      for (int c = 0; c < cnt; ++c) sc += absr(w_.CrT(nz[c], i) * w_.x(nz[c]));
      if (v > tol * maxr(1.0, maxr(sc, absr(below ? lo : hi)))) {
        worst = v_scaled;
        id_out = id;
        side_out = below ? kLower : kUpper;
      }
    }
    for (int k = 0; k < n; ++k) {
      const int id = idBound(k);
      if (w_.state[id] != kInactive) continue;
      const int j = w_.free_index[k];
      const Real xk = w_.x(k), lo = p_.lb(j), hi = p_.ub(j);
      if (xk < lo) {
        const Real v = lo - xk;
        if (v > tol * maxr(1.0, absr(lo)) && v > worst) {
          worst = v;
          id_out = id;
          side_out = kLower;
        }
      } else if (xk > hi) {
        const Real v = xk - hi;
        if (v > tol * maxr(1.0, absr(hi)) && v > worst) {
          worst = v;
          id_out = id;
          side_out = kUpper;
        }
      }
    }
    return id_out >= 0;
  }

  /// Rows whose coefficients all vanish after eliminating fixed variables: check once.
  bool constantRowsFeasible() {
    for (int i = 0; i < ni_; ++i) {
      if (w_.c_norm(i) != 0) continue;
      Real sc = 1;
      if (finite(w_.clo(i))) sc = maxr(sc, absr(w_.clo(i)));
      if (finite(w_.chi(i))) sc = maxr(sc, absr(w_.chi(i)));
      if (w_.clo(i) > s_.primal_tol * sc || w_.chi(i) < -s_.primal_tol * sc) return false;
    }
    return true;
  }

  /// KKT residual of the current (x, u) on the active set: r_d = N u - (H x + f) into
  /// w_.t0. Returns the scale of the terms of H x + f - N u (not of their sum, which
  /// cancels at the optimum): rounding of H x alone is ~1e-16 |H||x| (1e-9 absolute on S1).
  Real kktResidual() {
    const int n = nf_, q = w_.q;
    auto& rd = w_.t0;
    Real g_scale = 1;
    // Fixed-length kernels: the padding rows of Hr, ArT, CrT are zero (reduce()), so rd's
    // padding stays at zero.
    for (int a = 0; a < n; ++a) rd(a) = -w_.fr(a);
    for (int b = 0; b < n; ++b) {
      const Real xb = w_.x(b);
      axpyFixed<N>(rd.data(), &w_.Hr(0, b), -xb);
    }
    for (int a = 0; a < n; ++a) g_scale = maxr(g_scale, absr(w_.fr(a)));
    for (int b = 0; b < n; ++b) g_scale = maxr(g_scale, w_.h_col_inf(b) * absr(w_.x(b)));
    for (int k = 0; k < q; ++k) {
      const int id = w_.act_id[k];
      const Real us = w_.u(k) * w_.act_side[k];
      if (id < ne_) {
        axpyFixed<N>(rd.data(), &w_.ArT(0, id), us);
        g_scale = maxr(g_scale, absr(us) * w_.a_inf(id));
      } else if (id < ne_ + ni_) {
        axpyFixed<N>(rd.data(), &w_.CrT(0, id - ne_), us);
        g_scale = maxr(g_scale, absr(us) * w_.c_inf(id - ne_));
      } else {
        rd(id - ne_ - ni_) += us;
        g_scale = maxr(g_scale, absr(us));
      }
    }
    return g_scale;
  }

  /// One Newton step on the KKT system of the current active set, r_d in w_.t0 (from
  /// kktResidual), r_p = b - n^T x of the active rows, with the GI factors
  /// (J^T N = [R; 0], J^T H J = I):
  ///   dx = J [R^-T r_p; (J^T r_d)_2],  du = R^-1 (R^-T r_p - (J^T r_d)_1).
  /// The system is linear, so from any (x, u) one step lands on the minimiser of the QP
  /// restricted to the active set (up to rounding): refinement and the hot start.
  void kktCorrect() {
    const int n = nf_, q = w_.q;
    auto& rd = w_.t0;
    auto& v = w_.t1;
    // v = R^-T r_p (forward substitution).
    for (int k = 0; k < q; ++k) {
      const Real rp = -slack(w_.act_id[k], w_.act_side[k]);
      Real val = rp;
      for (int i = 0; i < k; ++i) val -= w_.R(i, k) * v(i);
      v(k) = val / w_.R(k, k);
    }
    // w = J^T r_d into d.
    jt(rd.data(), w_.d.data());
    // dx = J [v; w2]
    for (int j = q; j < n; ++j) v(j) = w_.d(j);
    for (int j = 0; j < n; ++j) w_.t2(j) = v(j);
    jmul(w_.t2.data(), rd.data());  // rd is free now
    for (int a = 0; a < n; ++a) w_.x(a) += rd(a);
    // du = R^-1 (v - w1)
    for (int i = q - 1; i >= 0; --i) {
      Real val = v(i) - w_.d(i);
      for (int k = i + 1; k < q; ++k) val -= w_.R(i, k) * w_.r(k);
      w_.r(i) = val / w_.R(i, i);
    }
    for (int k = 0; k < q; ++k) w_.u(k) += w_.r(k);
  }

  /// KKT iterative refinement on the current active set using the GI factors.
  void refine() {
    const int n = nf_, q = w_.q;
    for (int step = 0; step < s_.refinement_steps; ++step) {
      const Real g_scale = kktResidual();
      // Already 100x inside the tolerance (the usual case): stop. The final check on the
      // original problem still decides the status.
      Real rd_max = 0, rp_rel = 0;
      for (int a = 0; a < n; ++a) rd_max = maxr(rd_max, absr(w_.t0(a)));
      for (int k = 0; k < q; ++k) {
        const int id = w_.act_id[k];
        rp_rel = maxr(rp_rel,
                      absr(slack(id, w_.act_side[k])) / rowScale(id, rowBound(id, w_.act_side[k])));
      }
      if (rd_max <= 1e-2 * s_.dual_tol * g_scale && rp_rel <= 1e-2 * s_.primal_tol) break;
      kktCorrect();
    }
  }

  Status iterate() {
    const int n = nf_;
    const int total = ne_ + ni_ + n;
    for (int i = 0; i < total; ++i) w_.state[i] = kInactive;
    w_.q = 0;
    w_.q_eq = 0;
    // J starts as J0, implicitly (no copy); R needs no clearing: adds write whole columns.
    w_.n_ops = 0;
    w_.n_refl = 0;
    w_.j_explicit = false;
    w_.impl_cost = w_.n_dense * (w_.n_dense + 1) / 2 + n;
    // The fixed-length kernels of the explicit J (axpyFixed) read and write the padding
    // entries nf..N-1 of these vectors: start them at zero (a previous solve may have had
    // more free variables), so they only ever receive exact zeros.
    for (int k = n; k < N; ++k) w_.d(k) = w_.z(k) = w_.t0(k) = w_.t1(k) = w_.t2(k) = w_.x(k) = 0;
    if (!constantRowsFeasible()) {
      res_.message = "a constraint row on fixed variables only is violated";
      return Status::kInfeasible;
    }
    // Unconstrained minimiser x = -H^-1 f = -J0 J0^T f.
    j0t(w_.fr.data(), w_.t0.data());
    j0mul(w_.t0.data(), w_.x.data());
    for (int a = 0; a < n; ++a) w_.x(a) = -w_.x(a);
    // Equalities first (never dropped afterwards), entered as one block: each row goes
    // straight into the factors (d = J^T n, one Householder reflector, as the hot start
    // does) and a single KKT step (kktCorrect) moves x from the unconstrained minimiser to
    // the minimiser on all of them. Entering them one GI step each computed a primal and a
    // dual direction per row that the next row made obsolete: on S1 (6 rows of eq. 4) the
    // block costs ~14 k instructions against ~31 k (issue 7). A row dependent on the rows
    // before it (S3's priority rows, eq. 13-14) is set aside and checked after the step:
    // redundant if the minimiser meets it, else the equalities are inconsistent.
    int n_dep = 0;
    std::array<int, MaxEq + 1> dep{};
    for (int i = 0; i < ne_; ++i) {
      const Real ax = rowDot(i, w_.x);
      const std::int8_t side = ax - w_.br(i) > 0 ? kUpper : kLower;
      if (w_.a_norm(i) == 0) {
        if (absr(w_.br(i)) <= s_.primal_tol * maxr(1.0, absr(w_.br(i)))) {
          w_.state[i] = kRedundant;
          ++res_.n_eq_dropped;
          continue;
        }
        res_.message = "equality row on fixed variables only is violated";
        return Status::kInfeasible;
      }
      if (res_.iterations >= s_.max_iterations) return limit();
      ++res_.iterations;
      ++steps_;
      if (!enterDirect(i, side)) dep[n_dep++] = i;
    }
    w_.q_eq = w_.q;
    if (w_.q > 0) {
      kktResidual();
      kktCorrect();
    }
    for (int k = 0; k < n_dep; ++k) {
      const int i = dep[k];
      if (absr(slack(i, kLower)) > s_.primal_tol * rowScale(i, w_.br(i))) {
        res_.message = "equality constraints are inconsistent";
        return Status::kInfeasible;
      }
      w_.state[i] = kRedundant;
      ++res_.n_eq_dropped;
    }
    // Warm start: the previous active inequalities go straight into the factorisation.
    if (s_.warm_start) {
      const Step st = hotStart();
      if (st == Step::kLimit) return limit();
    }
    // Step budget (Settings::step_budget): checked only here, between constraint entries,
    // so a budget-limited solve always stops at a GI S-pair (x the minimiser on the
    // working set, u_ineq >= 0: the exact optimum of the QP with those constraints as
    // equalities). The next solve's hot start re-enters that set; on the same problem it
    // needs no drops and GI continues with a strictly larger dual objective, and the first
    // entry after the hot start is always taken, so repeated solves converge. The entry
    // in progress finishes (its partial steps and drops can take the count past the budget).
    int entries = 0;
    for (int pass = 0; pass < 4; ++pass) {
      int id;
      std::int8_t side = kLower;
      while (mostViolated(id, side)) {
        if (entries++ > 0 && budgetHit()) return budget();
        const Step st = enter(id, side);
        if (st == Step::kLimit) return limit();
        if (st == Step::kInfeasible) return infeasible();
      }
      if (pass == 0) {
        // GI's own accuracy is usually enough: run the final check on the original
        // problem (needed for the result anyway) and refine only if it fails.
        assemble();
        if (withinTolerance()) return Status::kOptimal;
      }
      refine();
      undefer();  // x moved: re-check the rows set aside too
      assembled_ = false;
      if (!mostViolated(id, side)) return Status::kOptimal;  // re-check after refinement
    }
    return Status::kOptimal;  // final KKT check decides
  }

  Status limit() {
    res_.message = "iteration limit";
    return Status::kIterationLimit;
  }
  Status budget() {
    res_.message = "step budget reached (GI iterate, working set kept)";
    return Status::kBudgetReached;
  }
  Status infeasible() {
    res_.message = "violated constraint is dependent on the active set with no droppable row";
    return Status::kInfeasible;
  }

  void finishInvalid() {
    res_.x.setZero();
    res_.objective = 0;
    res_.primal_residual = res_.dual_residual = res_.complementarity = kInf;
    res_.n_active = 0;
    w_.prev_count = 0;
    w_.prev_partial = false;
    w_.factor_valid = false;
  }

  bool withinTolerance() const {
    return res_.primal_residual <= s_.primal_tol && res_.dual_residual <= s_.dual_tol &&
           res_.complementarity <= s_.dual_tol;
  }

  /// Result x, multipliers and residuals (on the original problem) from the iterate.
  void assemble() {
    res_.y_eq.setZero();
    res_.y_ineq.setZero();
    res_.y_bound.setZero();
    // Primal: free from the iterate, fixed from lb.
    for (int j = 0; j < N; ++j) {
      const int k = w_.reduced_index[j];
      res_.x(j) = k >= 0 ? w_.x(k) : p_.lb(j);
    }
    // Multipliers: GI gives H x + f = sum u_k n_k with n_k = side_k a_k,
    // so y (OSQP sign) = -side_k u_k.
    int n_act = 0;
    for (int k = 0; k < w_.q; ++k) {
      const int id = w_.act_id[k];
      const Real y = -w_.act_side[k] * w_.u(k);
      if (id < ne_) {
        res_.y_eq(id) = y;
      } else if (id < ne_ + ni_) {
        res_.y_ineq(id - ne_) = y;
        ++n_act;
      } else {
        res_.y_bound(w_.free_index[id - ne_ - ni_]) = y;
        ++n_act;
      }
    }
    res_.n_active = n_act;
    // Fixed variables: multiplier from stationarity of their own row.
    for (int j = 0; j < N; ++j) {
      if (!w_.fixed[j]) continue;
      Real g = p_.f(j);
      for (int i = 0; i < N; ++i) g += p_.H(j, i) * res_.x(i);
      for (int i = 0; i < ne_; ++i) g += p_.A_eq(i, j) * res_.y_eq(i);
      for (int i = 0; i < ni_; ++i) g += p_.C(i, j) * res_.y_ineq(i);
      res_.y_bound(j) = -g;
    }
    residualsImpl(p_, res_);
    assembled_ = true;
  }

  void finish(Status st) {
    if (!assembled_) assemble();
    if (st == Status::kOptimal) {
      if (!withinTolerance()) {
        st = Status::kNumericalFailure;
        res_.message = "refined solution misses the KKT tolerance";
      }
    }
    res_.status = st;
    // Remember the active inequalities for the next warm start: from a good solve, or
    // the working set a budget-limited one reached (the next solve continues from it).
    w_.prev_count = 0;
    w_.prev_partial = st == Status::kBudgetReached;
    if (st == Status::kOptimal || st == Status::kBudgetReached) {
      for (int k = w_.q_eq; k < w_.q; ++k) {
        const int id = w_.act_id[k];
        const int pid = id < ne_ + ni_ ? id - ne_ : MaxIneq + w_.free_index[id - ne_ - ni_];
        w_.prev_id[w_.prev_count] = pid;
        w_.prev_side[w_.prev_count] = w_.act_side[k];
        ++w_.prev_count;
      }
    }
  }
};

}  // namespace detail

/// Solve the QP. No allocation, no exceptions; iteration limit always enforced.
/// Returns result.status. Workspace carries the warm-start active set and the factorisation.
template <int N, int MaxEq, int MaxIneq>
Status solve(const Problem<N, MaxEq, MaxIneq>& problem, const Settings& settings,
             Workspace<N, MaxEq, MaxIneq>& workspace, Result<N, MaxEq, MaxIneq>& result) {
  detail::Engine<N, MaxEq, MaxIneq> engine(problem, settings, workspace, result);
  engine.run();
  return result.status;
}

}  // namespace wbc::qp
