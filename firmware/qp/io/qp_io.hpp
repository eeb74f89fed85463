// firmware/qp/io — HOST-ONLY plain-text QP instance format (see ../README.md).
//
// Uses std::vector / std::string / iostreams: never link this into the firmware image.
// Readers: tests/qp, the benchmark and the wbc-qp tool. Writer: the benchmark's instance
// generator and (later) the controller's recorder on the host side.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "qp/qp_solver.hpp"

namespace wbc::qp::io {

/// A QP of any size, row-major dense storage.
struct DenseQp {
  std::string name;  ///< from the "name" keyword or the file name
  int n = 0, n_eq = 0, n_ineq = 0;
  std::vector<double> H;              ///< n*n, row-major
  std::vector<double> f;              ///< n
  std::vector<double> A_eq, b_eq;     ///< n_eq*n, n_eq
  std::vector<double> C, c_lo, c_hi;  ///< n_ineq*n, n_ineq, n_ineq
  std::vector<double> lb, ub;         ///< n
  // Optional reference data recorded with the instance (NaN / empty if absent).
  std::string expect_status;  ///< e.g. "optimal", "infeasible"
  double expect_objective = std::numeric_limits<double>::quiet_NaN();
};

/// Parse a file. On error returns false and sets `error` to "file:line: message".
bool loadQp(const std::string& path, DenseQp& qp, std::string& error);
/// Parse from text (name used in error messages).
bool parseQp(const std::string& text, const std::string& source_name, DenseQp& qp,
             std::string& error);
/// Write in the same format (17 significant digits: round-trips exactly).
bool saveQp(const std::string& path, const DenseQp& qp, std::string& error);
std::string formatQp(const DenseQp& qp);

/// Copy into a fixed-size problem. Variables beyond qp.n are padded as fixed at 0
/// (eliminated by the solver, so padding does not change the solution). False if too big.
template <int N, int MaxEq, int MaxIneq>
bool toProblem(const DenseQp& qp, Problem<N, MaxEq, MaxIneq>& p) {
  if (qp.n > N || qp.n_eq > MaxEq || qp.n_ineq > MaxIneq) return false;
  p = Problem<N, MaxEq, MaxIneq>{};
  const int n = qp.n;
  p.H.setZero();
  p.f.setZero();
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) p.H(i, j) = (i < n && j < n) ? qp.H[i * n + j] : (i == j ? 1 : 0);
    p.f(i) = i < n ? qp.f[i] : 0;
    p.lb(i) = i < n ? qp.lb[i] : 0;
    p.ub(i) = i < n ? qp.ub[i] : 0;
  }
  p.n_eq = qp.n_eq;
  for (int r = 0; r < qp.n_eq; ++r) {
    for (int j = 0; j < n; ++j) p.A_eq(r, j) = qp.A_eq[r * n + j];
    p.b_eq(r) = qp.b_eq[r];
  }
  p.n_ineq = qp.n_ineq;
  for (int r = 0; r < qp.n_ineq; ++r) {
    for (int j = 0; j < n; ++j) p.C(r, j) = qp.C[r * n + j];
    p.c_lo(r) = qp.c_lo[r];
    p.c_hi(r) = qp.c_hi[r];
  }
  return true;
}

/// Copy a fixed-size problem out (first n variables).
template <int N, int MaxEq, int MaxIneq>
DenseQp fromProblem(const Problem<N, MaxEq, MaxIneq>& p, int n = N, const std::string& name = "") {
  DenseQp qp;
  qp.name = name;
  qp.n = n;
  qp.n_eq = p.n_eq;
  qp.n_ineq = p.n_ineq;
  qp.H.resize(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) qp.H[i * n + j] = p.H(i, j);
  for (int i = 0; i < n; ++i) {
    qp.f.push_back(p.f(i));
    qp.lb.push_back(p.lb(i));
    qp.ub.push_back(p.ub(i));
  }
  for (int r = 0; r < p.n_eq; ++r) {
    for (int j = 0; j < n; ++j) qp.A_eq.push_back(p.A_eq(r, j));
    qp.b_eq.push_back(p.b_eq(r));
  }
  for (int r = 0; r < p.n_ineq; ++r) {
    for (int j = 0; j < n; ++j) qp.C.push_back(p.C(r, j));
    qp.c_lo.push_back(p.c_lo(r));
    qp.c_hi.push_back(p.c_hi(r));
  }
  return qp;
}

}  // namespace wbc::qp::io
