// wbc-qp — HOST-ONLY tool: solve QP instance files (format: ../README.md) with the
// firmware solver and print one line per file: status, iterations, objective, KKT
// residuals and the solve time over --repeat N runs. The way to debug a QP the robot
// recorded. Exit code: 0 if every file loaded and solved optimal, 1 if some file was
// not optimal (or differed from its expect_status with --check), 2 on usage / load errors.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "qp/io/qp_io.hpp"
#include "qp/qp_solver.hpp"

namespace {

using namespace wbc::qp;

struct Options {
  int repeat = 1;
  bool json = false;
  bool check = false;
  bool cold = false;
  bool print_x = false;
  int max_iterations = Settings{}.max_iterations;
  std::vector<std::string> files;
};

struct Line {
  std::string file, name, status, message;
  int iterations = 0, n = 0, n_eq = 0, n_ineq = 0, n_free = 0, n_active = 0, n_eq_dropped = 0;
  double objective = 0, primal = 0, dual = 0, comp = 0, median_us = 0, min_us = 0, max_us = 0;
  std::vector<double> x;
  bool ok = false;
};

void usage() {
  std::fprintf(stderr,
               "usage: wbc-qp [--repeat N] [--json] [--check] [--cold] [--x] [--max-iter N] "
               "FILE...\n"
               "  --repeat N   solve N times, report median/min/max time [us] (default 1)\n"
               "  --json       one JSON object per line instead of text\n"
               "  --check      compare with the file's expect_status / expect_objective\n"
               "  --cold       no warm start between repeats (default: warm, as the robot)\n"
               "  --x          also print the solution vector\n");
}

template <int N, int E, int I>
bool solveAs(const io::DenseQp& qp, const Options& o, Line& line) {
  // Large: keep off the stack.
  auto p = std::make_unique<Problem<N, E, I>>();
  auto ws = std::make_unique<Workspace<N, E, I>>();
  auto res = std::make_unique<Result<N, E, I>>();
  if (!io::toProblem(qp, *p)) return false;
  Settings st;
  st.warm_start = !o.cold;
  st.max_iterations = o.max_iterations;
  const int repeat = std::max(1, o.repeat);
  std::vector<double> times(static_cast<size_t>(repeat), 0.0);
  for (int r = 0; r < repeat; ++r) {
    if (o.cold) resetWorkspace(*ws);
    const auto t0 = std::chrono::steady_clock::now();
    solve(*p, st, *ws, *res);
    const auto t1 = std::chrono::steady_clock::now();
    times[static_cast<size_t>(r)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
  }
  std::sort(times.begin(), times.end());
  line.median_us = times[times.size() / 2];
  line.min_us = times[0];
  line.max_us = times[times.size() - 1];
  line.status = statusName(res->status);
  line.message = res->message;
  line.iterations = res->iterations;
  line.objective = res->objective;
  line.primal = res->primal_residual;
  line.dual = res->dual_residual;
  line.comp = res->complementarity;
  // Padding variables are fixed: report free variables of the file's own problem.
  line.n_free = res->n_free;
  line.n_active = res->n_active;
  line.n_eq_dropped = res->n_eq_dropped;
  line.x.assign(res->x.data(), res->x.data() + qp.n);
  return true;
}

bool solveAny(const io::DenseQp& qp, const Options& o, Line& line) {
  // Capacities tried in order; a smaller QP is padded with fixed variables (eliminated).
  if (solveAs<30, 21, 16>(qp, o, line)) return true;
  if (solveAs<64, 32, 64>(qp, o, line)) return true;
  return solveAs<128, 64, 128>(qp, o, line);  // Eigen's fixed-size limit is 128 KiB per matrix
}

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

std::string num(double v) {
  if (std::isnan(v)) return "null";
  if (std::isinf(v)) return v > 0 ? "1e999" : "-1e999";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void printLine(const Line& l, const Options& o) {
  if (o.json) {
    std::printf(
        "{\"file\":\"%s\",\"name\":\"%s\",\"status\":\"%s\",\"message\":\"%s\",\"n\":%d,"
        "\"n_eq\":%d,\"n_ineq\":%d,\"n_free\":%d,\"iterations\":%d,\"n_active\":%d,"
        "\"n_eq_dropped\":%d,\"objective\":%s,\"primal_residual\":%s,\"dual_residual\":%s,"
        "\"complementarity\":%s,\"repeat\":%d,\"time_us_median\":%s,\"time_us_min\":%s,"
        "\"time_us_max\":%s",
        jsonEscape(l.file).c_str(), jsonEscape(l.name).c_str(), l.status.c_str(),
        jsonEscape(l.message).c_str(), l.n, l.n_eq, l.n_ineq, l.n_free, l.iterations, l.n_active,
        l.n_eq_dropped, num(l.objective).c_str(), num(l.primal).c_str(), num(l.dual).c_str(),
        num(l.comp).c_str(), o.repeat, num(l.median_us).c_str(), num(l.min_us).c_str(),
        num(l.max_us).c_str());
    if (o.print_x) {
      std::printf(",\"x\":[");
      for (size_t i = 0; i < l.x.size(); ++i)
        std::printf("%s%s", i ? "," : "", num(l.x[i]).c_str());
      std::printf("]");
    }
    std::printf("}\n");
  } else {
    std::printf(
        "%s: %s it=%d obj=%.12g primal=%.2e dual=%.2e compl=%.2e active=%d eq_dropped=%d "
        "time_us=%.2f (min %.2f max %.2f, %d runs)%s%s\n",
        l.file.c_str(), l.status.c_str(), l.iterations, l.objective, l.primal, l.dual, l.comp,
        l.n_active, l.n_eq_dropped, l.median_us, l.min_us, l.max_us, o.repeat,
        l.message[0] ? " -- " : "", l.message.c_str());
    if (o.print_x) {
      std::printf("  x =");
      for (double v : l.x) std::printf(" %.10g", v);
      std::printf("\n");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto intArg = [&](int& v) {
      if (i + 1 >= argc) return false;
      char* end = nullptr;
      const long l = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || l < 1 || l > 100000000) return false;
      v = static_cast<int>(l);
      return true;
    };
    if (a == "--repeat") {
      if (!intArg(o.repeat)) {
        std::fprintf(stderr, "wbc-qp: --repeat needs a positive integer\n");
        return 2;
      }
    } else if (a == "--max-iter") {
      if (!intArg(o.max_iterations)) {
        std::fprintf(stderr, "wbc-qp: --max-iter needs a positive integer\n");
        return 2;
      }
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--check") {
      o.check = true;
    } else if (a == "--cold") {
      o.cold = true;
    } else if (a == "--x") {
      o.print_x = true;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "wbc-qp: unknown option '%s'\n", a.c_str());
      usage();
      return 2;
    } else {
      o.files.push_back(a);
    }
  }
  if (o.files.empty()) {
    usage();
    return 2;
  }
  int rc = 0;
  for (const auto& f : o.files) {
    io::DenseQp qp;
    std::string err;
    if (!io::loadQp(f, qp, err)) {
      std::fprintf(stderr, "wbc-qp: %s\n", err.c_str());
      rc = 2;
      continue;
    }
    Line line;
    line.file = f;
    line.name = qp.name;
    line.n = qp.n;
    line.n_eq = qp.n_eq;
    line.n_ineq = qp.n_ineq;
    if (!solveAny(qp, o, line)) {
      std::fprintf(stderr, "wbc-qp: %s:0: problem too large for the tool's capacities\n",
                   f.c_str());
      rc = 2;
      continue;
    }
    printLine(line, o);
    bool good = line.status == "optimal";
    if (o.check && !qp.expect_status.empty()) {
      good = line.status == qp.expect_status;
      if (good && line.status == "optimal" && !std::isnan(qp.expect_objective))
        good = std::fabs(line.objective - qp.expect_objective) <=
               1e-7 * std::max(1.0, std::fabs(qp.expect_objective));
      if (!good)
        std::fprintf(stderr, "wbc-qp: %s: expected %s (objective %.12g)\n", f.c_str(),
                     qp.expect_status.c_str(), qp.expect_objective);
    }
    if (!good && rc == 0) rc = 1;
  }
  return rc;
}
