// firmware/qp/io — HOST-ONLY loader / writer of the plain-text QP format (../README.md).
#include "qp/io/qp_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace wbc::qp::io {
namespace {

struct Token {
  std::string text;
  int line;
};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> out;
  int line = 1;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == ',') {
      ++i;
    } else {
      size_t j = i;
      while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\n' &&
             text[j] != '\r' && text[j] != '#' && text[j] != ',')
        ++j;
      out.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  return out;
}

bool parseNumber(const std::string& s, double& v) {
  if (s == "inf" || s == "+inf") {
    v = std::numeric_limits<double>::infinity();
    return true;
  }
  if (s == "-inf") {
    v = -std::numeric_limits<double>::infinity();
    return true;
  }
  if (s == "nan") {
    v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  errno = 0;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && errno != ERANGE;
}

bool parseInt(const std::string& s, int& v) {
  char* end = nullptr;
  const long l = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || l < 0 || l > 100000) return false;
  v = static_cast<int>(l);
  return true;
}

}  // namespace

bool parseQp(const std::string& text, const std::string& src, DenseQp& qp, std::string& error) {
  qp = DenseQp{};
  qp.name = src;
  const std::vector<Token> tok = tokenize(text);
  size_t k = 0;
  auto err = [&](int line, const std::string& msg) {
    error = src + ":" + std::to_string(line) + ": " + msg;
    return false;
  };
  const int last_line = tok.empty() ? 1 : tok.back().line;
  if (tok.empty() || tok[0].text != "wbcqp")
    return err(tok.empty() ? 1 : tok[0].line, "expected header 'wbcqp 1'");
  if (tok.size() < 2 || tok[1].text != "1")
    return err(tok.size() < 2 ? tok[0].line : tok[1].line, "unsupported format version");
  k = 2;
  bool have_n = false, have_H = false, have_f = false, have_end = false;
  bool have_Aeq = false, have_beq = false, have_C = false, have_clo = false, have_chi = false;
  auto readInt = [&](int& v, const char* what) {
    if (k >= tok.size()) return err(last_line, std::string("missing value for ") + what);
    if (!parseInt(tok[k].text, v))
      return err(tok[k].line, std::string("bad integer '") + tok[k].text + "' for " + what);
    ++k;
    return true;
  };
  auto readVec = [&](std::vector<double>& v, size_t count, const char* what) {
    v.resize(count);
    for (size_t i = 0; i < count; ++i) {
      if (k >= tok.size())
        return err(last_line, std::string(what) + ": expected " + std::to_string(count) +
                                  " numbers, file ended after " + std::to_string(i));
      if (!parseNumber(tok[k].text, v[i]))
        return err(tok[k].line, std::string(what) + ": bad number '" + tok[k].text + "'");
      ++k;
    }
    return true;
  };
  int kw_line = 1;
  while (k < tok.size()) {
    const std::string kw = tok[k].text;
    kw_line = tok[k].line;
    ++k;
    const bool sized = kw == "n" || kw == "n_eq" || kw == "n_ineq" || kw == "name" ||
                       kw == "expect_status" || kw == "expect_objective" || kw == "end";
    if (!sized && !have_n) return err(kw_line, "'" + kw + "' before 'n'");
    const size_t n = static_cast<size_t>(qp.n);
    if (kw == "n") {
      if (!readInt(qp.n, "n")) return false;
      if (qp.n == 0) return err(kw_line, "n must be positive");
      have_n = true;
      qp.lb.assign(qp.n, -std::numeric_limits<double>::infinity());
      qp.ub.assign(qp.n, std::numeric_limits<double>::infinity());
    } else if (kw == "n_eq") {
      if (!readInt(qp.n_eq, "n_eq")) return false;
    } else if (kw == "n_ineq") {
      if (!readInt(qp.n_ineq, "n_ineq")) return false;
    } else if (kw == "name") {
      if (k >= tok.size()) return err(kw_line, "missing value for name");
      qp.name = tok[k++].text;
    } else if (kw == "expect_status") {
      if (k >= tok.size()) return err(kw_line, "missing value for expect_status");
      qp.expect_status = tok[k++].text;
    } else if (kw == "expect_objective") {
      std::vector<double> v;
      if (!readVec(v, 1, "expect_objective")) return false;
      qp.expect_objective = v[0];
    } else if (kw == "H") {
      if (!readVec(qp.H, n * n, "H")) return false;
      have_H = true;
    } else if (kw == "f") {
      if (!readVec(qp.f, n, "f")) return false;
      have_f = true;
    } else if (kw == "A_eq") {
      if (!readVec(qp.A_eq, static_cast<size_t>(qp.n_eq) * n, "A_eq")) return false;
      have_Aeq = true;
    } else if (kw == "b_eq") {
      if (!readVec(qp.b_eq, static_cast<size_t>(qp.n_eq), "b_eq")) return false;
      have_beq = true;
    } else if (kw == "C") {
      if (!readVec(qp.C, static_cast<size_t>(qp.n_ineq) * n, "C")) return false;
      have_C = true;
    } else if (kw == "c_lo") {
      if (!readVec(qp.c_lo, static_cast<size_t>(qp.n_ineq), "c_lo")) return false;
      have_clo = true;
    } else if (kw == "c_hi") {
      if (!readVec(qp.c_hi, static_cast<size_t>(qp.n_ineq), "c_hi")) return false;
      have_chi = true;
    } else if (kw == "lb") {
      if (!readVec(qp.lb, n, "lb")) return false;
    } else if (kw == "ub") {
      if (!readVec(qp.ub, n, "ub")) return false;
    } else if (kw == "end") {
      have_end = true;
      break;
    } else {
      return err(kw_line, "unknown keyword '" + kw + "'");
    }
  }
  if (!have_end) return err(last_line, "missing 'end'");
  if (k < tok.size()) return err(tok[k].line, "text after 'end'");
  if (!have_n) return err(last_line, "missing 'n'");
  if (!have_H) return err(last_line, "missing 'H'");
  if (!have_f) qp.f.assign(qp.n, 0.0);
  if (qp.n_eq > 0 && !(have_Aeq && have_beq))
    return err(last_line, "n_eq > 0 but A_eq/b_eq missing");
  if (qp.n_ineq > 0 && !have_C) return err(last_line, "n_ineq > 0 but C missing");
  if (qp.n_ineq > 0 && !have_clo)
    qp.c_lo.assign(qp.n_ineq, -std::numeric_limits<double>::infinity());
  if (qp.n_ineq > 0 && !have_chi)
    qp.c_hi.assign(qp.n_ineq, std::numeric_limits<double>::infinity());
  if (have_Aeq && qp.A_eq.size() != static_cast<size_t>(qp.n_eq) * qp.n)
    return err(last_line, "A_eq read before n_eq was set");
  if (have_C && qp.C.size() != static_cast<size_t>(qp.n_ineq) * qp.n)
    return err(last_line, "C read before n_ineq was set");
  return true;
}

