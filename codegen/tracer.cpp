#include "tracer.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace wbc::codegen {

std::string Tracer::literal(double c) {
  // %.17g round-trips every double; Scalar(...) keeps float builds in float.
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", c);
  // Built by append: GCC 12 -O3 emits a false -Wrestrict for "lit" + std::string.
  std::string s = "Scalar(";
  s.append(buf);
  s.append(")");
  return s;
}

std::string Tracer::ref(const Sym& s) const {
  // The unsigned name; callers account for s.neg.
  if (s.isConst()) return literal(s.c);
  std::string r = "t";
  r.append(std::to_string(s.id));
  return r;
}

Sym Tracer::emit(std::string expr, std::vector<int> deps, double stmt_val, bool negate) {
  // Common-subexpression elimination by exact text: the same expression of the
  // same temporaries is the same value (inputs are read once too).
  int id;
  const auto hit = cse_.find(expr);
  if (hit != cse_.end()) {
    id = hit->second;
  } else {
    id = static_cast<int>(stmts_.size());
    cse_.emplace(expr, id);
    stmts_.push_back({std::move(expr), std::move(deps), phase_});
  }
  Sym r{id, 0.0, negate ? -stmt_val : stmt_val, negate};
  return r;
}

Sym Tracer::input(const std::string& expr, double val) { return emit(expr, {}, val); }

static std::string join(const std::string& a, const char* op, const std::string& b) {
  std::string r = a;
  r.append(op);
  r.append(b);
  return r;
}

static std::string call(const char* fn, const std::string& a) {
  std::string r = fn;
  r.append("(");
  r.append(a);
  r.append(")");
  return r;
}

/// Canonical operand order of commutative operations (by temporary index) so
/// that a*b and b*a share one statement.
static bool order(const Sym& a, const Sym& b) { return a.id < b.id; }

static std::vector<int> depsOf(const Sym& a, const Sym& b) {
  std::vector<int> d;
  if (!a.isConst()) d.push_back(a.id);
  if (!b.isConst()) d.push_back(b.id);
  return d;
}

/// |s| as an unsigned temporary (s must not be a constant).
static Sym mag(Sym s) {
  s.neg = false;
  s.val = s.val < 0 ? -s.val : s.val;
  return s;
}

Sym Tracer::add(Sym a, Sym b) {
  if (a.isConst() && b.isConst()) return k(a.c + b.c);
  if (a.is(0.0)) return b;
  if (b.is(0.0)) return a;
  const double v = a.val + b.val;
  if (b.isConst()) std::swap(a, b);
  if (a.isConst()) {  // k + (+-t)
    if (!b.neg) return emit(join(ref(b), " + ", ref(a)), depsOf(a, b), v);
    return emit(join(ref(a), " - ", ref(b)), depsOf(a, b), v);
  }
  if (order(b, a)) std::swap(a, b);
  if (!a.neg && !b.neg) return emit(join(ref(a), " + ", ref(b)), depsOf(a, b), v);
  if (a.neg && b.neg) return emit(join(ref(a), " + ", ref(b)), depsOf(a, b), -v, true);
  if (b.neg) return emit(join(ref(a), " - ", ref(b)), depsOf(a, b), v);
  return emit(join(ref(b), " - ", ref(a)), depsOf(a, b), v);
}

Sym Tracer::sub(Sym a, Sym b) { return add(a, neg(b)); }

Sym Tracer::mul(Sym a, Sym b) {
  if (a.isConst() && b.isConst()) return k(a.c * b.c);
  if (a.is(0.0) || b.is(0.0)) return k(0.0);
  if (a.is(1.0)) return b;
  if (b.is(1.0)) return a;
  if (a.is(-1.0)) return neg(b);
  if (b.is(-1.0)) return neg(a);
  const double v = a.val * b.val;
  if (b.isConst()) std::swap(a, b);
  if (a.isConst()) {
    // Keep the literal's magnitude, fold both signs into the result's sign.
    const bool negate = (a.c < 0) != b.neg;
    const Sym ka = k(a.c < 0 ? -a.c : a.c);
    return emit(join(ref(ka), " * ", ref(b)), depsOf(ka, b), negate ? -v : v, negate);
  }
  if (order(b, a)) std::swap(a, b);
  const bool negate = a.neg != b.neg;
  return emit(join(ref(a), " * ", ref(b)), depsOf(a, b), negate ? -v : v, negate);
}

