// The algorithms, run once on traced scalars (tracer.hpp).
//
// Base position and base linear velocity are zero by contract, so the base
// pose enters only through W_R_B: everything is computed relative to the base
// and rotated to W at the end.
//
//  - kinematics per leg in B: joint origins p_j, body orientations R_j, axes
//    z_j, foot point, leg Jacobian columns z_j x (p_foot - p_j);
//  - RNEA (h) in body-local frames, where link offsets, centres of mass,
//    inertias and joint axes are constants, mostly sparse, so the tracer folds
//    most products away. The base origin accelerates at -g, so each body force
//    includes its weight; the foot acceleration of the same pass, with the
//    offset removed, is Jdot*v (v_dot = 0);
//  - CRBA (M) with composite bodies (mass, first moment, inertia about the
//    joint origin) in local frames; the momenta of composite j under a unit
//    rate of joint j are carried up the chain for the M_ij and to B for the
//    base coupling; the whole-robot composite in B gives the base block;
//  - g from the composite first moments and gravity rotated into each frame.
//
// Coordinates: M and h are first formed for v_B = (B_v_B, B_omega_B, qd) and
// then mapped with T = diag(W_R_B, W_R_B, I): M = T M_B T^T, h = T h_B. For h
// this is exact because the map's time derivative acts only on the base linear
// velocity, which is zero.
#include "generate.hpp"

// GCC 12 at -O3 reports a false -Wrestrict inside std::string's operator+
// (GCC bug 105329) for the "literal" + std::string used to name outputs.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "tracer.hpp"

