// tests/qp — self-contained, physically shaped S1 instances (paper eq. 4, 7-12, 15).
//
// Until the generated HyQ model is linked here, a HyQ-like point-mass model is built
// directly: base (70 kg, diag inertia) with four 3-DoF legs (HAA about x, HFE/KFE about y,
// 0.35 m links, 3 kg thigh / 1 kg shank point masses). For every body point,
// J = [I, -[p]x, a_k x (p - o_k) per upstream joint] (W = base origin, DESIGN.md), so M,
// h (gravity), foot Jacobians and the floating-base rows are mutually consistent.
// The cost follows S1 (eq. 15): contact tasks 1e6, orientation 1e3, postural 1, plus
// lambda = 1e-6 on every variable (eq. 13, Table 2) => H = blkdiag(H_qq, 1e-6 I).
#include <Eigen/Dense>
#include <cmath>

#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Mat3x18 = Eigen::Matrix<double, 3, 18>;

Matrix3d skew(const Vector3d& p) {
  Matrix3d s;
  s << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  return s;
}
Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
Matrix3d rotY(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }

struct PointJac {
  Vector3d p;
  Mat3x18 J;
};

// Point at distance `along` on link `link` (0 thigh, 1 shank) of leg `leg`, in W.
PointJac legPoint(const Matrix3d& W_R_B, int leg, const Vector3d& q, int link, double along) {
  const double sx = (leg == 0 || leg == 1) ? 1.0 : -1.0;  // LF, RF front
  const double sy = (leg == 0 || leg == 2) ? 1.0 : -1.0;  // LF, LH left
  const Vector3d hip(0.37 * sx, 0.21 * sy, 0.0);
  const double l1 = 0.35;  // thigh length [m]; the shank point is given by `along`
  const Matrix3d R0 = rotX(q(0));
  const Matrix3d R1 = R0 * rotY(q(1));
  const Matrix3d R2 = R1 * rotY(q(2));
  const Vector3d knee = hip + R1 * Vector3d(0, 0, -l1);
  Vector3d p = link == 0 ? Vector3d(hip + R1 * Vector3d(0, 0, -along))
                         : Vector3d(knee + R2 * Vector3d(0, 0, -along));
  // Axes and origins in B.
  const Vector3d a0 = Vector3d::UnitX(), a1 = R0 * Vector3d::UnitY(), a2 = a1;
  PointJac out;
  out.J.setZero();
  const Vector3d W_p = W_R_B * p;
  out.p = W_p;
  out.J.block<3, 3>(0, 0).setIdentity();
  out.J.block<3, 3>(0, 3) = -skew(W_p);
  out.J.col(6 + 3 * leg + 0) = W_R_B * a0.cross(p - hip);
  out.J.col(6 + 3 * leg + 1) = W_R_B * a1.cross(p - hip);
  if (link == 1) out.J.col(6 + 3 * leg + 2) = W_R_B * a2.cross(p - knee);
  return out;
}

}  // namespace