Sym Tracer::div(Sym a, Sym b) {
  if (a.isConst() && b.isConst()) return k(a.c / b.c);
  if (a.is(0.0)) return k(0.0);
  if (b.is(1.0)) return a;
  const double v = a.val / b.val;
  const bool na = a.isConst() ? a.c < 0 : a.neg, nb = b.isConst() ? b.c < 0 : b.neg;
  const Sym ua = a.isConst() ? k(a.c < 0 ? -a.c : a.c) : mag(a);
  const Sym ub = b.isConst() ? k(b.c < 0 ? -b.c : b.c) : mag(b);
  const bool negate = na != nb;
  return emit(join(ref(ua), " / ", ref(ub)), depsOf(ua, ub), negate ? -v : v, negate);
}

Sym Tracer::neg(Sym a) {
  if (a.isConst()) return k(-a.c);
  a.neg = !a.neg;
  a.val = -a.val;
  return a;
}

Sym Tracer::sin(Sym a) {
  if (a.isConst()) return k(std::sin(a.c));
  // sin(-x) = -sin(x)
  const double v = std::sin(a.val);
  return emit(call("fastSin", ref(a)), {a.id}, a.neg ? -v : v, a.neg);
}

Sym Tracer::cos(Sym a) {
  if (a.isConst()) return k(std::cos(a.c));
  return emit(call("fastCos", ref(a)), {a.id}, std::cos(a.val));
}

void Tracer::output(const std::string& lhs, Sym v) { outputs_.emplace_back(lhs, v); }

std::vector<bool> Tracer::live() const {
  std::vector<bool> alive(stmts_.size(), false);
  for (const auto& o : outputs_) {
    if (!o.second.isConst()) alive[static_cast<size_t>(o.second.id)] = true;
  }
  // Statements only refer to earlier ones, so one backward sweep suffices.
  for (size_t i = stmts_.size(); i-- > 0;) {
    if (!alive[i]) continue;
    for (int d : stmts_[i].deps) alive[static_cast<size_t>(d)] = true;
  }
  return alive;
}

std::string Tracer::profile() const {
  const std::vector<bool> alive = live();
  std::vector<std::pair<std::string, int>> counts;
  for (size_t i = 0; i < stmts_.size(); ++i) {
    if (!alive[i]) continue;
    if (counts.empty() || counts.back().first != stmts_[i].phase)
      counts.emplace_back(stmts_[i].phase, 0);
    ++counts.back().second;
  }
  std::string s;
  for (const auto& [name, n] : counts) s += "  " + name + " " + std::to_string(n) + "\n";
  return s;
}

int Tracer::liveStatements() const {
  int n = 0;
  for (bool b : live()) n += b ? 1 : 0;
  return n;
}

std::string Tracer::code(const std::string& indent) const {
  const std::vector<bool> alive = live();
  // Each output is stored right after the statement that defines it (constant
  // outputs first): values then die early instead of staying live to the end
  // of a function with thousands of statements, which would force spills.
  std::vector<std::vector<size_t>> after(stmts_.size());
  std::string s;
  auto store = [&](size_t o) {
    s.append(indent);
    s.append(outputs_[o].first);
    s.append(outputs_[o].second.neg ? " = -" : " = ");
    s.append(ref(outputs_[o].second));
    s.append(";\n");
  };
  for (size_t o = 0; o < outputs_.size(); ++o) {
    if (outputs_[o].second.isConst()) {
      store(o);
    } else {
      after[static_cast<size_t>(outputs_[o].second.id)].push_back(o);
    }
  }
  for (size_t i = 0; i < stmts_.size(); ++i) {
    if (!alive[i]) continue;
    s.append(indent);
    s.append("const Scalar t");
    s.append(std::to_string(i));
    s.append(" = ");
    s.append(stmts_[i].expr);
    s.append(";\n");
    for (size_t o : after[i]) store(o);
  }
  return s;
}

}  // namespace wbc::codegen