namespace wbc::codegen {

namespace {

constexpr const char* kLegNames[4] = {"LF", "RF", "LH", "RH"};

/// sin/cos for the generated code. In double: Cody-Waite reduction by pi/2
/// (two-part constant, accurate for |x| < 2^20 rad) and the fdlibm minimax
/// kernels on [-pi/4, pi/4] (error about 1 ulp), inline and branch-light:
/// about a third of the cost of a libm sincos call, which was ~15% of the
/// bundle. The two calls on the same angle share the reduction after
/// inlining. Float builds use std::sin/std::cos.
constexpr const char* kSinCos = R"(namespace {

#if defined(WBC_USE_FLOAT) && WBC_USE_FLOAT
inline Scalar fastSin(Scalar x) { return std::sin(x); }
inline Scalar fastCos(Scalar x) { return std::cos(x); }
#else
struct Reduced {
  double r;     // x - n pi/2, in [-pi/4, pi/4]
  unsigned q;   // n mod 4
};
inline Reduced reducePio2(double x) {
  // Round x * 2/pi to the nearest integer with the 1.5 * 2^52 trick (no libm
  // call, default rounding mode).
  const double n = (x * 6.36619772367581382433e-01 + 6755399441055744.0) - 6755399441055744.0;
  const double r = (x - n * 1.57079632673412561417e+00) - n * 6.07710050650619224932e-11;
  return {r, static_cast<unsigned>(static_cast<long long>(n)) & 3u};
}
inline double kernelSin(double r) {
  const double z = r * r;
  return r + r * z *
                 (-1.66666666666666324348e-01 +
                  z * (8.33333333332248946124e-03 +
                       z * (-1.98412698298579493134e-04 +
                            z * (2.75573137070700676789e-06 +
                                 z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
}
inline double kernelCos(double r) {
  const double z = r * r;
  return 1.0 - 0.5 * z +
         z * z *
             (4.16666666666666019037e-02 +
              z * (-1.38888888888741095749e-03 +
                   z * (2.48015872894767294178e-05 +
                        z * (-2.75573143513906633035e-07 +
                             z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
}
inline double fastSin(double x) {
  const Reduced a = reducePio2(x);
  const double s = kernelSin(a.r), c = kernelCos(a.r);
  return a.q == 0 ? s : a.q == 1 ? c : a.q == 2 ? -s : -c;
}
inline double fastCos(double x) {
  const Reduced a = reducePio2(x);
  const double s = kernelSin(a.r), c = kernelCos(a.r);
  return a.q == 0 ? c : a.q == 1 ? -s : a.q == 2 ? -c : s;
}
#endif

}  // namespace

)";
constexpr const char* kJointNames[3] = {"HAA", "HFE", "KFE"};

/// Rotation about a unit axis by the angle with cosine c and sine s. Exact
/// (and sparse) when the axis is a signed coordinate axis.
SMat3 axisRot(SymAlgebra& A, const Eigen::Vector3d& axis, Sym c, Sym s) {
  Tracer& t = A.t;
  const Sym one = Tracer::k(1.0), zero = Tracer::k(0.0);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(axis(i)) == 1.0 && axis.squaredNorm() == 1.0) {
      const Sym sn = axis(i) > 0 ? s : t.neg(s);
      const Sym msn = axis(i) > 0 ? t.neg(s) : s;
      if (i == 0) return {one, zero, zero, zero, c, msn, zero, sn, c};
      if (i == 1) return {c, zero, sn, zero, one, zero, msn, zero, c};
      return {c, msn, zero, sn, c, zero, zero, zero, one};
    }
  }
  // Rodrigues: c I + s [a]x + (1 - c) a a^T.
  const Sym omc = t.sub(one, c);
  const double a[3] = {axis(0), axis(1), axis(2)};
  const double ax[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
  SMat3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Sym e = t.add(t.mul(s, Tracer::k(ax[3 * i + j])), t.mul(omc, Tracer::k(a[i] * a[j])));
      if (i == j) e = t.add(e, c);
      R[static_cast<size_t>(3 * i + j)] = e;
    }
  return R;
}

/// m (|c|^2 I - c c^T): the parallel-axis term of a point mass at c.
SMat3 pointInertia(SymAlgebra& A, Sym m, const SVec3& c) {
  Tracer& t = A.t;
  const Sym xx = t.mul(c[0], c[0]), yy = t.mul(c[1], c[1]), zz = t.mul(c[2], c[2]);
  const Sym xy = t.neg(t.mul(m, t.mul(c[0], c[1])));
  const Sym xz = t.neg(t.mul(m, t.mul(c[0], c[2])));
  const Sym yz = t.neg(t.mul(m, t.mul(c[1], c[2])));
  return {t.mul(m, t.add(yy, zz)), xy, xz, xy, t.mul(m, t.add(xx, zz)), yz, xz, yz,
          t.mul(m, t.add(xx, yy))};
}

/// 18x18 of traced scalars (row-major).
struct SymMat18 {
  std::array<Sym, 324> d{};
  Sym& operator()(int i, int j) { return d[static_cast<size_t>(18 * i + j)]; }
};

/// Per-leg traced quantities, all in B.
struct LegTrace {
  std::array<SVec3, 3> p;     ///< joint origins [m]
  std::array<SMat3, 3> R;     ///< body orientations B_R_body
  std::array<SVec3, 3> z;     ///< joint axes
  SVec3 foot;                 ///< foot point [m]
  std::array<SVec3, 3> Jcol;  ///< B_J_leg columns
};

struct Inputs {
  std::array<Sym, 12> c, s, qd;
  SMat3 R;       ///< W_R_B
  SVec3 omegaW;  ///< W_omega_B
};

std::string idx(const char* base, int i, int j) {
  return std::string(base) + "(" + std::to_string(i) + ", " + std::to_string(j) + ")";
}

/// Forward kinematics of leg `leg` from joint cos/sin (no base state needed).
LegTrace legForward(SymAlgebra& A, const QuadrupedModel& m, int leg, const Sym* c, const Sym* s) {
  LegTrace L;
  SMat3 Rprev = SymAlgebra::eye();
  SVec3 pprev = SymAlgebra::zero();
  for (int j = 0; j < 3; ++j) {
    const Body& b = m.bodies[static_cast<size_t>(1 + 3 * leg + j)];
    const size_t ju = static_cast<size_t>(j);
    L.p[ju] = A.add(pprev, A.mul(Rprev, SymAlgebra::k(b.P_p_J)));
    const SMat3 P = A.mul(Rprev, SymAlgebra::k(b.P_R_J));
    L.z[ju] = A.mul(P, SymAlgebra::k(b.axis));
    L.R[ju] = A.mul(P, axisRot(A, b.axis, c[j], s[j]));
    Rprev = L.R[ju];
    pprev = L.p[ju];
  }
  L.foot = A.add(L.p[2], A.mul(L.R[2], SymAlgebra::k(m.foot_in_body[static_cast<size_t>(leg)])));
  for (size_t j = 0; j < 3; ++j) L.Jcol[j] = A.cross(L.z[j], A.sub(L.foot, L.p[j]));
  return L;
}

Inputs makeInputs(Tracer& t, SymAlgebra& A, bool withVelocity) {
  Inputs in;
  // Evaluation point for the self-check: identity orientation, zero angles.
  const Sym qw = t.input("in.W_q_B.w()", 1.0), qx = t.input("in.W_q_B.x()", 0.0),
            qy = t.input("in.W_q_B.y()", 0.0), qz = t.input("in.W_q_B.z()", 0.0);
  // Unit-quaternion formula scaled by 2/|q|^2: a slightly denormalized input
  // still gives an orthonormal matrix (to first order) at the cost of one division.
  const Sym n = t.add(t.add(t.mul(qw, qw), t.mul(qx, qx)), t.add(t.mul(qy, qy), t.mul(qz, qz)));
  const Sym sc = t.div(Tracer::k(2.0), n);
  const Sym xx = t.mul(sc, t.mul(qx, qx)), yy = t.mul(sc, t.mul(qy, qy)),
            zz = t.mul(sc, t.mul(qz, qz));
  const Sym xy = t.mul(sc, t.mul(qx, qy)), xz = t.mul(sc, t.mul(qx, qz)),
            yz = t.mul(sc, t.mul(qy, qz));
  const Sym wx = t.mul(sc, t.mul(qw, qx)), wy = t.mul(sc, t.mul(qw, qy)),
            wz = t.mul(sc, t.mul(qw, qz));
  const Sym one = Tracer::k(1.0);
  in.R = {t.sub(one, t.add(yy, zz)), t.sub(xy, wz), t.add(xz, wy), t.add(xy, wz),
          t.sub(one, t.add(xx, zz)), t.sub(yz, wx), t.sub(xz, wy), t.add(yz, wx),
          t.sub(one, t.add(xx, yy))};
  for (int i = 0; i < 12; ++i) {
    const Sym q = t.input("in.q[" + std::to_string(i) + "]", 0.0);
    in.c[static_cast<size_t>(i)] = t.cos(q);
    in.s[static_cast<size_t>(i)] = t.sin(q);
    in.qd[static_cast<size_t>(i)] =
        withVelocity ? t.input("in.qd[" + std::to_string(i) + "]", 0.0) : Tracer::k(0.0);
  }
  for (int i = 0; i < 3; ++i) {
    in.omegaW[static_cast<size_t>(i)] =
        withVelocity ? t.input("in.W_omega_B[" + std::to_string(i) + "]", 0.0) : Tracer::k(0.0);
  }
  (void)A;
  return in;
}

/// Kinematics outputs shared by kinematics() and dynamics().
void outputRotation(Tracer& t, const Inputs& in, const std::string& kin) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      t.output(idx((kin + ".W_R_B").c_str(), i, j), SymAlgebra::at(in.R, i, j));
}

/// Kinematics outputs of leg l (emitted while the leg's values are fresh).
void outputLegKinematics(Tracer& t, SymAlgebra& A, const Inputs& in, const LegTrace& L, int l,
                         const std::string& kin) {
  const std::string li = "[" + std::to_string(l) + "]";
  const SVec3 Wf = A.mul(in.R, L.foot);
  const SVec3 Wh = A.mul(in.R, L.p[0]);
  for (int i = 0; i < 3; ++i) {
    const size_t iu = static_cast<size_t>(i);
    const std::string ci = "[" + std::to_string(i) + "]";
    t.output(kin + ".B_p_foot" + li + ci, L.foot[iu]);
    t.output(kin + ".W_p_foot" + li + ci, Wf[iu]);
    t.output(kin + ".B_p_hip" + li + ci, L.p[0][iu]);
    t.output(kin + ".W_p_hip" + li + ci, Wh[iu]);
    for (int j = 0; j < 3; ++j)
      t.output(idx((kin + ".B_J_leg" + li).c_str(), i, j), L.Jcol[static_cast<size_t>(j)][iu]);
  }
}

/// W_J_foot of leg l: [I, -[W_p_foot]x, W_R_B B_J_leg in the leg's columns].
void outputFootJacobian(Tracer& t, SymAlgebra& A, const Inputs& in, const LegTrace& L, int l) {
  const Sym zero = Tracer::k(0.0);
  const SVec3 Wf = A.mul(in.R, L.foot);
  const std::string Jn = "dyn.W_J_foot[" + std::to_string(l) + "]";
  std::array<SVec3, 3> WJc;
  for (size_t j = 0; j < 3; ++j) WJc[j] = A.mul(in.R, L.Jcol[j]);
  std::array<std::array<Sym, 18>, 3> J;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      J[static_cast<size_t>(i)][static_cast<size_t>(j)] = Tracer::k(i == j ? 1.0 : 0.0);
    const Sym row[3][3] = {
        {zero, Wf[2], t.neg(Wf[1])}, {t.neg(Wf[2]), zero, Wf[0]}, {Wf[1], t.neg(Wf[0]), zero}};
    for (int j = 0; j < 3; ++j) J[static_cast<size_t>(i)][static_cast<size_t>(3 + j)] = row[i][j];
    for (int c = 6; c < 18; ++c) {
      const int leg = (c - 6) / 3;
      J[static_cast<size_t>(i)][static_cast<size_t>(c)] =
          leg == l ? WJc[static_cast<size_t>((c - 6) % 3)][static_cast<size_t>(i)] : zero;
    }
  }
  for (int c = 0; c < 18; ++c)  // column-major, as stored
    for (int i = 0; i < 3; ++i)
      t.output(idx(Jn.c_str(), i, c), J[static_cast<size_t>(i)][static_cast<size_t>(c)]);
}

struct Traced {
  std::string code;
  int statements = 0;
  Eigen::Matrix<double, 18, 18> M_eval;  ///< M at the evaluation point
};

Traced traceKinematics(const QuadrupedModel& m) {
  Tracer t;
  SymAlgebra A{t};
  const Inputs in = makeInputs(t, A, false);
  std::array<LegTrace, 4> legs;
  for (int l = 0; l < 4; ++l)
    legs[static_cast<size_t>(l)] =
        legForward(A, m, l, &in.c[static_cast<size_t>(3 * l)], &in.s[static_cast<size_t>(3 * l)]);
  outputRotation(t, in, "out");
  for (int l = 0; l < 4; ++l) outputLegKinematics(t, A, in, legs[static_cast<size_t>(l)], l, "out");
  return {t.code("  "), t.liveStatements(), {}};
}

/// Rigid-body spatial quantities of a composite body about a frame origin, in
/// that frame's axes: mass [kg], first moment h = m c [kg m], rotational
/// inertia J about the origin [kg m^2].
struct Composite {
  Sym m;
  SVec3 h;
  SMat3 J;
};

/// The joint transform of body b: child axes in parent axes E = C Rot(q), and
/// the (constant) child origin r in the parent frame.
struct JointX {
  SMat3 C, Rot;
  SVec3 r;
};

SVec3 toChild(SymAlgebra& A, const JointX& X, const SVec3& v) {
  return A.mulT(X.Rot, A.mulT(X.C, v));
}
SVec3 toParent(SymAlgebra& A, const JointX& X, const SVec3& v) {
  return A.mul(X.C, A.mul(X.Rot, v));
}

/// Composite of a child (its own frame) moved into the parent frame:
/// h' = E h + m r, J' = E J E^T + 2 (r.h_E) I - r h_E^T - h_E r^T + m (|r|^2 I - r r^T).
Composite toParent(SymAlgebra& A, const JointX& X, const Composite& c) {
  Tracer& t = A.t;
  const SVec3 hE = toParent(A, X, c.h);
  const SMat3 JE = A.congruence(X.C, A.congruence(X.Rot, c.J));
  Composite o;
  o.m = c.m;
  o.h = A.add(hE, A.scale(c.m, X.r));
  const Sym rh2 = t.mul(Tracer::k(2.0), A.dot(X.r, hE));
  SMat3 J = JE;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Sym e = t.sub(SymAlgebra::at(JE, i, j),
                    t.add(t.mul(X.r[static_cast<size_t>(i)], hE[static_cast<size_t>(j)]),
                          t.mul(hE[static_cast<size_t>(i)], X.r[static_cast<size_t>(j)])));
      if (i == j) e = t.add(e, rh2);
      J[static_cast<size_t>(3 * i + j)] = e;
    }
  o.J = A.add(J, pointInertia(A, c.m, X.r));
  return o;
}

Composite bodyComposite(const Body& b) {
  const Eigen::Matrix3d J = b.I_com + b.mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                b.com * b.com.transpose());
  return {Tracer::k(b.mass), SymAlgebra::k(Eigen::Vector3d(b.mass * b.com)), SymAlgebra::k(J)};
}

Composite addComposite(SymAlgebra& A, const Composite& a, const Composite& b) {
  return {A.t.add(a.m, b.m), A.add(a.h, b.h), A.add(a.J, b.J)};
}

Traced traceDynamics(const QuadrupedModel& m) {
  Tracer t;
  SymAlgebra A{t};
  t.phase("inputs");
  const Inputs in = makeInputs(t, A, true);
  Traced res;
  SymMat18 M;
  std::array<Sym, 18> h, g;
  const Sym zero = Tracer::k(0.0);

  const Sym grav = Tracer::k(m.gravity);
  const SVec3 wB = A.mulT(in.R, in.omegaW);  // base angular velocity in B
  // -g in B (gravity points along -z of W). RNEA runs with the base origin
  // accelerating at -g, so every body force includes its weight for free.
  const SVec3 upB = {SymAlgebra::at(in.R, 2, 0), SymAlgebra::at(in.R, 2, 1),
                     SymAlgebra::at(in.R, 2, 2)};
  const SVec3 mgB = A.scale(grav, upB);

  // Base body (constant in B).
  const Body& b0 = m.bodies[0];
  const Sym m0 = Tracer::k(b0.mass);
  const SVec3 c0 = SymAlgebra::k(b0.com);
  const SMat3 I0 = SymAlgebra::k(b0.I_com);
  const SVec3 F0 = A.scale(m0, A.add(A.cross(wB, A.cross(wB, c0)), mgB));
  SVec3 F_all = F0;
  SVec3 N_all = A.add(A.cross(wB, A.mul(I0, wB)), A.cross(c0, F0));
  Composite all = bodyComposite(b0);

  std::array<LegTrace, 4> legs;
  for (int l = 0; l < 4; ++l) {
    const size_t lu = static_cast<size_t>(l);
    LegTrace& L = legs[lu];
    t.phase("fk");
    L = legForward(A, m, l, &in.c[3 * lu], &in.s[3 * lu]);
    t.phase("kin-out");
    outputLegKinematics(t, A, in, L, l, "kin");
    t.phase("jac-out");
    outputFootJacobian(t, A, in, L, l);
    t.phase("rnea-fwd");
    std::array<JointX, 3> X;
    std::array<SVec3, 3> axis, w, dw, a, F, N;
    std::array<Sym, 3> qd;
    // Forward pass in body-local frames: constant link offsets, centres of
    // mass, inertias and axes are sparse there, so most products fold away.
    SVec3 wp = wB, dwp = SymAlgebra::zero(), ap = mgB;
    for (size_t j = 0; j < 3; ++j) {
      const Body& b = m.bodies[1 + 3 * lu + j];
      X[j] = {SymAlgebra::k(b.P_R_J), axisRot(A, b.axis, in.c[3 * lu + j], in.s[3 * lu + j]),
              SymAlgebra::k(b.P_p_J)};
      axis[j] = SymAlgebra::k(b.axis);
      qd[j] = in.qd[3 * lu + j];
      const SVec3 ao = A.add(ap, A.add(A.cross(dwp, X[j].r), A.cross(wp, A.cross(wp, X[j].r))));
      const SVec3 wpc = toChild(A, X[j], wp);
      const SVec3 dwpc = toChild(A, X[j], dwp);
      a[j] = toChild(A, X[j], ao);
      const SVec3 aqd = A.scale(qd[j], axis[j]);
      w[j] = A.add(wpc, aqd);
      dw[j] = A.add(dwpc, A.cross(wpc, aqd));
      const SVec3 c = SymAlgebra::k(b.com);
      const SMat3 I = SymAlgebra::k(b.I_com);
      const SVec3 acom = A.add(a[j], A.add(A.cross(dw[j], c), A.cross(w[j], A.cross(w[j], c))));
      F[j] = A.scale(Tracer::k(b.mass), acom);
      N[j] = A.add(A.add(A.mul(I, dw[j]), A.cross(w[j], A.mul(I, w[j]))), A.cross(c, F[j]));
      wp = w[j], dwp = dw[j], ap = a[j];
    }
    // Foot acceleration (local frame of the KFE body) -> B -> W, minus the
    // -g offset of the RNEA base acceleration: Jdot*v.
    t.phase("jdv");
    const SVec3 rf = SymAlgebra::k(m.foot_in_body[lu]);
    const SVec3 af = A.add(a[2], A.add(A.cross(dw[2], rf), A.cross(w[2], A.cross(w[2], rf))));
    const SVec3 W_af = A.mul(in.R, A.mul(L.R[2], af));
    for (size_t i = 0; i < 3; ++i) {
      t.output("dyn.W_Jdv_foot[" + std::to_string(l) + "][" + std::to_string(i) + "]",
               i == 2 ? t.sub(W_af[i], grav) : W_af[i]);
    }
    t.phase("rnea-bwd");
    // Backward pass: subtree force/moment about each body origin, joint torques.
    SVec3 Ft = F[2], Nt = N[2];
    for (int jj = 2; jj >= 0; --jj) {
      const size_t j = static_cast<size_t>(jj);
      if (j < 2) {
        const SVec3 Fc = toParent(A, X[j + 1], Ft);
        const SVec3 Nc = A.add(toParent(A, X[j + 1], Nt), A.cross(X[j + 1].r, Fc));
        Ft = A.add(F[j], Fc);
        Nt = A.add(N[j], Nc);
      }
      h[6 + 3 * lu + j] = A.dot(axis[j], Nt);
    }
    const SVec3 FB = toParent(A, X[0], Ft);
    F_all = A.add(F_all, FB);
    N_all = A.add(N_all, A.add(toParent(A, X[0], Nt), A.cross(X[0].r, FB)));

    // Gravity alone: axis . (h_c x g) with the composite first moment h_c
    // about each joint and gravity rotated into that frame.
    // CRBA: composites from the foot up, in local frames.
    t.phase("composites");
    std::array<Composite, 3> Cj;
    Cj[2] = bodyComposite(m.bodies[1 + 3 * lu + 2]);
    for (int jj = 1; jj >= 0; --jj) {
      const size_t j = static_cast<size_t>(jj);
      Cj[j] = addComposite(A, bodyComposite(m.bodies[1 + 3 * lu + j]),
                           toParent(A, X[j + 1], Cj[j + 1]));
    }
    t.phase("gravity");
    SVec3 gj = mgB;
    for (size_t j = 0; j < 3; ++j) {
      gj = toChild(A, X[j], gj);
      g[6 + 3 * lu + j] = A.dot(axis[j], A.cross(Cj[j].h, gj));
    }
    t.phase("crba-cols");
    for (size_t j = 0; j < 3; ++j) {
      // Unit rate of joint j: momenta of composite j about origin j.
      SVec3 Lm = A.cross(axis[j], Cj[j].h);
      SVec3 n = A.mul(Cj[j].J, axis[j]);
      const int col = static_cast<int>(6 + 3 * lu + j);
      for (int ii = static_cast<int>(j); ii >= 0; --ii) {
        const size_t i = static_cast<size_t>(ii);
        if (i < j) {
          Lm = toParent(A, X[i + 1], Lm);
          n = A.add(toParent(A, X[i + 1], n), A.cross(X[i + 1].r, Lm));
        }
        M(static_cast<int>(6 + 3 * lu + i), col) = A.dot(axis[i], n);
      }
      const SVec3 LB = toParent(A, X[0], Lm);
      const SVec3 nB = A.add(toParent(A, X[0], n), A.cross(X[0].r, LB));
      const SVec3 WL = A.mul(in.R, LB), Wn = A.mul(in.R, nB);
      for (int r = 0; r < 3; ++r) {
        M(r, col) = WL[static_cast<size_t>(r)];
        M(3 + r, col) = Wn[static_cast<size_t>(r)];
      }
    }
    all = addComposite(A, all, toParent(A, X[0], Cj[0]));
  }
  t.phase("base");
  // Base rows.
  const Sym mtot = Tracer::k(m.totalMass());
  const SVec3 Wh1 = A.mul(in.R, all.h);
  const SMat3 WJ = A.congruence(in.R, all.J);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      M(i, j) = i == j ? mtot : zero;
      M(3 + i, 3 + j) = SymAlgebra::at(WJ, i, j);
    }
  // M(lin, ang) = -[W_h1]x
  M(0, 3) = zero, M(0, 4) = Wh1[2], M(0, 5) = t.neg(Wh1[1]);
  M(1, 3) = t.neg(Wh1[2]), M(1, 4) = zero, M(1, 5) = Wh1[0];
  M(2, 3) = Wh1[1], M(2, 4) = t.neg(Wh1[0]), M(2, 5) = zero;
  const SVec3 WF = A.mul(in.R, F_all), WN = A.mul(in.R, N_all);
  for (size_t i = 0; i < 3; ++i) {
    h[i] = WF[i];
    h[3 + i] = WN[i];
  }
  g[0] = zero, g[1] = zero, g[2] = t.mul(mtot, grav);
  g[3] = t.mul(grav, Wh1[1]), g[4] = t.neg(t.mul(grav, Wh1[0])), g[5] = zero;

