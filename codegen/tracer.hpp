// codegen — a tracing scalar for straight-line code generation.
//
// The generator runs the rigid-body algorithms once, on `Sym` values instead of
// numbers. Each operation either folds (both operands are constants, or one is
// 0 or +-1) or records one statement `const Scalar tN = ...;`. Every value also
// carries its numeric value at a chosen evaluation point, so the generator can
// check its own output (e.g. M positive definite) while emitting it. Unused
// statements are dropped at the end (dead-code elimination), so the emitted
// function has no unused variables and no loops: the tree is fully unrolled.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <unordered_map>
#include <vector>

namespace wbc::codegen {

class Tracer;

/// A traced scalar: a compile-time constant (id < 0), or temporary tN or -tN.
struct Sym {
  int id = -1;
  double c = 0.0;    ///< the constant (id < 0)
  double val = 0.0;  ///< numeric value at the evaluation point (sign included)
  bool neg = false;  ///< the value is -tN: negations are folded into the users
  bool isConst() const { return id < 0; }
  bool is(double x) const { return id < 0 && c == x; }
};

class Tracer {
 public:
  /// A constant (printed losslessly).
  static Sym k(double c) { return Sym{-1, c, c}; }
  /// A runtime input, e.g. "in.q[3]", with its value at the evaluation point.
  Sym input(const std::string& expr, double val);
  Sym add(Sym a, Sym b);
  Sym sub(Sym a, Sym b);
  Sym mul(Sym a, Sym b);
  Sym div(Sym a, Sym b);
  Sym neg(Sym a);
  Sym sin(Sym a);
  Sym cos(Sym a);
  /// Records an output statement `lhs = value;` (keeps its operands alive).
  void output(const std::string& lhs, Sym v);
  /// Straight-line C++ body (statements indented by `indent`).
  std::string code(const std::string& indent) const;
  /// Number of arithmetic statements that survive dead-code elimination.
  int liveStatements() const;
  /// Tags the statements recorded from now on (for the --profile report).
  void phase(const std::string& name) { phase_ = name; }
  /// Live statements per phase, one "name count" per line.
  std::string profile() const;

  static std::string literal(double c);

 private:
  struct Stmt {
    std::string expr;
    std::vector<int> deps;
    std::string phase;
  };
  /// Records `tN = expr` (stmt_val = its value); the result is -tN if negate.
  Sym emit(std::string expr, std::vector<int> deps, double stmt_val, bool negate = false);
  std::string ref(const Sym& s) const;
  std::vector<bool> live() const;

  std::vector<Stmt> stmts_;
  std::vector<std::pair<std::string, Sym>> outputs_;
  std::unordered_map<std::string, int> cse_;
  std::string phase_;
};

// Small fixed-size algebra on Sym, written out component by component so that
// folding sees every product.
using SVec3 = std::array<Sym, 3>;
using SMat3 = std::array<Sym, 9>;  // row-major

struct SymAlgebra {
  Tracer& t;

  static SVec3 k(const Eigen::Vector3d& v) {
    return {Tracer::k(v.x()), Tracer::k(v.y()), Tracer::k(v.z())};
  }
  static SMat3 k(const Eigen::Matrix3d& m) {
    SMat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[static_cast<size_t>(3 * i + j)] = Tracer::k(m(i, j));
    return r;
  }
  static SMat3 eye() { return k(Eigen::Matrix3d(Eigen::Matrix3d::Identity())); }
  static SVec3 zero() { return k(Eigen::Vector3d(Eigen::Vector3d::Zero())); }
  static Sym at(const SMat3& m, int i, int j) { return m[static_cast<size_t>(3 * i + j)]; }

  Sym dot(const SVec3& a, const SVec3& b) {
    return t.add(t.add(t.mul(a[0], b[0]), t.mul(a[1], b[1])), t.mul(a[2], b[2]));
  }
  SVec3 add(const SVec3& a, const SVec3& b) {
    return {t.add(a[0], b[0]), t.add(a[1], b[1]), t.add(a[2], b[2])};
  }
  SVec3 sub(const SVec3& a, const SVec3& b) {
    return {t.sub(a[0], b[0]), t.sub(a[1], b[1]), t.sub(a[2], b[2])};
  }
  SVec3 scale(Sym s, const SVec3& a) { return {t.mul(s, a[0]), t.mul(s, a[1]), t.mul(s, a[2])}; }
  SVec3 cross(const SVec3& a, const SVec3& b) {
    return {t.sub(t.mul(a[1], b[2]), t.mul(a[2], b[1])),
            t.sub(t.mul(a[2], b[0]), t.mul(a[0], b[2])),
            t.sub(t.mul(a[0], b[1]), t.mul(a[1], b[0]))};
  }
  SVec3 mul(const SMat3& m, const SVec3& v) {
    SVec3 r;
    for (int i = 0; i < 3; ++i) {
      r[static_cast<size_t>(i)] = dot({at(m, i, 0), at(m, i, 1), at(m, i, 2)}, v);
    }
    return r;
  }
  SVec3 mulT(const SMat3& m, const SVec3& v) {
    SVec3 r;
    for (int i = 0; i < 3; ++i) {
      r[static_cast<size_t>(i)] = dot({at(m, 0, i), at(m, 1, i), at(m, 2, i)}, v);
    }
    return r;
  }
  SMat3 mul(const SMat3& a, const SMat3& b) {
    SMat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r[static_cast<size_t>(3 * i + j)] =
            dot({at(a, i, 0), at(a, i, 1), at(a, i, 2)}, {at(b, 0, j), at(b, 1, j), at(b, 2, j)});
    return r;
  }
  SMat3 add(const SMat3& a, const SMat3& b) {
    SMat3 r;
    for (size_t i = 0; i < 9; ++i) r[i] = t.add(a[i], b[i]);
    return r;
  }
  /// R * S * R^T for symmetric S: computes the 6 distinct entries only.
  SMat3 congruence(const SMat3& R, const SMat3& S) {
    const SMat3 RS = mul(R, S);
    SMat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        const Sym v = dot({at(RS, i, 0), at(RS, i, 1), at(RS, i, 2)},
                          {at(R, j, 0), at(R, j, 1), at(R, j, 2)});
        r[static_cast<size_t>(3 * i + j)] = v;
        r[static_cast<size_t>(3 * j + i)] = v;
      }
    return r;
  }
};

}  // namespace wbc::codegen
