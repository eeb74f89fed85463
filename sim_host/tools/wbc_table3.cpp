// sim_host/tools — wbc-table3: the paper's Table 3 (mean and standard deviation of
// the tracking errors of the Figure 9 experiment) computed from a wbc-sim log.
//
// Host only. Errors are taken in W from ground truth, as the paper does with Gazebo's:
//   roll/pitch/yaw: measured trunk angle - reference (yaw wrapped) [rad]
//   height: base height above the stance feet (gt_height_feet) - reference [m]
//   foot X/Y/Z: (gt foot - gt base) - the controller's foot reference, both relative to the
//               base origin in W axes (the controller's W) [m]
// over the ticks where the controller is active (wbc_mode == 2) and t >= --from.
// Mean and std are of the absolute error. Exit 2 on bad input (missing file or column).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Row {
  const char* name;
  const char* unit;
  double paper_mean, paper_std;  // Raiola et al. 2020, Table 3
};
const Row kRows[] = {{"Roll", "rad", 0.0050, 0.0145}, {"Pitch", "rad", 0.0072, 0.0187},
                     {"Yaw", "rad", 0.0017, 0.0043},  {"Height", "m", 0.0071, 0.0145},
                     {"RH-X", "m", 0.0303, 0.0186},   {"RH-Y", "m", 0.0203, 0.0128},
                     {"RH-Z", "m", 0.0016, 0.0027},   {"LF-X", "m", 0.0235, 0.0152},
                     {"LF-Y", "m", 0.0202, 0.0201},   {"LF-Z", "m", 0.0006, 0.0022}};
constexpr int kNRows = sizeof(kRows) / sizeof(kRows[0]);

struct Acc {
  double n = 0, sum = 0, sum2 = 0;
  void add(double e) {
    e = std::fabs(e);
    n += 1;
    sum += e;
    sum2 += e * e;
  }
  double mean() const { return n > 0 ? sum / n : NAN; }
  double stdev() const {
    if (n < 2) return NAN;
    const double m = mean();
    return std::sqrt(std::fmax(0.0, sum2 / n - m * m));
  }
};

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a < -M_PI) a += 2 * M_PI;
  return a;
}