  // Outputs: M is symmetric, filled from its upper triangle; every entry of
  // every output is written (zeros included) so stale caller data never survives.
  SymMat18 Mfull;
  for (int i = 0; i < 18; ++i)
    for (int j = i; j < 18; ++j) {
      const bool sameLeg = i >= 6 && (i - 6) / 3 == (j - 6) / 3;
      const Sym v = (i < 6 || sameLeg) ? M(i, j) : zero;
      Mfull(i, j) = v;
      Mfull(j, i) = v;
    }
  M = Mfull;
  // Column-major (Eigen's storage order), so that runs of constant entries
  // are adjacent stores the compiler can merge.
  for (int j = 0; j < 18; ++j)
    for (int i = 0; i < 18; ++i) {
      t.output(idx("dyn.M", i, j), M(i, j));
      res.M_eval(i, j) = M(i, j).isConst() ? M(i, j).c : M(i, j).val;
    }
  for (size_t i = 0; i < 18; ++i) {
    t.output("dyn.h[" + std::to_string(i) + "]", h[i]);
    t.output("dyn.g[" + std::to_string(i) + "]", g[i]);
  }
  for (int j = 0; j < 18; ++j)
    for (int i = 0; i < 3; ++i)
      t.output(idx("dyn.W_J_base_ang", i, j), Tracer::k(j == 3 + i ? 1.0 : 0.0));
  outputRotation(t, in, "kin");
  res.code = t.code("  ");
  res.statements = t.liveStatements();
  if (std::getenv("WBC_CODEGEN_PROFILE") != nullptr)
    std::fprintf(stderr, "%s", t.profile().c_str());
  return res;
}

std::string traceLegKinematics(const QuadrupedModel& m) {
  std::string s;
  for (int l = 0; l < 4; ++l) {
    Tracer t;
    SymAlgebra A{t};
    std::array<Sym, 3> c, sn;
    for (int j = 0; j < 3; ++j) {
      const Sym q = t.input("q_leg[" + std::to_string(j) + "]", 0.0);
      c[static_cast<size_t>(j)] = t.cos(q);
      sn[static_cast<size_t>(j)] = t.sin(q);
    }
    const LegTrace L = legForward(A, m, l, c.data(), sn.data());
    for (int i = 0; i < 3; ++i) {
      t.output("B_p_foot[" + std::to_string(i) + "]", L.foot[static_cast<size_t>(i)]);
      for (int j = 0; j < 3; ++j)
        t.output(idx("B_J_leg", i, j), L.Jcol[static_cast<size_t>(j)][static_cast<size_t>(i)]);
    }
    s += "    case " + std::to_string(l) + ": {  // " + kLegNames[l] + "\n" + t.code("      ") +
         "      return;\n    }\n";
  }
  return s;
}

std::string lit(double v) {
  if (std::isinf(v))
    return v > 0 ? "std::numeric_limits<Scalar>::infinity()"
                 : "-std::numeric_limits<Scalar>::infinity()";
  return Tracer::literal(v);
}

template <class F>
std::string list(int n, F f) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + f(i);
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string baseName(const std::string& path) {
  const size_t p = path.find_last_of('/');
  return p == std::string::npos ? path : path.substr(p + 1);
}

/// Numeric forward kinematics at zero angles (summary, header constants).
std::array<Eigen::Vector3d, 4> feetAtZero(const QuadrupedModel& m) {
  std::array<Eigen::Vector3d, 4> out;
  for (size_t l = 0; l < 4; ++l) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (size_t j = 0; j < 3; ++j) {
      const Body& b = m.bodies[1 + 3 * l + j];
      p = p + R * b.P_p_J;
      R = R * b.P_R_J;
    }
    out[l] = p + R * m.foot_in_body[l];
  }
  return out;
}

}  // namespace

