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
  if (s.isConst()) return literal(s.c);
  std::string r = "t";
  r.append(std::to_string(s.id));
  return r;
}

Sym Tracer::emit(std::string expr, std::vector<int> deps, double val) {
  // Common-subexpression elimination by exact text: the same expression of the
  // same temporaries is the same value (inputs are read once too).
  const auto hit = cse_.find(expr);
  if (hit != cse_.end()) return Sym{hit->second, 0.0, val};
  cse_.emplace(expr, static_cast<int>(stmts_.size()));
  stmts_.push_back({std::move(expr), std::move(deps)});
  return Sym{static_cast<int>(stmts_.size()) - 1, 0.0, val};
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

/// Canonical operand order of commutative operations (constants first, then
/// by temporary index) so that a*b and b*a share one statement.
static bool order(const Sym& a, const Sym& b) {
  if (a.isConst() != b.isConst()) return a.isConst();
  if (a.isConst()) return a.c < b.c;
  return a.id < b.id;
}

static std::vector<int> depsOf(const Sym& a, const Sym& b) {
  std::vector<int> d;
  if (!a.isConst()) d.push_back(a.id);
  if (!b.isConst()) d.push_back(b.id);
  return d;
}

Sym Tracer::add(Sym a, Sym b) {
  if (a.isConst() && b.isConst()) return k(a.c + b.c);
  if (a.is(0.0)) return b;
  if (b.is(0.0)) return a;
  if (order(b, a)) std::swap(a, b);
  return emit(join(ref(a), " + ", ref(b)), depsOf(a, b), a.val + b.val);
}

Sym Tracer::sub(Sym a, Sym b) {
  if (a.isConst() && b.isConst()) return k(a.c - b.c);
  if (b.is(0.0)) return a;
  if (a.is(0.0)) return neg(b);
  return emit(join(ref(a), " - ", ref(b)), depsOf(a, b), a.val - b.val);
}

Sym Tracer::mul(Sym a, Sym b) {
  if (a.isConst() && b.isConst()) return k(a.c * b.c);
  if (a.is(0.0) || b.is(0.0)) return k(0.0);
  if (a.is(1.0)) return b;
  if (b.is(1.0)) return a;
  if (a.is(-1.0)) return neg(b);
  if (b.is(-1.0)) return neg(a);
  if (order(b, a)) std::swap(a, b);
  return emit(join(ref(a), " * ", ref(b)), depsOf(a, b), a.val * b.val);
}

Sym Tracer::div(Sym a, Sym b) {
  if (a.isConst() && b.isConst()) return k(a.c / b.c);
  if (a.is(0.0)) return k(0.0);
  if (b.is(1.0)) return a;
  return emit(join(ref(a), " / ", ref(b)), depsOf(a, b), a.val / b.val);
}

Sym Tracer::neg(Sym a) {
  if (a.isConst()) return k(-a.c);
  return emit(join("", "-", ref(a)), {a.id}, -a.val);
}

Sym Tracer::sin(Sym a) {
  if (a.isConst()) return k(std::sin(a.c));
  return emit(call("std::sin", ref(a)), {a.id}, std::sin(a.val));
}

Sym Tracer::cos(Sym a) {
  if (a.isConst()) return k(std::cos(a.c));
  return emit(call("std::cos", ref(a)), {a.id}, std::cos(a.val));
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
    s.append(" = ");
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