io::DenseQp assembleS1(const Eigen::Matrix<double, 18, 18>& M,
                       const Eigen::Matrix<double, 18, 1>& h,
                       const std::array<Eigen::Matrix<double, 3, 18>, 4>& Jc,
                       const Eigen::Matrix<double, 3, 18>& Ja,
                       const std::array<Eigen::Vector3d, 4>& Jdv, const S1State& s,
                       std::mt19937_64& rng, S1Tasks* tasks) {
  std::normal_distribution<double> N01(0, 1);
  if (tasks) *tasks = S1Tasks{};
  const double t = s.t;
  constexpr int kN = 30, kQ = 18;
  io::DenseQp qp;
  qp.n = kN;
  qp.n_eq = 6;
  qp.n_ineq = 16;
  Eigen::Matrix<double, kN, kN> H = Eigen::Matrix<double, kN, kN>::Zero();
  Eigen::Matrix<double, kN, 1> f = Eigen::Matrix<double, kN, 1>::Zero();
  // Contact tasks (eq. 7): || J_c qdd + Jdot v ||^2, weight 1e6, stance feet only.
  for (int leg = 0; leg < 4; ++leg) {
    if (!s.stance[leg]) continue;
    H.topLeftCorner<kQ, kQ>() += 1e6 * Jc[leg].transpose() * Jc[leg];
    f.head<kQ>() += 1e6 * Jc[leg].transpose() * Jdv[leg];
    if (tasks) {
      for (int r = 0; r < 3; ++r) {
        tasks->contact_rows.push_back(Jc[leg].row(r).transpose());
        tasks->contact_ref.push_back(-Jdv[leg](r));
      }
    }
  }
  // Orientation task (eq. 8): || J_ang qdd - a_ref ||^2, weight 1e3.
  {
    Vector3d a_ref(3.0 * std::sin(2 * M_PI * 0.7 * t), 2.0 * std::cos(2 * M_PI * 0.5 * t), 0.5);
    a_ref += 0.1 * Vector3d(N01(rng), N01(rng), N01(rng));
    H.topLeftCorner<kQ, kQ>() += 1e3 * Ja.transpose() * Ja;
    f.head<kQ>() -= 1e3 * Ja.transpose() * a_ref;
    if (tasks) {
      tasks->Ja = Ja;
      tasks->a_ref = a_ref;
    }
  }
  // Postural task (eq. 9): || qdd_a - qdd_ref ||^2, weight 1.
  for (int j = 0; j < 12; ++j) {
    const double ref = 20.0 * std::sin(2 * M_PI * 2.0 * t + 0.5 * j) + 0.5 * N01(rng);
    H(6 + j, 6 + j) += 1.0;
    f(6 + j) -= ref;
    if (tasks) tasks->posture_ref(j) = ref;
  }
  H += 1e-6 * Eigen::Matrix<double, kN, kN>::Identity();  // lambda (eq. 13, Table 2)
  qp.H.resize(kN * kN);
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) qp.H[i * kN + j] = 0.5 * (H(i, j) + H(j, i));
  qp.f.assign(f.data(), f.data() + kN);
  // Floating-base dynamics (eq. 4): M_fb qdd - J_c,fb^T F = -h_fb.
  qp.A_eq.assign(6 * kN, 0.0);
  qp.b_eq.resize(6);
  for (int r = 0; r < 6; ++r) {
    for (int j = 0; j < kQ; ++j) qp.A_eq[r * kN + j] = M(r, j);
    for (int leg = 0; leg < 4; ++leg)
      for (int c = 0; c < 3; ++c) qp.A_eq[r * kN + kQ + 3 * leg + c] = -Jc[leg](c, r);
    qp.b_eq[r] = -h(r);
  }
  // Friction pyramids (eq. 10) on flat ground: |F_t,x|, |F_t,y| <= sqrt(2)/2 mu F_n.
  const double mu = 0.8, k = std::sqrt(2.0) / 2.0 * mu;
  qp.C.assign(16 * kN, 0.0);
  qp.c_lo.assign(16, -INFINITY);
  qp.c_hi.assign(16, 0.0);
  for (int leg = 0; leg < 4; ++leg)
    for (int r = 0; r < 4; ++r) {
      const int row = 4 * leg + r;
      const int fx = kQ + 3 * leg, fy = fx + 1, fz = fx + 2;
      qp.C[row * kN + (r < 2 ? fx : fy)] = (r % 2 == 0) ? 1.0 : -1.0;
      qp.C[row * kN + fz] = -k;
    }
  // Bounds (eq. 11, 12; Table 2). Swing feet: forces fixed at zero.
  qp.lb.assign(kN, -500.0);
  qp.ub.assign(kN, 500.0);
  for (int leg = 0; leg < 4; ++leg) {
    const int fx = kQ + 3 * leg;
    if (s.stance[leg]) {
      qp.lb[fx] = qp.lb[fx + 1] = -1000.0;
      qp.ub[fx] = qp.ub[fx + 1] = 1000.0;
      qp.lb[fx + 2] = 20.0;
      qp.ub[fx + 2] = 1000.0;
    } else {
      for (int c = 0; c < 3; ++c) qp.lb[fx + c] = qp.ub[fx + c] = 0.0;
    }
  }
  return qp;
}

