#include "wbc/wbc_solver.hpp"

#include <array>
#include <chrono>

namespace wbc {

namespace {

// The cost is accumulated in the solver's precision (double) even in a float build:
// J^T J formed in float is indefinite at the 1e-7 level, far above the 1e-12 regulariser
// of S3's first level, and the QP would (rightly) reject H as not positive definite.
using HessQ = Eigen::Matrix<qp::Real, kNv, kNv>;
using GradQ = Eigen::Matrix<qp::Real, kNv, 1>;

static_assert(kNineq <= qp::kS1MaxIneq, "the QP shapes must hold the friction and torque rows");

/// Common constraint block of every level: eq. 4 (first rows), eq. 10, the torque rows
/// (addition, after eq. 10's; `with_torque` false leaves them out), eq. 11-12.
template <class Problem>
void setConstraints(const WbcTasks& t, bool with_torque, Problem& qp) {
  qp.n_eq = kNeqDyn;
  qp.A_eq.template topRows<kNeqDyn>() = t.A_dyn.template cast<qp::Real>();
  qp.b_eq.template head<kNeqDyn>() = t.b_dyn.template cast<qp::Real>();
  qp.n_ineq = kNfric;
  qp.C.template topRows<kNfric>() = t.C_fric.template cast<qp::Real>();
  qp.c_lo.template head<kNfric>() = t.c_lo.template cast<qp::Real>();
  qp.c_hi.template head<kNfric>() = t.c_hi.template cast<qp::Real>();
  if (with_torque && t.n_tau_rows == kNtau) {
    qp.n_ineq = kNineq;
    qp.C.template middleRows<kNtau>(kNfric) = t.C_tau.template cast<qp::Real>();
    qp.c_lo.template segment<kNtau>(kNfric) = t.tau_lo.template cast<qp::Real>();
    qp.c_hi.template segment<kNtau>(kNfric) = t.tau_hi.template cast<qp::Real>();
  }
  qp.lb = t.lb.template cast<qp::Real>();
  qp.ub = t.ub.template cast<qp::Real>();
}

/// Accumulates w * ||A qdd - b||^2 of the contact rows into (Hqq, fq) (halved form).
void addContact(const WbcTasks& t, qp::Real w, HessQ& Hqq, GradQ& fq) {
  for (int r = 0; r < t.n_contact_rows; r += 3) {
    const Eigen::Matrix<qp::Real, 3, kNv> J =
        t.A_contact.template block<3, kNv>(r, 0).template cast<qp::Real>();
    // J^T J on J's nonzero columns only, upper triangle mirrored: a foot's Jacobian
    // touches the 6 base columns and its own leg's 3 (9 of 18), so this is ~135
    // multiply-adds per foot. `Hqq += w J^T J` went through Eigen's blocked GEMM (18 x 3
    // x 18 is above its lazy-product threshold): ~5.8 k instructions per foot, 23 k of
    // every four-feet tick (callgrind, issue 7).
    std::array<int, kNv> nz{};
    int cnt = 0;
    for (int c = 0; c < kNv; ++c)
      if (J(0, c) != 0 || J(1, c) != 0 || J(2, c) != 0) nz[static_cast<std::size_t>(cnt++)] = c;
    const Eigen::Matrix<qp::Real, 3, 1> b =
        t.b_contact.template segment<3>(r).template cast<qp::Real>();
    for (int ia = 0; ia < cnt; ++ia) {
      const int a = nz[static_cast<std::size_t>(ia)];
      const Eigen::Matrix<qp::Real, 3, 1> wa = w * J.col(a);
      fq[a] -= wa.dot(b);
      for (int ib = 0; ib <= ia; ++ib) {
        const int c = nz[static_cast<std::size_t>(ib)];
        const qp::Real v = wa.dot(J.col(c));
        Hqq(c, a) += v;
        if (c != a) Hqq(a, c) += v;
      }
    }
  }
}

void addOrientation(const WbcTasks& t, qp::Real w, HessQ& Hqq, GradQ& fq) {
  for (int k = 0; k < 3; ++k) Hqq(3 + k, 3 + k) += w;
  fq.template segment<3>(3) -= w * t.b_orientation.template cast<qp::Real>();
}

void addPosture(const WbcTasks& t, qp::Real w, HessQ& Hqq, GradQ& fq) {
  for (int k = 0; k < kNj; ++k) Hqq(6 + k, 6 + k) += w;
  fq.template segment<kNj>(6) -= w * t.b_posture.template cast<qp::Real>();
}

/// H = blkdiag(Hqq + lambda I, lambda I) (forces carry only the regulariser), f = [fq; 0].
template <class Problem>
void setCost(const HessQ& Hqq, const GradQ& fq, qp::Real lambda, Problem& qp) {
  qp.H.setZero();
  qp.H.template topLeftCorner<kNv, kNv>() = Hqq;
  for (int k = 0; k < kNx; ++k) qp.H(k, k) += lambda;
  qp.f.setZero();
  qp.f.template head<kNv>() = fq;
}

/// Largest violation of each constraint class of eq. 10-12 and the torque rows by x
/// (absolute, in the rows' units). Only a budget-limited (kPartial) solution can violate
/// them beyond the solver's 1e-9 relative tolerance.
template <class Problem, class Vec>
void setViolations(const Problem& qp, const Vec& x, WbcSolveInfo& info) {
  const auto rowViolation = [&](int i) {
    const qp::Real cx = qp.C.row(i).dot(x);
    return std::fmax(qp::Real(0), std::fmax(qp.c_lo[i] - cx, cx - qp.c_hi[i]));
  };
  qp::Real fric = 0, tau = 0, qdd = 0, force = 0;
  for (int i = 0; i < qp.n_ineq; ++i) {
    if (i < kNfric)
      fric = std::fmax(fric, rowViolation(i));
    else
      tau = std::fmax(tau, rowViolation(i));
  }
  for (int j = 0; j < kNx; ++j) {
    const qp::Real v = std::fmax(qp::Real(0), std::fmax(qp.lb[j] - x[j], x[j] - qp.ub[j]));
    if (j < kNv)
      qdd = std::fmax(qdd, v);
    else
      force = std::fmax(force, v);
  }
  info.viol_friction = Scalar(fric);
  info.viol_torque = Scalar(tau);
  info.viol_qdd_bound = Scalar(qdd);
  info.viol_force_bound = Scalar(force);
}

void clearViolations(WbcSolveInfo& info) {
  info.viol_friction = info.viol_torque = info.viol_qdd_bound = info.viol_force_bound = 0;
}

}  // namespace

void WbcStack::reset() {
  // In place: assigning a fresh Workspace{} built a 55 kB temporary on the tick's stack
  // (scripts/tick_stack.sh) on every stand-up -> active transition and stack switch.
  qp::resetWorkspace(s1r_ws_);
  for (auto& w : s3_ws_) qp::resetWorkspace(w);
}

void WbcStack::solveS1(const WbcTasks& t, const ControllerParams& p, VecX& x, WbcSolveInfo& info) {
  HessQ Hqq = HessQ::Zero();
  GradQ fq = GradQ::Zero();
  addContact(t, p.w_contact, Hqq, fq);                // eq. 7, weight w_c
  addOrientation(t, p.w_orientation, Hqq, fq);        // eq. 8, weight w_bl
  addPosture(t, p.w_posture, Hqq, fq);                // eq. 9
  setCost(Hqq, fq, qp::Real(p.regularization), s1_);  // + lambda ||x||^2 (eq. 13)
  setConstraints(t, true, s1_);
  settings_.step_budget = p.qp_step_budget;
  clearViolations(info);
  info.torque_rows = s1_.n_ineq > kNfric;
  info.torque_rows_dropped = false;
  info.levels = 1;
  info.eq_dropped[0] = 0;
  const auto t0 = std::chrono::steady_clock::now();
  // M_bb not positive definite (a broken model) is an invalid problem, as the solver says
  // of an H that is not.
  qp::Status st = qp::Status::kInvalidInput;
  int iterations = 0;
  if (eliminateBase(s1_, s1r_, elim_)) {
    st = qp::solve(s1r_, settings_, s1r_ws_, s1r_res_);
    iterations = s1r_res_.iterations;
    if (st == qp::Status::kInfeasible && info.torque_rows) {
      // The torque rows can make eq. 4 unreachable (the weight needs more torque than the
      // drives have): solve the paper's problem instead and let the drives clip, as without
      // the rows (the safety's torque_limit_time still watches the clipping).
      s1_.n_ineq = kNfric;
      info.torque_rows_dropped = true;
      if (eliminateBase(s1_, s1r_, elim_)) {
        st = qp::solve(s1r_, settings_, s1r_ws_, s1r_res_);
        iterations += s1r_res_.iterations;
      }
    }
  }
  info.solve_ns[0] =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  info.qp_status[0] = st;
  info.iterations[0] = iterations;
  if (st != qp::Status::kOptimal && st != qp::Status::kBudgetReached) {
    info.status = WbcStatus::kFailed;
    return;
  }
  Eigen::Matrix<qp::Real, kNx, 1> x_full;
  recoverX(elim_, s1r_res_.x, x_full);
  info.primal_residual = Scalar(s1r_res_.primal_residual);
  info.objective = Scalar(s1r_res_.objective + elim_.objective_offset);
  x = x_full.template cast<Scalar>();
  if (st == qp::Status::kOptimal) {
    info.status = WbcStatus::kOk;
  } else {
    // The GI iterate: the exact minimiser of the QP with the constraints entered so far
    // (eq. 4 met by construction); rows not yet entered are violated (reported on S1's own
    // rows, not hidden).
    info.status = WbcStatus::kPartial;
    setViolations(s1_, x_full, info);
  }
}

void WbcStack::solveS3(const WbcTasks& t, const ControllerParams& p, VecX& x, WbcSolveInfo& info) {
  info.torque_rows = t.n_tau_rows == kNtau;
  info.torque_rows_dropped = false;
  // S3 is not bounded (yet): each level re-enters 6 + up to 15 priority equalities, one
  // step each, so an S1-sized budget would cut nearly every level; the timing logs and
  // the budget's measurements are S1 (tests/timing/README.md "Deterministic
  // figures").
  settings_.step_budget = 0;
  clearViolations(info);
  solveS3Levels(t, p, info.torque_rows, x, info);
  if (info.status == WbcStatus::kFailed && info.torque_rows) {
    // As in S1: the torque rows made the first level infeasible; the paper's cascade
    // instead, the drives clip (torque_limit_time watches that).
    info.torque_rows_dropped = true;
    solveS3Levels(t, p, false, x, info);
  }
}

void WbcStack::solveS3Levels(const WbcTasks& t, const ControllerParams& p, bool with_torque,
                             VecX& x, WbcSolveInfo& info) {
  info.levels = 0;
  info.primal_residual = 0;
  info.status = WbcStatus::kFailed;
  info.contact_exact = false;
  for (int k = 0; k < 3; ++k) {
    info.iterations[k] = 0;
    info.solve_ns[k] = 0;
    info.eq_dropped[k] = 0;
  }
  qp::S3Problem& qp = s3_;
  setConstraints(t, with_torque, qp);
  Eigen::Matrix<qp::Real, kNx, 1> x_prev = Eigen::Matrix<qp::Real, kNx, 1>::Zero();
  bool have = false;

  // Solves level `level` with the first `n_eq` equality rows; false if not optimal.
  const auto solveLevel = [&](int level, int n_eq) {
    HessQ Hqq = HessQ::Zero();
    GradQ fq = GradQ::Zero();
    if (level == 0) addContact(t, 1.0, Hqq, fq);
    if (level == 1) addOrientation(t, 1.0, Hqq, fq);
    if (level == 2) addPosture(t, 1.0, Hqq, fq);
    // eq. 13's lambda, divided by the level's S1 weight: each task is then regularised
    // exactly as much, relative to itself, as in S1, so S1 and S3 are comparable and the
    // upper levels are not traded against a regulariser 1e6 times stronger than in S1.
    const qp::Real w = level == 0 ? p.w_contact : (level == 1 ? p.w_orientation : p.w_posture);
    setCost(Hqq, fq, qp::Real(p.regularization) / w, qp);
    qp.n_eq = n_eq;
    const auto t0 = std::chrono::steady_clock::now();
    const qp::Status st = qp::solve(qp, settings_, s3_ws_[level], s3_res_[level]);
    info.solve_ns[level] +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count();
    const auto& res = s3_res_[level];
    ++info.levels;
    info.qp_status[level] = st;
    info.iterations[level] += res.iterations;
    info.eq_dropped[level] = res.n_eq_dropped;
    if (st != qp::Status::kOptimal) return false;
    x_prev = res.x;
    have = true;
    info.primal_residual = std::fmax(info.primal_residual, Scalar(res.primal_residual));
    info.objective = Scalar(res.objective);
    return true;
  };
  // eq. 13: the contact rows as equalities A_c x = b (b = A_c x_1* after level 1).
  const auto addContactRows = [&](int n_eq, const qp::Real* x1) {
    for (int r = 0; r < t.n_contact_rows; ++r) {
      qp.A_eq.row(n_eq).setZero();
      qp.A_eq.row(n_eq).template head<kNv>() = t.A_contact.row(r).template cast<qp::Real>();
      qp.b_eq[n_eq] = x1 != nullptr ? qp::Real(qp.A_eq.row(n_eq).head<kNv>().dot(
                                          Eigen::Map<const Eigen::Matrix<qp::Real, kNv, 1>>(x1)))
                                    : qp::Real(t.b_contact[r]);
      ++n_eq;
    }
    return n_eq;
  };

  int n_eq = kNeqDyn;
  // Level 1 (contacts). The contact task is normally achievable exactly (zero foot
  // acceleration within the friction cones), and then its optimal set is exactly
  // {A_c x = b_c}: try level 2 with those equalities first and skip the level-1 QP. Only
  // if that is infeasible is level 1 solved as the least-squares QP of eq. 13.
  bool level2_done = false;
  bool level2_broken = false;  // failed for a reason other than inexact contacts
  if (p.s3_exact_contact && t.n_contact_rows > 0) {
    const int n = addContactRows(n_eq, nullptr);
    if (solveLevel(1, n)) {
      n_eq = n;
      level2_done = true;
      info.contact_exact = true;
    } else {
      level2_broken = info.qp_status[1] != qp::Status::kInfeasible;
    }
  }
  if (!level2_done) {
    if (!solveLevel(0, n_eq)) {
      // A budget-limited level is not optimal: the cascade falls back to the level above
      // (kFallback, below); when the first level is budget-limited its GI iterate is used.
      if (s3_res_[0].status == qp::Status::kBudgetReached) {
        x = s3_res_[0].x.template cast<Scalar>();
        info.status = WbcStatus::kPartial;
        setViolations(qp, s3_res_[0].x, info);
      }
      return;  // otherwise the first level failed: no usable solution
    }
    n_eq = addContactRows(n_eq, s3_res_[0].x.data());
    if (level2_broken || !solveLevel(1, n_eq)) {
      x = x_prev.template cast<Scalar>();  // fall back to the level above, flagged
      info.status = WbcStatus::kFallback;
      return;
    }
  }
  // eq. 13: level 3 keeps level 2's optimum of the orientation rows.
  for (int k = 0; k < 3; ++k) {
    qp.A_eq.row(n_eq).setZero();
    qp.A_eq(n_eq, 3 + k) = 1;
    qp.b_eq[n_eq] = x_prev[3 + k];
    ++n_eq;
  }
  if (!solveLevel(2, n_eq)) {
    x = x_prev.template cast<Scalar>();
    info.status = have ? WbcStatus::kFallback : WbcStatus::kFailed;
    return;
  }
  x = x_prev.template cast<Scalar>();
  info.status = WbcStatus::kOk;
}

}  // namespace wbc