int usage() {
  std::cerr << "usage: wbc-table3 LOG.csv [--from T] [--json FILE] [--check [--allow ROW=MAX]...]\n"
               "  Table 3 of the paper (tracking errors, mean and std) from a wbc-sim log of\n"
               "  the whole-body controller (--controller wbc), next to the paper's values.\n"
               "  --check: exit 1 unless every row's mean is at or below the paper's mean, or\n"
               "  below the allowance given for it with --allow (e.g. --allow LF-Z=0.012).\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path, json;
  double t_from = 0;
  bool check = false;
  std::map<std::string, double> allow;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return usage(), 0;
    if (a == "--from" && i + 1 < argc) {
      t_from = std::atof(argv[++i]);
    } else if (a == "--check") {
      check = true;
    } else if (a == "--allow" && i + 1 < argc) {
      const std::string kv = argv[++i];
      const auto eq = kv.find('=');
      bool known = false;
      for (const Row& r : kRows) known = known || kv.substr(0, eq) == r.name;
      if (eq == std::string::npos || !known) {
        std::cerr << "wbc-table3: --allow '" << kv
                  << "': expected ROW=VALUE with ROW a Table 3 row\n";
        return 2;
      }
      allow[kv.substr(0, eq)] = std::atof(kv.c_str() + eq + 1);
    } else if (a == "--json" && i + 1 < argc) {
      json = argv[++i];
    } else if (!a.empty() && a[0] != '-' && path.empty()) {
      path = a;
    } else {
      std::cerr << "wbc-table3: unknown argument '" << a << "'\n";
      return usage();
    }
  }
  if (path.empty()) return usage();
  std::ifstream f(path);
  if (!f) {
    std::cerr << "wbc-table3: " << path << ": cannot open file\n";
    return 2;
  }
  std::string line;
  if (!std::getline(f, line)) {
    std::cerr << "wbc-table3: " << path << ": empty file\n";
    return 2;
  }
  std::map<std::string, int> col;
  {
    std::stringstream ss(line);
    std::string c;
    int k = 0;
    while (std::getline(ss, c, ',')) col[c] = k++;
  }
  const char* needed[] = {"t",        "wbc_mode",  "gt_roll",  "gt_pitch",       "gt_yaw",
                          "ref_roll", "ref_pitch", "ref_yaw",  "gt_height_feet", "ref_height",
                          "gt_x",     "gt_y",      "gt_z",     "gt_LF_x",        "gt_LF_y",
                          "gt_LF_z",  "gt_RH_x",   "gt_RH_y",  "gt_RH_z",        "ref_LF_x",
                          "ref_LF_y", "ref_LF_z",  "ref_RH_x", "ref_RH_y",       "ref_RH_z"};
  for (const char* n : needed) {
    if (!col.count(n)) {
      std::cerr << "wbc-table3: " << path << ": no column '" << n
                << "' (a log of wbc-sim --controller wbc is needed)\n";
      return 2;
    }
  }
  Acc acc[kNRows];
  std::vector<double> v;
  long line_no = 1;
  while (std::getline(f, line)) {
    ++line_no;
    v.clear();
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::strtod(c.c_str(), nullptr));
    if (v.size() != col.size()) {
      std::cerr << "wbc-table3: " << path << ":" << line_no << ": " << v.size()
                << " fields, header has " << col.size() << "\n";
      return 2;
    }
    const auto g = [&](const char* n) { return v[static_cast<std::size_t>(col[n])]; };
    if (g("t") < t_from || g("wbc_mode") != 2) continue;
    acc[0].add(g("gt_roll") - g("ref_roll"));
    acc[1].add(g("gt_pitch") - g("ref_pitch"));
    acc[2].add(wrap(g("gt_yaw") - g("ref_yaw")));
    if (std::isfinite(g("gt_height_feet"))) acc[3].add(g("gt_height_feet") - g("ref_height"));
    const char* ax[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const std::string a = ax[k];
      const double base = g(("gt_" + a).c_str());
      acc[4 + k].add(g(("gt_RH_" + a).c_str()) - base - g(("ref_RH_" + a).c_str()));
      acc[7 + k].add(g(("gt_LF_" + a).c_str()) - base - g(("ref_LF_" + a).c_str()));
    }
  }
  if (acc[0].n == 0) {
    std::cerr << "wbc-table3: " << path
              << ": no tick with the controller active after t = " << t_from << "\n";
    return 2;
  }
  std::printf("Table 3 (Raiola et al. 2020) from %s, %.0f active ticks\n", path.c_str(), acc[0].n);
  std::printf("%-8s %12s %12s   %12s %12s   %s\n", "", "mean", "std", "paper mean", "paper std",
              "mean <= paper");
  int at_or_below = 0;
  for (int r = 0; r < kNRows; ++r) {
    const bool ok = acc[r].mean() <= kRows[r].paper_mean;
    at_or_below += ok ? 1 : 0;
    std::printf("%-8s %8.4f [%s] %7.4f [%s]   %8.4f [%s] %7.4f [%s]   %s\n", kRows[r].name,
                acc[r].mean(), kRows[r].unit, acc[r].stdev(), kRows[r].unit, kRows[r].paper_mean,
                kRows[r].unit, kRows[r].paper_std, kRows[r].unit, ok ? "yes" : "no");
  }
  std::printf("rows at or below the paper's mean: %d of %d\n", at_or_below, kNRows);
  int failed = 0;
  if (check) {
    for (int r = 0; r < kNRows; ++r) {
      double limit = kRows[r].paper_mean;
      if (allow.count(kRows[r].name)) limit = std::fmax(limit, allow[kRows[r].name]);
      if (!(acc[r].mean() <= limit)) {
        std::printf("check FAILED: %s mean %.4f above %.4f\n", kRows[r].name, acc[r].mean(), limit);
        ++failed;
      }
    }
    std::printf("check: %s\n", failed == 0 ? "ok" : "FAILED");
  }
  if (!json.empty()) {
    const std::string tmp = json + ".partial";
    std::ofstream o(tmp);
    o << "{\n  \"log\": \"" << path << "\",\n  \"active_ticks\": " << acc[0].n
      << ",\n  \"rows\": {";
    for (int r = 0; r < kNRows; ++r) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "%s\n    \"%s\": {\"mean\": %.6g, \"std\": %.6g, \"paper_mean\": %.6g, "
                    "\"paper_std\": %.6g}",
                    r ? "," : "", kRows[r].name, acc[r].mean(), acc[r].stdev(), kRows[r].paper_mean,
                    kRows[r].paper_std);
      o << buf;
    }
    o << "\n  },\n  \"rows_at_or_below_paper\": " << at_or_below << "\n}\n";
    o.close();
    if (!o || std::rename(tmp.c_str(), json.c_str()) != 0) {
      std::cerr << "wbc-table3: cannot write " << json << "\n";
      return 3;
    }
  }
  return failed == 0 ? 0 : 1;
}