io::DenseQp s1Qp(std::mt19937_64& rng, const S1State& s, unsigned model_seed, S1Tasks* tasks) {
  (void)model_seed;
  std::normal_distribution<double> N01(0, 1);
  const double t = s.t;
  constexpr int kQ = 18;
  // Smoothly varying state: body sway and leg swing.
  const Matrix3d W_R_B =
      rotX(0.05 * std::sin(2 * M_PI * 0.7 * t)) * rotY(0.04 * std::sin(2 * M_PI * 0.5 * t + 0.3));
  std::array<Vector3d, 4> q;
  for (int leg = 0; leg < 4; ++leg) {
    const double ph = 2 * M_PI * 2.0 * t + (leg == 0 || leg == 3 ? 0 : M_PI);
    const double front = (leg == 0 || leg == 1) ? 1.0 : -1.0;
    q[leg] = Vector3d(0.05 * std::sin(ph), front * (0.6 + 0.15 * std::sin(ph)),
                      -front * (1.3 + 0.2 * std::cos(ph)));
  }
  // Mass matrix and gravity from point masses + base rigid body.
  Eigen::Matrix<double, kQ, kQ> M = Eigen::Matrix<double, kQ, kQ>::Zero();
  Eigen::Matrix<double, kQ, 1> h = Eigen::Matrix<double, kQ, 1>::Zero();
  const double m_base = 70.0;
  const Vector3d g_W(0, 0, -9.81);
  {
    Mat3x18 Jv = Mat3x18::Zero(), Jw = Mat3x18::Zero();
    Jv.block<3, 3>(0, 0).setIdentity();
    Jw.block<3, 3>(0, 3).setIdentity();
    const Matrix3d I_W = W_R_B * Vector3d(2.0, 6.0, 7.0).asDiagonal() * W_R_B.transpose();
    M += m_base * Jv.transpose() * Jv + Jw.transpose() * I_W * Jw;
    h += -m_base * Jv.transpose() * g_W;
  }
  std::array<Mat3x18, 4> Jc;
  for (int leg = 0; leg < 4; ++leg) {
    const PointJac th = legPoint(W_R_B, leg, q[leg], 0, 0.17);
    const PointJac sh = legPoint(W_R_B, leg, q[leg], 1, 0.17);
    const PointJac ft = legPoint(W_R_B, leg, q[leg], 1, 0.35);
    M += 3.0 * th.J.transpose() * th.J + 1.0 * sh.J.transpose() * sh.J;
    h += -(3.0 * th.J.transpose() + 1.0 * sh.J.transpose()) * g_W;
    Jc[leg] = ft.J;
  }
  for (int j = 6; j < kQ; ++j) M(j, j) += 0.02;  // link rotational inertia + rotor inertia
  // Coriolis / centrifugal: small smooth term [N, N m].
  for (int j = 0; j < kQ; ++j) h(j) += 2.0 * std::sin(3.1 * t + 0.7 * j);

  std::array<Vector3d, 4> Jdv;
  for (int leg = 0; leg < 4; ++leg) {
    Jdv[leg] =
        Vector3d(0.3 * std::sin(5 * t + leg), 0.3 * std::cos(4 * t + leg), 0.2 * std::sin(6 * t));
    Jdv[leg] += 0.01 * Vector3d(N01(rng), N01(rng), N01(rng));
  }
  Mat3x18 Ja = Mat3x18::Zero();
  Ja.block<3, 3>(0, 3).setIdentity();
  return assembleS1(M, h, Jc, Ja, Jdv, s, rng, tasks);
}

S1State s1Schedule(bool trot, int k) {
  S1State s;
  s.t = 1e-3 * k;
  if (trot) {
    // 2 Hz swing frequency (Table 2): 250 ms per diagonal pair, 20 ms four-feet
    // double-support at each switch.
    const int ph = k % 500;
    if (ph >= 20 && ph < 250)
      s.stance = {true, false, false, true};  // LF+RH stance
    else if (ph >= 270)
      s.stance = {false, true, true, false};  // RF+LH stance
  }
  return s;
}

std::vector<io::DenseQp> s1Sequence(bool trot, int ticks, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<io::DenseQp> seq;
  seq.reserve(ticks);
  for (int k = 0; k < ticks; ++k) {
    seq.push_back(s1Qp(rng, s1Schedule(trot, k)));
    seq.back().name = std::string(trot ? "trot" : "stand") + "_" + std::to_string(k);
  }
  return seq;
}

}  // namespace wbc::qp::test