bool loadQp(const std::string& path, DenseQp& qp, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ":0: cannot open file";
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseQp(ss.str(), path, qp, error);
}

namespace {
void putNum(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
  } else if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
  } else {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += buf;
  }
}
void putRows(std::string& out, const char* kw, const std::vector<double>& v, int cols) {
  out += kw;
  out += "\n";
  for (size_t i = 0; i < v.size(); ++i) {
    putNum(out, v[i]);
    out += (cols > 0 && (i + 1) % static_cast<size_t>(cols) == 0) || i + 1 == v.size() ? "\n" : " ";
  }
}
}  // namespace

std::string formatQp(const DenseQp& qp) {
  std::string out = "wbcqp 1\n";
  if (!qp.name.empty() && qp.name.find_first_of(" \t\n#,") == std::string::npos)
    out += "name " + qp.name + "\n";
  out += "n " + std::to_string(qp.n) + "\nn_eq " + std::to_string(qp.n_eq) + "\nn_ineq " +
         std::to_string(qp.n_ineq) + "\n";
  putRows(out, "H", qp.H, qp.n);
  putRows(out, "f", qp.f, qp.n);
  if (qp.n_eq > 0) {
    putRows(out, "A_eq", qp.A_eq, qp.n);
    putRows(out, "b_eq", qp.b_eq, qp.n_eq);
  }
  if (qp.n_ineq > 0) {
    putRows(out, "C", qp.C, qp.n);
    putRows(out, "c_lo", qp.c_lo, qp.n_ineq);
    putRows(out, "c_hi", qp.c_hi, qp.n_ineq);
  }
  putRows(out, "lb", qp.lb, qp.n);
  putRows(out, "ub", qp.ub, qp.n);
  if (!qp.expect_status.empty()) out += "expect_status " + qp.expect_status + "\n";
  if (!std::isnan(qp.expect_objective)) {
    out += "expect_objective ";
    putNum(out, qp.expect_objective);
    out += "\n";
  }
  out += "end\n";
  return out;
}

bool saveQp(const std::string& path, const DenseQp& qp, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot write";
    return false;
  }
  out << formatQp(qp);
  return static_cast<bool>(out);
}

}  // namespace wbc::qp::io
