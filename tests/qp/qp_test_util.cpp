// tests/qp — helpers (host only).
#include "qp_test_util.hpp"

#include <libalglib/optimization.h>
#include <algorithm>

namespace wbc::qp::test {

double objectiveOf(const io::DenseQp& qp, const Eigen::VectorXd& x) {
  const int n = qp.n;
  double o = 0;
  for (int i = 0; i < n; ++i) {
    double hx = 0;
    for (int j = 0; j < n; ++j) hx += qp.H[i * n + j] * x(j);
    o += 0.5 * x(i) * hx + qp.f[i] * x(i);
  }
  return o;
}

Kkt checkKkt(const io::DenseQp& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& y_eq,
             const Eigen::VectorXd& y_ineq, const Eigen::VectorXd& y_bound) {
  Kkt k;
  const int n = qp.n;
  Eigen::VectorXd g(n);
  double scale = 1;
  for (int i = 0; i < n; ++i) {
    double hx = 0, habs = 0;
    for (int j = 0; j < n; ++j) {
      hx += qp.H[i * n + j] * x(j);
      habs += std::fabs(qp.H[i * n + j] * x(j));
    }
    g(i) = hx + qp.f[i] + y_bound(i);
    scale = std::max({scale, habs, std::fabs(qp.f[i]), std::fabs(y_bound(i))});
  }
  double ymax = 1;
  auto row = [&](const std::vector<double>& A, int r, double y, double& ax, double& sabs) {
    ax = 0;
    sabs = 0;
    for (int j = 0; j < n; ++j) {
      ax += A[r * n + j] * x(j);
      sabs += std::fabs(A[r * n + j] * x(j));
      g(j) += A[r * n + j] * y;
      scale = std::max(scale, std::fabs(A[r * n + j] * y));
    }
  };
  auto side = [&](double y, double lo, double hi, double v, double sc) {
    ymax = std::max(ymax, std::fabs(y));
    if (std::isfinite(lo)) k.primal = std::max(k.primal, (lo - v) / sc);
    if (std::isfinite(hi)) k.primal = std::max(k.primal, (v - hi) / sc);
    if (lo == hi) return;
    if (y > 0) {
      if (!std::isfinite(hi))
        k.dual_sign = std::max(k.dual_sign, y);
      else
        k.complementarity =
            std::max(k.complementarity, y * std::fabs(hi - v) / (std::max(1.0, y) * sc));
    } else if (y < 0) {
      if (!std::isfinite(lo))
        k.dual_sign = std::max(k.dual_sign, -y);
      else
        k.complementarity =
            std::max(k.complementarity, -y * std::fabs(v - lo) / (std::max(1.0, -y) * sc));
    }
  };
  for (int r = 0; r < qp.n_eq; ++r) {
    double ax, sabs;
    row(qp.A_eq, r, y_eq(r), ax, sabs);
    const double sc = std::max({1.0, sabs, std::fabs(qp.b_eq[r])});
    k.primal = std::max(k.primal, std::fabs(ax - qp.b_eq[r]) / sc);
  }
  for (int r = 0; r < qp.n_ineq; ++r) {
    double ax, sabs;
    row(qp.C, r, y_ineq(r), ax, sabs);
    double sc = std::max(1.0, sabs);
    if (std::isfinite(qp.c_lo[r])) sc = std::max(sc, std::fabs(qp.c_lo[r]));
    if (std::isfinite(qp.c_hi[r])) sc = std::max(sc, std::fabs(qp.c_hi[r]));
    side(y_ineq(r), qp.c_lo[r], qp.c_hi[r], ax, sc);
  }
  for (int j = 0; j < n; ++j) {
    double sc = std::max(1.0, std::fabs(x(j)));
    if (std::isfinite(qp.lb[j])) sc = std::max(sc, std::fabs(qp.lb[j]));
    if (std::isfinite(qp.ub[j])) sc = std::max(sc, std::fabs(qp.ub[j]));
    side(y_bound(j), qp.lb[j], qp.ub[j], x(j), sc);
  }
  k.stationarity = g.lpNorm<Eigen::Infinity>() / scale;
  k.dual_sign /= ymax;
  k.primal = std::max(0.0, k.primal);
  k.objective = objectiveOf(qp, x);
  return k;
}

io::DenseQp randomQp(std::mt19937_64& rng, const RandomQpOptions& o) {
  std::normal_distribution<double> N01(0, 1);
  std::uniform_real_distribution<double> U01(0, 1);
  const int n = o.n;
  io::DenseQp qp;
  qp.n = n;
  qp.n_eq = o.n_eq;
  qp.n_ineq = o.n_ineq;
  // H = Q diag(10^(cond_exp * u)) Q^T: strictly convex with a chosen conditioning.
  Eigen::MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = N01(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
  Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd ev(n);
  for (int i = 0; i < n; ++i) ev(i) = std::pow(10.0, o.cond_exp * U01(rng));
  Eigen::MatrixXd H = Q * ev.asDiagonal() * Q.transpose();
  H = 0.5 * (H + H.transpose());
  qp.H.resize(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) qp.H[i * n + j] = H(i, j);
  Eigen::VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0(i) = N01(rng);
  // f pushes the unconstrained minimiser far away, so many constraints become active.
  qp.f.resize(n);
  for (int i = 0; i < n; ++i) qp.f[i] = 3.0 * N01(rng) * std::sqrt(ev.maxCoeff());
  qp.A_eq.resize(static_cast<size_t>(o.n_eq) * n);
  qp.b_eq.resize(o.n_eq);
  for (int r = 0; r < o.n_eq; ++r) {
    double ax = 0;
    for (int j = 0; j < n; ++j) {
      qp.A_eq[r * n + j] = N01(rng);
      ax += qp.A_eq[r * n + j] * x0(j);
    }
    qp.b_eq[r] = ax;
  }
  qp.C.resize(static_cast<size_t>(o.n_ineq) * n);
  qp.c_lo.resize(o.n_ineq);
  qp.c_hi.resize(o.n_ineq);
  for (int r = 0; r < o.n_ineq; ++r) {
    double ax = 0;
    for (int j = 0; j < n; ++j) {
      qp.C[r * n + j] = N01(rng);
      ax += qp.C[r * n + j] * x0(j);
    }
    qp.c_lo[r] = ax - 0.5 * U01(rng);
    qp.c_hi[r] = ax + 0.5 * U01(rng);
    if (U01(rng) < o.frac_one_sided) {
      if (U01(rng) < 0.5)
        qp.c_lo[r] = -INFINITY;
      else
        qp.c_hi[r] = INFINITY;
    }
  }
  qp.lb.assign(n, -INFINITY);
  qp.ub.assign(n, INFINITY);
  for (int j = 0; j < n; ++j) {
    const double u = U01(rng);
    if (u < o.frac_fixed) {
      qp.lb[j] = qp.ub[j] = x0(j);
    } else if (u < o.frac_fixed + o.frac_bounded) {
      qp.lb[j] = x0(j) - U01(rng);
      qp.ub[j] = x0(j) + U01(rng);
    }
  }
  return qp;
}

AlglibResult solveAlglib(const io::DenseQp& qp_in, const std::string& algo, double eps) {
  AlglibResult out;
  // Jacobi scaling x = D y, D_i = 1/sqrt(H_ii): an equivalent QP (same objective values)
  // without the 1e12 spread of the diagonal (S1: forces carry only lambda = 1e-6), which
  // otherwise stops ALGLIB's solvers ~1e-4 short of the optimum.
  const int n = qp_in.n;
  std::vector<double> D(n);
  for (int i = 0; i < n; ++i) D[i] = 1.0 / std::sqrt(std::max(qp_in.H[i * n + i], 1e-300));
  io::DenseQp qp = qp_in;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) qp.H[i * n + j] *= D[i] * D[j];
    qp.f[i] *= D[i];
    qp.lb[i] /= D[i];
    qp.ub[i] /= D[i];
  }
  for (int r = 0; r < qp.n_eq; ++r)
    for (int j = 0; j < n; ++j) qp.A_eq[r * n + j] *= D[j];
  for (int r = 0; r < qp.n_ineq; ++r)
    for (int j = 0; j < n; ++j) qp.C[r * n + j] *= D[j];
  alglib::minqpstate st;
  alglib::minqpreport rep;
  alglib::minqpcreate(n, st);
  alglib::real_2d_array H;
  H.setlength(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) H[i][j] = qp.H[i * n + j];
  alglib::minqpsetquadraticterm(st, H, false);
  alglib::real_1d_array f, lb, ub, s;
  f.setlength(n);
  lb.setlength(n);
  ub.setlength(n);
  s.setlength(n);
  for (int i = 0; i < n; ++i) {
    f[i] = qp.f[i];
    lb[i] = std::isfinite(qp.lb[i]) ? qp.lb[i] : alglib::fp_neginf;
    ub[i] = std::isfinite(qp.ub[i]) ? qp.ub[i] : alglib::fp_posinf;
    s[i] = 1.0;
  }
  alglib::minqpsetlinearterm(st, f);
  alglib::minqpsetbc(st, lb, ub);
  const int m = qp.n_eq + qp.n_ineq;
  if (m > 0) {
    alglib::real_2d_array A;
    alglib::real_1d_array al, au;
    A.setlength(m, n);
    al.setlength(m);
    au.setlength(m);
    for (int r = 0; r < qp.n_eq; ++r) {
      for (int j = 0; j < n; ++j) A[r][j] = qp.A_eq[r * n + j];
      al[r] = au[r] = qp.b_eq[r];
    }
    for (int r = 0; r < qp.n_ineq; ++r) {
      for (int j = 0; j < n; ++j) A[qp.n_eq + r][j] = qp.C[r * n + j];
      al[qp.n_eq + r] = std::isfinite(qp.c_lo[r]) ? qp.c_lo[r] : alglib::fp_neginf;
      au[qp.n_eq + r] = std::isfinite(qp.c_hi[r]) ? qp.c_hi[r] : alglib::fp_posinf;
    }
    alglib::minqpsetlc2dense(st, A, al, au, m);
  }
  alglib::minqpsetscale(st, s);
  if (algo == "bleic") {
    alglib::minqpsetalgobleic(st, 0.0, 0.0, eps, 0);
  } else if (algo == "aul") {
    alglib::minqpsetalgodenseaul(st, eps, 1e4, 10);
  } else {
    alglib::minqpsetalgodenseipm(st, eps);
  }
  alglib::minqpoptimize(st);
  alglib::real_1d_array x;
  alglib::minqpresults(st, x, rep);
  out.termination = static_cast<int>(rep.terminationtype);
  out.ok = rep.terminationtype > 0;
  out.x.resize(n);
  for (int i = 0; i < n; ++i) out.x(i) = D[i] * x[i];
  out.objective = objectiveOf(qp_in, out.x);
  return out;
}

}  // namespace wbc::qp::test