GeneratedFiles generateModel(const QuadrupedModel& m, const std::string& name) {
  const Traced kin = traceKinematics(m);
  const Traced dyn = traceDynamics(m);
  // Self-check: M must be positive definite at the zero posture, else the
  // model is degenerate (e.g. a joint that moves only point masses on its axis).
  const Eigen::LLT<Eigen::Matrix<double, 18, 18>> llt(dyn.M_eval);
  if (llt.info() != Eigen::Success || !(dyn.M_eval.diagonal().minCoeff() > 0.0)) {
    throw ModelError(m.file +
                     ": joint-space inertia M is not positive definite at zero angles "
                     "(a joint moves no inertia about its axis?)");
  }
  const std::string ns = "wbc::gen::" + name;
  const std::string src_name = baseName(m.file);
  auto joint = [&](int i) -> const Body& { return m.bodies[static_cast<size_t>(1 + i)]; };
  const auto feet0 = feetAtZero(m);
  double base_mass = m.bodies[0].mass;

  std::ostringstream H;
  H << "// Generated by wbc-codegen from " << src_name << " (robot '" << m.robot_name
    << "'). Do not edit: edit the URDF.\n"
    << "//\n"
    << "// Fixed-size, allocation-free, fully unrolled model of the quadruped; fills\n"
    << "// the structs of firmware/model/robot_model.hpp (conventions there). Joint\n"
    << "// order LF, RF, LH, RH x HAA, HFE, KFE. SI units.\n"
    << "#pragma once\n\n#include <array>\n#include <limits>\n\n#include "
       "\"model/robot_model.hpp\"\n\n"
    << "namespace " << ns << " {\n\n"
    << "/// URDF joint names, LF..RH, HAA..KFE.\n"
    << "inline constexpr std::array<const char*, kNj> kJointNames = {"
    << list(12, [&](int i) { return quoted(joint(i).joint); }) << "};\n"
    << "/// URDF foot link names, LF..RH.\n"
    << "inline constexpr std::array<const char*, kNFeet> kFootNames = {"
    << list(4, [&](int i) { return quoted(m.feet[static_cast<size_t>(i)]); }) << "};\n"
    << "/// Joint position limits [rad].\n"
    << "inline constexpr std::array<Scalar, kNj> kQMin = {"
    << list(12, [&](int i) { return lit(joint(i).q_min); }) << "};\n"
    << "inline constexpr std::array<Scalar, kNj> kQMax = {"
    << list(12, [&](int i) { return lit(joint(i).q_max); }) << "};\n"
    << "/// Joint velocity limits [rad/s].\n"
    << "inline constexpr std::array<Scalar, kNj> kQdMax = {"
    << list(12, [&](int i) { return lit(joint(i).velocity); }) << "};\n"
    << "/// Joint effort limits [N m].\n"
    << "inline constexpr std::array<Scalar, kNj> kTauMax = {"
    << list(12, [&](int i) { return lit(joint(i).effort); }) << "};\n"
    << "/// Rigid bodies after merging fixed joints: base, then LF HAA/HFE/KFE bodies, ...\n"
    << "inline constexpr int kNumBodies = 13;\n"
    << "inline constexpr std::array<const char*, kNumBodies> kBodyLinks = {"
    << list(13, [&](int i) { return quoted(m.bodies[static_cast<size_t>(i)].link); }) << "};\n"
    << "/// Body masses [kg] (fixed children merged).\n"
    << "inline constexpr std::array<Scalar, kNumBodies> kBodyMasses = {"
    << list(13, [&](int i) { return lit(m.bodies[static_cast<size_t>(i)].mass); }) << "};\n"
    << "/// Whole robot [kg].\n"
    << "inline constexpr Scalar kTotalMass = " << lit(m.totalMass()) << ";\n"
    << "/// Base body incl. fixed children [kg].\n"
    << "inline constexpr Scalar kBaseMass = " << lit(base_mass) << ";\n"
    << "/// Gravity magnitude, along -z of W [m/s^2].\n"
    << "inline constexpr Scalar kGravity = " << lit(m.gravity) << ";\n"
    << "/// HAA joint origins in B [m] (constant).\n"
    << "inline constexpr std::array<std::array<Scalar, 3>, kNFeet> kB_p_hip = {{"
    << list(4,
            [&](int l) {
              const Eigen::Vector3d& p = m.bodies[static_cast<size_t>(1 + 3 * l)].P_p_J;
              return "{" + lit(p.x()) + ", " + lit(p.y()) + ", " + lit(p.z()) + "}";
            })
    << "}};\n"
    << "/// Foot positions in B at zero joint angles [m].\n"
    << "inline constexpr std::array<std::array<Scalar, 3>, kNFeet> kB_p_foot_zero = {{"
    << list(4,
            [&](int l) {
              const Eigen::Vector3d& p = feet0[static_cast<size_t>(l)];
              return "{" + lit(p.x()) + ", " + lit(p.y()) + ", " + lit(p.z()) + "}";
            })
    << "}};\n\n"
    << "/// All of the above as the firmware's RobotConstants.\n"
    << "extern const RobotConstants kConstants;\n\n"
    << "/// Rotation, foot/hip positions, leg Jacobians. ~" << kin.statements
    << " scalar operations.\n"
    << "void kinematics(const ModelInput& in, ModelKinematics& out);\n"
    << "/// Kinematics plus W Jacobians, Jdot*v, M, h, g in one pass. ~" << dyn.statements
    << " scalar operations.\n"
    << "void dynamics(const ModelInput& in, ModelKinematics& kin, ModelDynamics& dyn);\n"
    << "/// One leg alone (for CLIK): foot position in B and d(B_p_foot)/d(q_leg),\n"
    << "/// from that leg's (HAA, HFE, KFE) angles [rad]. leg: 0..3 = LF..RH.\n"
    << "void legKinematics(int leg, const Vec3& q_leg, Vec3& B_p_foot, Mat3& B_J_leg);\n"
    << "/// The model as a RobotModel (static storage).\n"
    << "const RobotModel& robotModel();\n\n"
    << "}  // namespace " << ns << "\n";

  std::ostringstream S;
  S << "// Generated by wbc-codegen from " << src_name << ". Do not edit: edit the URDF.\n"
    << "// Straight-line code, no loops, no heap; see wbc-codegen (codegen/generate.cpp)\n"
    << "// for the algorithms.\n"
    << "#include \"wbc_model_" << name << ".hpp\"\n\n#include <cmath>\n\n"
    << "namespace " << ns << " {\n\n"
    << kSinCos << "const RobotConstants kConstants = {\n"
    << "    " << quoted(name) << ",\n"
    << "    kJointNames,\n    kFootNames,\n    kQMin,\n    kQMax,\n    kQdMax,\n    kTauMax,\n"
    << "    kTotalMass,\n    kBaseMass,\n    kGravity,\n};\n\n"
    << "void kinematics(const ModelInput& in, ModelKinematics& out) {\n"
    << kin.code << "}\n\n"
    << "void dynamics(const ModelInput& in, ModelKinematics& kin, ModelDynamics& dyn) {\n"
    << dyn.code << "}\n\n"
    << "void legKinematics(int leg, const Vec3& q_leg, Vec3& B_p_foot, Mat3& B_J_leg) {\n"
    << "  switch (leg) {\n"
    << traceLegKinematics(m) << "    default:\n      return;\n  }\n}\n\n"
    << "const RobotModel& robotModel() {\n"
    << "  static const RobotModel model{&kConstants, &kinematics, &dynamics};\n"
    << "  return model;\n}\n\n"
    << "}  // namespace " << ns << "\n";
  return {H.str(), S.str()};
}

