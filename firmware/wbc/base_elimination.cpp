#include "wbc/base_elimination.hpp"

#include <cmath>

namespace wbc {

namespace {

using Real = qp::Real;
using Mat6 = Eigen::Matrix<Real, kNb, kNb>;
using Mat6Y = Eigen::Matrix<Real, kNb, kNy>;

/// M = L L^T by hand (6 x 6, column by column); false unless M is positive definite.
bool cholesky6(const Mat6& M, Mat6& L) {
  L.setZero();
  for (int j = 0; j < kNb; ++j) {
    Real d = M(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0) || !std::isfinite(d)) return false;
    L(j, j) = std::sqrt(d);
    const Real inv = Real(1) / L(j, j);
    for (int i = j + 1; i < kNb; ++i) {
      Real v = M(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v * inv;
    }
  }
  return true;
}

/// b <- M^-1 b with M = L L^T (forward, then back substitution).
template <class Vec>
void solve6(const Mat6& L, Vec&& b) {
  for (int i = 0; i < kNb; ++i) {
    Real v = b[i];
    for (int k = 0; k < i; ++k) v -= L(i, k) * b[k];
    b[i] = v / L(i, i);
  }
  for (int i = kNb - 1; i >= 0; --i) {
    Real v = b[i];
    for (int k = i + 1; k < kNb; ++k) v -= L(k, i) * b[k];
    b[i] = v / L(i, i);
  }
}

}  // namespace

bool eliminateBase(const qp::S1Problem& px, qp::S1rProblem& py, BaseElimination& e) {
  if (px.n_eq != kNeqDyn || px.n_ineq < 0 || px.n_ineq + kNb > qp::kS1rMaxIneq) return false;
  Mat6 L;
  if (!cholesky6(px.A_eq.template leftCols<kNb>(), L)) return false;
  // T = -M_bb^-1 A_y column by column, t = M_bb^-1 b (eq. 4: M_bb a_b + A_y y = b).
  for (int c = 0; c < kNy; ++c) {
    e.T.col(c) = -px.A_eq.col(kNb + c);
    solve6(L, e.T.col(c));
  }
  e.t = px.b_eq.template head<kNb>();
  solve6(L, e.t);

  // Cost. H_y = H_yy + T^T H_by + H_yb T + T^T H_bb T = H_yy + W + W^T with
  // W = T^T S, S = H_bb T / 2 + H_by; the upper triangle is formed and mirrored, so H_y is
  // exactly symmetric (the solver checks it).
  const auto H_bb = px.H.template topLeftCorner<kNb, kNb>();
  const Mat6Y S = Real(0.5) * H_bb.lazyProduct(e.T) + px.H.template block<kNb, kNy>(0, kNb);
  const Eigen::Matrix<Real, kNy, kNb> TT = e.T.transpose();
  // W is formed in py.H itself and symmetrised in place (each pair (i, j), (j, i) is read
  // before either is written): a 24 x 24 temporary was 4.6 kB of the tick's stack.
  py.H.noalias() = TT.lazyProduct(S);
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i <= j; ++i) {
      const Real v = px.H(kNb + i, kNb + j) + (py.H(i, j) + py.H(j, i));
      py.H(i, j) = v;
      py.H(j, i) = v;
    }
  // f_y = f_y + T^T (H_bb t + f_b) + H_yb t.
  const Eigen::Matrix<Real, kNb, 1> Ht = H_bb.lazyProduct(e.t);
  const Eigen::Matrix<Real, kNb, 1> g = Ht + px.f.template head<kNb>();
  py.f = px.f.template tail<kNy>() + TT.lazyProduct(g) +
         px.H.template block<kNy, kNb>(kNb, 0).lazyProduct(e.t);
  e.objective_offset = Real(0.5) * e.t.dot(Ht) + px.f.template head<kNb>().dot(e.t);

  // Inequality rows: c^T x = (c_y^T + c_b^T T) y + c_b^T t. The friction rows (eq. 10) act on
  // forces only and are copied; the torque rows carry M_ab and are transformed.
  py.n_eq = 0;
  const int ni = px.n_ineq;
  for (int i = 0; i < ni; ++i) {
    const Eigen::Matrix<Real, 1, kNb> cb = px.C.template block<1, kNb>(i, 0);
    py.C.row(i) = px.C.template block<1, kNy>(i, kNb);
    py.c_lo[i] = px.c_lo[i];
    py.c_hi[i] = px.c_hi[i];
    if (cb.isZero(0)) continue;
    py.C.row(i).noalias() += cb.lazyProduct(e.T);
    const Real shift = cb.dot(e.t);
    py.c_lo[i] -= shift;  // -inf stays -inf
    py.c_hi[i] -= shift;
  }
  // Eq. 12 on the base accelerations: lb_b <= T y + t <= ub_b.
  for (int k = 0; k < kNb; ++k) {
    py.C.row(ni + k) = e.T.row(k);
    py.c_lo[ni + k] = px.lb[k] - e.t[k];
    py.c_hi[ni + k] = px.ub[k] - e.t[k];
  }
  py.n_ineq = ni + kNb;
  e.n_ineq_x = ni;
  py.lb = px.lb.template tail<kNy>();
  py.ub = px.ub.template tail<kNy>();
  return true;
}

void recoverX(const BaseElimination& e, const Eigen::Matrix<qp::Real, kNy, 1>& y,
              Eigen::Matrix<qp::Real, kNx, 1>& x) {
  x.template head<kNb>() = e.T.lazyProduct(y) + e.t;
  x.template tail<kNy>() = y;
}

}  // namespace wbc