std::string summarize(const QuadrupedModel& m, const std::string& name) {
  std::ostringstream s;
  char buf[256];
  s << "robot '" << name << "' (URDF robot '" << m.robot_name << "', " << m.file << ")\n";
  s << "bodies (fixed joints merged):\n";
  for (size_t i = 0; i < 13; ++i) {
    const Body& b = m.bodies[i];
    std::snprintf(buf, sizeof buf,
                  "  %-14s %8.3f kg  com (%7.4f, %7.4f, %7.4f) m  links:", b.link.c_str(), b.mass,
                  b.com.x(), b.com.y(), b.com.z());
    s << buf;
    for (const auto& l : b.merged) s << " " << l;
    s << "\n";
  }
  std::snprintf(buf, sizeof buf, "total mass %.3f kg (base %.3f kg), gravity %.2f m/s^2\n",
                m.totalMass(), m.bodies[0].mass, m.gravity);
  s << buf;
  s << "joints (LF, RF, LH, RH x HAA, HFE, KFE):\n";
  for (int i = 0; i < 12; ++i) {
    const Body& b = m.bodies[static_cast<size_t>(1 + i)];
    std::snprintf(
        buf, sizeof buf,
        "  %2d %s %s  %-14s limits [%8.4f, %8.4f] rad  effort %6.1f N m  velocity %5.1f rad/s%s\n",
        i, kLegNames[i / 3], kJointNames[i % 3], b.joint.c_str(), b.q_min, b.q_max, b.effort,
        b.velocity, b.continuous ? "  (continuous)" : "");
    s << buf;
  }
  s << "feet at zero joint angles (base frame B):\n";
  const auto f0 = feetAtZero(m);
  for (size_t l = 0; l < 4; ++l) {
    const Eigen::Vector3d& h = m.bodies[1 + 3 * l].P_p_J;
    std::snprintf(
        buf, sizeof buf, "  %s %-12s foot (%8.4f, %8.4f, %8.4f) m  hip (%8.4f, %8.4f, %8.4f) m\n",
        kLegNames[l], m.feet[l].c_str(), f0[l].x(), f0[l].y(), f0[l].z(), h.x(), h.y(), h.z());
    s << buf;
  }
  return s.str();
}

}  // namespace wbc::codegen
