// sim_host/tools — wbc-suite: the rough-terrain scenario suite of issue 8, run with
// wbc-sim (one child process per run, --jobs at a time) with fixed seeds, summarised as
// a table scenario x robot x gait -> pass rate, distance, mean velocity error (per tick,
// |v - v_cmd|, and of the walk's mean speed), max tilt, printed and written as Markdown
// (suite.md) and JSON (suite.json). JSON cells: mean_velocity_error_mps is the per-tick
// mean |v - v_cmd| since session 19 (before: the speed error, now mean_speed_error_mps).
//
// Host only. Every number comes from the runs' JSON summaries (ground truth, computed by
// sim_host/runner.cpp; nothing of it reaches the controller). A run passes when it
// completed without a fall or a controller fault, the base moved at least --pass-distance
// (3 m) forward and the trunk tilt stayed below --pass-tilt (0.5 rad) throughout, from t = 0.
//
// Usage: wbc-suite [--out DIR] [--jobs N] [--seeds N] [--first-seed K] [--robots hyq,anymal]
//                  [--gaits trot,crawl] [--crawl-vx M_S] [--only SUBSTR[,SUBSTR..]]
//                  [--params ROBOT=FILE] [--urdf ROBOT=FILE] [--wbc-sim PATH]
//                  [--require SCENARIO/ROBOT/GAIT>=K ...] [--list]
// Robots: hyq, anymal, and (built with WBC_PUBLISHED_MODELS, i.e. ../shared/models present)
// pub_hyq, pub_anymal_b, the published descriptions (issue 8: "when present"), on every
// scenario as our robots.
// Exit: 0 done (and every --require met), 1 a --require not met, 2 bad input, 3 a run could
// not be started or gave no summary.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct RobotInfo {
  std::string name;
  double mass_kg;          ///< total mass (generated model summary) [kg]
  double leg_scale;        ///< leg length relative to HyQ (thigh + shank) [-]
  bool published = false;  ///< a published description (../shared/models, issue 8)
};
// HyQ-class: 0.35 + 0.35 m legs, 87.2 kg; ANYmal-class: 0.25 + 0.32 m, 30.4 kg (robots/README.md).
// Published (example-robot-data; wbc-sim finds them when built with WBC_PUBLISHED_MODELS):
// HyQ 0.35 + 0.346 m, 86.77 kg; ANYmal B 0.25 + 0.32 m, 30.48 kg (generated model summaries).
const RobotInfo kRobots[] = {{"hyq", 87.2, 1.0},
                             {"anymal", 30.4, 0.57 / 0.70},
                             {"pub_hyq", 86.77, 0.696 / 0.70, true},
                             {"pub_anymal_b", 30.48, 0.57 / 0.70, true}};
#if WBC_PUBLISHED_MODELS
constexpr bool kHavePublished = true;
#else
constexpr bool kHavePublished = false;
#endif

/// One scenario of the suite: terrain and command; random ones run --seeds seeds from
/// --first-seed on.
struct Scenario {
  std::string name;
  std::string group;  ///< target group (README table)
  /// terrain spec with %H (scaled step height), %S (seed) and %X (riser position from the
  /// seed: x0 = 0.775 + 0.025 seed m, seeds 1-24 span 0.8-1.375 m, a few strides; seed 25
  /// starts over at 0.8, so the riser stays inside the 3 m walk) slots
  std::string terrain;
  double step_m = 0;    ///< HyQ step height for %H (scaled by leg length for other robots)
  bool random = false;  ///< seeds matter (terrain or sensor noise)
  std::vector<std::string> gaits;
  double push_bw = 0;     ///< lateral push, fraction of body weight (0.2 s at t = 8 s)
  double friction = 0.8;  ///< simulator mu
  bool noise = false;     ///< sensor noise + gyro bias
  double target = 0;      ///< required pass rate [0..1] (issue 8), 0 = none stated
};

std::vector<Scenario> suite() {
  const std::vector<std::string> T = {"trot"}, TC = {"trot", "crawl"};
  return {
      {"flat", "reference", "flat", 0, false, TC, 0, 0.8, false, 0},
      {"rough_3cm", "heightfield +-3 cm", "heightfield:0.06,0.1,%S", 0, true, T, 0, 0.8, false,
       1.0},
      {"rough_6cm", "heightfield +-6 cm", "heightfield:0.12,0.1,%S", 0, true, T, 0, 0.8, false,
       0.9},
      {"cobbles_8cm", "cobbles / ruins", "boxes:0.08,0.25,%S", 0, true, TC, 0, 0.8, false, 0.9},
      {"step_up_5cm", "step 5 cm", "step:%H,1.0", 0.05, false, TC, 0, 0.8, false, 1.0},
      {"step_down_5cm", "step 5 cm", "step:-%H,1.0", 0.05, false, TC, 0, 0.8, false, 1.0},
      {"step_up_10cm", "step 10 cm", "step:%H,1.0", 0.10, false, TC, 0, 0.8, false, 0.9},
      {"step_down_10cm", "step 10 cm", "step:-%H,1.0", 0.10, false, TC, 0, 0.8, false, 0.9},
      // The 10 cm steps with the riser at a position per seed (the cells above: one position,
      // where a gait's footfalls land is one draw; tests/suite/README.md "HyQ's crawl sway").
      {"step_x_up_10cm", "step 10 cm", "step:%H,%X", 0.10, true, TC, 0, 0.8, false, 0.9},
      {"step_x_down_10cm", "step 10 cm", "step:-%H,%X", 0.10, true, TC, 0, 0.8, false, 0.9},
      {"slope_up_10deg", "slope 10 deg", "ramp:10,0.8,4", 0, false, T, 0, 0.8, false, 1.0},
      {"slope_down_10deg", "slope 10 deg", "ramp:-10,0.8,4", 0, false, T, 0, 0.8, false, 1.0},
      {"slope_up_20deg", "slope 20 deg", "ramp:20,0.8,4", 0, false, T, 0, 0.8, false, 0.9},
      {"slope_down_20deg", "slope 20 deg", "ramp:-20,0.8,4", 0, false, T, 0, 0.8, false, 0.9},
      {"low_friction_mu0.5", "low friction", "flat", 0, false, T, 0, 0.5, false, 0},
      {"push_0.1bw", "push", "flat", 0, false, T, 0.1, 0.8, false, 0},
      {"push_0.2bw", "push", "flat", 0, false, T, 0.2, 0.8, false, 1.0},
      {"push_0.3bw", "push", "flat", 0, false, T, 0.3, 0.8, false, 0},
      {"sensor_noise_bias", "sensor noise", "flat", 0, true, T, 0, 0.8, true, 0},
  };
}

struct Options {
  std::string out = "out/suite";
  int jobs = 2;
  int seeds = 10;
  /// First seed of the random scenarios (seeds first_seed .. first_seed + seeds - 1): the
  /// rates over hundreds of seeds the README quotes run in pieces or all at once.
  int first_seed = 1;
  /// hyq, anymal, and the published descriptions when wbc-sim has them (main()).
  std::vector<std::string> robots = {"hyq", "anymal"};
  std::vector<std::string> only;
  std::vector<std::string> gaits = {"trot", "crawl"};
  std::map<std::string, std::string> params;
  /// Simulated URDF per robot (wbc-sim --urdf): the plant changes, the controller's
  /// generated model does not (for example the same robot without its leg collisions).
  std::map<std::string, std::string> urdf;
  std::string wbc_sim;
  std::vector<std::string> require;
  bool list = false;
  double pass_distance = 3.0, pass_tilt = 0.5;
  double vx = 0.25;  ///< commanded forward speed [m/s]
  /// Crawl speed [m/s]: a crawl steps each leg once per cycle 1 / (f_sw (1 - D)), so its
  /// speed is at most max_step_length f_sw (1 - D): HyQ 0.3 * 2.5 * 0.25 = 0.19, ANYmal
  /// 0.3 * 2.5 * 0.2 = 0.15 m/s (params.yaml). 0.2 m/s is past both; the suite crawls at
  /// 0.15 (the 0.2-0.3 m/s is a trot speed at these gait timings).
  double crawl_vx = 0.15;
};

struct Run {
  std::string scenario, robot, gait;
  int seed = 1;
  std::vector<std::string> args;
  std::string json, log;
  pid_t pid = -1;
  // results
  bool ok = false;  ///< summary read
  bool fell = false;
  double dx = 0, fall_time = -1;
  double verr = 0;   ///< mean over ticks of |v - v_cmd| (planar, H) [m/s]
  double vmean = 0;  ///< |mean v_x - mean v_x,cmd|, the walk's speed error [m/s]
  double tilt = 0;   ///< max trunk tilt over the whole run, from t = 0 [rad]
  std::string fall_reason;
  std::string csv;         ///< coarse log (every 20th tick): the controller's fault bits
  unsigned faults = 0;     ///< controller fault bits seen during the run
  double fault_time = -1;  ///< first logged tick with a fault [s]
  bool pass = false;
};

/// Fault bits (firmware/controller/controller.hpp) as words.
std::string faultNames(unsigned f) {
  static const char* kNames[] = {
      "sensor_not_finite", "sensor_stale", "qp_failure",      "output_not_finite", "joint_limit",
      "torque_limit",      "tilt",         "command_timeout", "not_configured"};
  std::string out;
  for (unsigned b = 0; b < 9; ++b)
    if (f & (1u << b)) {
      if (!out.empty()) out.push_back('+');
      out.append(kNames[b]);
    }
  return out;
}

/// The controller's faults from the coarse CSV log (column wbc_faults).
void readFaults(Run& r) {
  std::ifstream f(r.csv);
  std::string line;
  if (!std::getline(f, line)) return;
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) head.push_back(h);
  const auto it = std::find(head.begin(), head.end(), "wbc_faults");
  if (it == head.end()) return;
  const auto col = static_cast<std::size_t>(it - head.begin());
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string v, t;
    for (std::size_t k = 0; std::getline(ls, v, ','); ++k) {
      if (k == 0) t = v;
      if (k == col) {
        const auto bits = static_cast<unsigned>(std::strtod(v.c_str(), nullptr));
        if (bits != 0 && r.faults == 0) r.fault_time = std::strtod(t.c_str(), nullptr);
        r.faults |= bits;
        break;
      }
    }
  }
}

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, c);)
    if (!f.empty()) out.push_back(f);
  return out;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

std::string replaceAll(std::string s, const std::string& a, const std::string& b) {
  for (std::size_t p = s.find(a); p != std::string::npos; p = s.find(a, p + b.size()))
    s.replace(p, a.size(), b);
  return s;
}

/// Value of a top-level key in wbc-sim's flat JSON summary (numbers, true/false, strings).
bool jsonValue(const std::string& text, const std::string& key, std::string& v) {
  const std::string k = "\"" + key + "\": ";
  const auto p = text.find(k);
  if (p == std::string::npos) return false;
  auto b = p + k.size();
  auto e = text.find_first_of(",\n}", b);
  v = text.substr(b, e - b);
  if (!v.empty() && v.front() == '"') {
    e = text.find('"', b + 1);
    v = text.substr(b + 1, e - b - 1);
  }
  return true;
}

double jsonNumber(const std::string& text, const std::string& key) {
  std::string v;
  if (!jsonValue(text, key, v) || v == "null") return NAN;
  return std::strtod(v.c_str(), nullptr);
}

bool readSummary(Run& r, const Options& o) {
  std::ifstream f(r.json);
  if (!f) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  std::string fell;
  if (!jsonValue(t, "fell", fell)) return false;
  r.fell = fell == "true";
  r.dx = jsonNumber(t, "displacement_x_m");
  r.verr = jsonNumber(t, "v_err_mean_mps");
  r.vmean = std::abs(jsonNumber(t, "mean_vx_mps") - jsonNumber(t, "cmd_mean_vx_mps"));
  // The pass: tilt below the limit "throughout", so from t = 0, not the stats window.
  r.tilt = jsonNumber(t, "tilt_max_run_rad");
  r.fall_time = jsonNumber(t, "fall_time_s");
  jsonValue(t, "fall_reason", r.fall_reason);
  const double code = jsonNumber(t, "exit_code");
  r.ok = code == 0 || code == 1;
  // A controller fault (readFaults(), read before this) ends in damping: never a pass, even
  // when it trips after the distance is covered.
  r.pass = r.ok && !r.fell && r.faults == 0 && r.dx >= o.pass_distance && r.tilt < o.pass_tilt;
  return r.ok;
}

pid_t start(Run& r) {
  std::vector<char*> argv;
  for (auto& a : r.args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, r.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

/// A robot this wbc-suite can run (the published descriptions only when built with them).
bool knownRobot(const std::string& name) {
  return std::any_of(std::begin(kRobots), std::end(kRobots), [&](const RobotInfo& k) {
    return k.name == name && (kHavePublished || !k.published);
  });
}

int usage(const std::string& msg) {
  std::cerr
      << "wbc-suite: error: " << msg
      << "\nusage: wbc-suite [--out DIR] [--jobs N] [--seeds N] [--first-seed K] [--robots A,B] "
         "[--gaits trot,crawl] [--crawl-vx M_S] [--only SUBSTR,..] [--params ROBOT=FILE] "
         "[--urdf ROBOT=FILE] [--wbc-sim PATH] "
         "[--require SCENARIO/ROBOT/GAIT>=K] [--list]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (kHavePublished) o.robots = {"hyq", "anymal", "pub_hyq", "pub_anymal_b"};
  const std::string known = kHavePublished ? "hyq, anymal, pub_hyq, pub_anymal_b" : "hyq, anymal";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string { return i + 1 < argc ? argv[++i] : std::string(); };
    if (a == "--out") {
      o.out = val();
    } else if (a == "--jobs" || a == "--seeds" || a == "--first-seed") {
      const std::string v = val();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      // Seeds: up to 1000 runs per cell (the over-seeds rates); a first seed up to 1e6.
      const long n_max = a == "--jobs" ? 100 : (a == "--seeds" ? 1000 : 1000000);
      if (v.empty() || *end != '\0' || n < 1 || n > n_max)
        return usage(a + " needs 1.." + std::to_string(n_max) + ", got '" + v + "'");
      (a == "--jobs" ? o.jobs : (a == "--seeds" ? o.seeds : o.first_seed)) = static_cast<int>(n);
    } else if (a == "--crawl-vx") {
      const std::string v = val();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(x > 0.01) || !(x <= 1.0))
        return usage("--crawl-vx needs a speed in (0.01, 1] m/s, got '" + v + "'");
      o.crawl_vx = x;
    } else if (a == "--robots") {
      o.robots = split(val(), ',');
      for (const auto& r : o.robots)
        if (!knownRobot(r)) return usage("unknown robot '" + r + "' (known: " + known + ")");
    } else if (a == "--gaits") {
      o.gaits = split(val(), ',');
      for (const auto& g : o.gaits)
        if (g != "trot" && g != "crawl") return usage("unknown gait '" + g + "' (trot, crawl)");
    } else if (a == "--only") {
      o.only = split(val(), ',');
    } else if (a == "--params" || a == "--urdf") {
      const std::string v = val();
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) return usage(a + " needs ROBOT=FILE");
      if (!fs::exists(v.substr(eq + 1))) return usage(a + ": no file '" + v.substr(eq + 1) + "'");
      (a == "--params" ? o.params : o.urdf)[v.substr(0, eq)] =
          fs::absolute(v.substr(eq + 1)).string();
    } else if (a == "--wbc-sim") {
      o.wbc_sim = val();
    } else if (a == "--require") {
      const std::string v = val();
      if (v.find(">=") == std::string::npos || split(v.substr(0, v.find(">=")), '/').size() != 3)
        return usage("--require needs SCENARIO/ROBOT/GAIT>=K, got '" + v + "'");
      o.require.push_back(v);
    } else if (a == "--list") {
      o.list = true;
    } else if (a == "--help" || a == "-h") {
      usage("help");
      return 0;
    } else {
      return usage("unknown option '" + a + "'");
    }
  }
  // A file for a robot that is not run would be ignored without a word.
  for (const auto* files : {&o.params, &o.urdf})
    for (const auto& [robot, file] : *files) {
      if (!knownRobot(robot))
        return usage("a file is given for unknown robot '" + robot + "' (known: " + known + ")");
      if (std::find(o.robots.begin(), o.robots.end(), robot) == o.robots.end())
        return usage("a file is given for robot '" + robot + "', which is not run (--robots)");
    }
  if (o.wbc_sim.empty()) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    o.wbc_sim = (self.parent_path() / "wbc-sim").string();
  }
  if (!o.list && access(o.wbc_sim.c_str(), X_OK) != 0)
    return usage("no wbc-sim at '" + o.wbc_sim + "' (--wbc-sim PATH)");

  // ---- the runs ----
  std::vector<Run> runs;
  for (const Scenario& sc : suite()) {
    if (!o.only.empty() && std::none_of(o.only.begin(), o.only.end(), [&](const std::string& s) {
          return sc.name.find(s) != std::string::npos;
        }))
      continue;
    for (const std::string& robot : o.robots) {
      const RobotInfo& ri = *std::find_if(std::begin(kRobots), std::end(kRobots),
                                          [&](const RobotInfo& k) { return k.name == robot; });
      for (const std::string& gait : sc.gaits) {
        if (std::find(o.gaits.begin(), o.gaits.end(), gait) == o.gaits.end()) continue;
        const int first = sc.random ? o.first_seed : 1;
        const int last = sc.random ? o.first_seed + o.seeds - 1 : 1;
        for (int seed = first; seed <= last; ++seed) {
          Run r;
          r.scenario = sc.name;
          r.robot = robot;
          r.gait = gait;
          r.seed = seed;
          std::string terrain = replaceAll(sc.terrain, "%S", std::to_string(seed));
          terrain = replaceAll(terrain, "%H", fmt("%.3f", sc.step_m * ri.leg_scale));
          terrain = replaceAll(terrain, "%X", fmt("%.3f", 0.775 + 0.025 * (1 + (seed - 1) % 24)));
          // Walk: stand to 2 s, then the gait at vx; long enough to cover 3 m with 15% to spare
          // (crawl: --crawl-vx, the trot's 0.25 is past its step length).
          const double vx = gait == "crawl" ? o.crawl_vx : o.vx;
          const double walk = o.pass_distance * 1.15 / vx;
          const std::string stem = sc.name + "_" + robot + "_" + gait + "_s" + std::to_string(seed);
          r.json = (fs::path(o.out) / "runs" / (stem + ".json")).string();
          r.log = (fs::path(o.out) / "runs" / (stem + ".txt")).string();
          r.csv = (fs::path(o.out) / "runs" / (stem + ".csv")).string();
          r.args = {o.wbc_sim,
                    "--robot",
                    robot,
                    "--controller",
                    "wbc",
                    "--terrain",
                    terrain,
                    "--seed",
                    std::to_string(seed),
                    "--quiet",
                    "--json",
                    r.json,
                    "--duration",
                    fmt("%.2f", 2.0 + walk + 1.0),
                    "--stats-start",
                    "1",
                    "--log",
                    r.csv,
                    "--log-every",
                    "20"};
          std::string scen = (fs::path(o.out) / "runs" / (stem + ".scenario")).string();
          r.args.insert(r.args.end(), {"--scenario", scen});
          std::ostringstream text;
          text << "# wbc-suite: " << stem << "\nat 0 gait=stand\nat 2 gait=" << gait << " vx=" << vx
               << "\n";
          if (sc.push_bw > 0)
            text << "push 8 fy=" << fmt("%.1f", sc.push_bw * ri.mass_kg * 9.81) << " dur=0.2\n";
          r.args.push_back("--friction");
          r.args.push_back(fmt("%.3f", sc.friction));
          if (sc.noise) {
            for (const char* a :
                 {"--encoder-bits", "16", "--qd-noise", "0.02", "--tau-noise", "1.0",
                  "--gyro-noise", "0.005", "--gyro-bias", "0.01,-0.008,0.005", "--acc-noise",
                  "0.05", "--ori-noise", "0.002"})
              r.args.push_back(a);
          }
          if (o.params.count(robot)) {
            r.args.push_back("--params");
            r.args.push_back(o.params[robot]);
          }
          if (o.urdf.count(robot)) {
            r.args.push_back("--urdf");
            r.args.push_back(o.urdf[robot]);
          }
          r.fall_reason = text.str();  // the scenario text until it is written below
          runs.push_back(r);
        }
      }
    }
  }
  if (runs.empty()) return usage("no scenario matches --only");
  if (o.list) {
    for (const Run& r : runs) {
      for (const auto& a : r.args) std::cout << a << ' ';
      std::cout << '\n';
    }
    return 0;
  }
  std::error_code ec;
  fs::create_directories(fs::path(o.out) / "runs", ec);
  if (ec) return usage("cannot create '" + o.out + "/runs': " + ec.message());
  for (Run& r : runs) {
    const auto it = std::find(r.args.begin(), r.args.end(), "--scenario");
    std::ofstream f(*(it + 1));
    f << r.fall_reason;
    r.fall_reason.clear();
    if (!f) return usage("cannot write " + *(it + 1));
  }

  // ---- run, --jobs at a time ----
  std::size_t next = 0, done = 0;
  int running = 0;
  std::map<pid_t, std::size_t> active;
  int failures = 0;
  while (done < runs.size()) {
    while (running < o.jobs && next < runs.size()) {
      Run& r = runs[next];
      fs::remove(r.json, ec);
      r.pid = start(r);
      if (r.pid < 0) {
        std::cerr << "wbc-suite: cannot start " << o.wbc_sim << "\n";
        return 3;
      }
      active[r.pid] = next++;
      ++running;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = active.find(pid);
    if (it == active.end()) continue;
    Run& r = runs[it->second];
    active.erase(it);
    --running;
    ++done;
    readFaults(r);
    if (!readSummary(r, o)) {
      ++failures;
      std::cerr << "wbc-suite: no summary from " << r.json << " (see " << r.log << ")\n";
    }
    std::string fault;
    if (r.faults) {
      fault.append(", controller fault ");
      fault.append(faultNames(r.faults));
      fault.append(fmt(" at %.2f s", r.fault_time));
    }
    std::fprintf(stderr, "[%3zu/%3zu] %-20s %-6s %-5s seed %2d: %s dx %.2f m tilt %.2f%s%s%s\n",
                 done, runs.size(), r.scenario.c_str(), r.robot.c_str(), r.gait.c_str(), r.seed,
                 r.pass ? "pass" : "FAIL", r.dx, r.tilt, r.fell ? " fell: " : "",
                 r.fell ? r.fall_reason.c_str() : "", fault.c_str());
  }
  if (failures > 0) return 3;

  // ---- aggregate: scenario x robot x gait ----
  struct Cell {
    std::string scenario, robot, gait, group;
    double target = 0;
    int n = 0, pass = 0;
    double dx = 0, verr = 0, vmean = 0, tilt = 0;
    std::vector<int> failed_seeds;
    std::map<std::string, int> causes;  ///< why the failed runs failed
  };
  std::vector<Cell> cells;
  for (const Scenario& sc : suite())
    for (const std::string& robot : o.robots)
      for (const std::string& gait : sc.gaits) {
        Cell c;
        c.scenario = sc.name;
        c.robot = robot;
        c.gait = gait;
        c.group = sc.group;
        c.target = sc.target;
        for (const Run& r : runs) {
          if (r.scenario != sc.name || r.robot != robot || r.gait != gait) continue;
          ++c.n;
          c.pass += r.pass ? 1 : 0;
          c.dx += r.dx;
          c.verr += r.verr;
          c.vmean += r.vmean;
          c.tilt = std::max(c.tilt, r.tilt);
          if (!r.pass) {
            c.failed_seeds.push_back(r.seed);
            const std::string why = r.faults                ? faultNames(r.faults)
                                    : r.fell                ? r.fall_reason
                                    : r.tilt >= o.pass_tilt ? std::string("tilt")
                                                            : std::string("short");
            ++c.causes[why];
          }
        }
        if (c.n == 0) continue;
        c.dx /= c.n;
        c.verr /= c.n;
        c.vmean /= c.n;
        cells.push_back(c);
      }

  std::ostringstream md;
  md << "| scenario | robot | gait | runs | pass rate | distance [m] | mean \\|v - v_cmd\\| "
        "[m/s] | \\|mean v_x - v_d\\| [m/s] | max tilt [rad] | target | met | failures "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Cell& c : cells) {
    const double rate = double(c.pass) / c.n;
    // The targets are stated for the trot (and the crawl where the paper uses it).
    const std::string target = c.target > 0 ? fmt("%.0f%%", 100 * c.target) : "-";
    const std::string met = c.target > 0 ? (rate + 1e-9 >= c.target ? "yes" : "**no**") : "";
    md << "| " << c.scenario << " | " << c.robot << " | " << c.gait << " | " << c.n << " | "
       << c.pass << "/" << c.n << " (" << fmt("%.0f", 100 * rate) << "%) | " << fmt("%.2f", c.dx)
       << " | " << fmt("%.3f", c.verr) << " | " << fmt("%.3f", c.vmean) << " | "
       << fmt("%.2f", c.tilt) << " | " << target << " | " << met << " | ";
    for (const auto& [why, n] : c.causes) md << why << " x" << n << " ";
    md << "|\n";
  }
  std::cout << md.str();

  std::ostringstream js;
  js << "{\n  \"pass_distance_m\": " << o.pass_distance << ",\n  \"pass_tilt_rad\": " << o.pass_tilt
     << ",\n  \"first_seed\": " << o.first_seed << ",\n  \"seeds\": " << o.seeds
     << ",\n  \"cells\": [\n";
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const Cell& c = cells[k];
    js << "    {\"scenario\": \"" << c.scenario << "\", \"robot\": \"" << c.robot
       << "\", \"gait\": \"" << c.gait << "\", \"runs\": " << c.n << ", \"passed\": " << c.pass
       << ", \"pass_rate\": " << fmt("%.4f", double(c.pass) / c.n)
       << ", \"mean_distance_m\": " << fmt("%.4f", c.dx)
       << ", \"mean_velocity_error_mps\": " << fmt("%.4f", c.verr)
       << ", \"mean_speed_error_mps\": " << fmt("%.4f", c.vmean)
       << ", \"max_tilt_rad\": " << fmt("%.4f", c.tilt) << ", \"target\": " << c.target
       << ", \"failures\": {";
    bool first = true;
    for (const auto& [why, n] : c.causes) {
      js << (first ? "" : ", ") << "\"" << why << "\": " << n;
      first = false;
    }
    js << "}, \"failed_seeds\": [";
    for (std::size_t j = 0; j < c.failed_seeds.size(); ++j)
      js << (j ? ", " : "") << c.failed_seeds[j];
    js << "]}" << (k + 1 < cells.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"suite.md", md.str()}, {"suite.json", js.str()}}) {
    const fs::path p = fs::path(o.out) / name;
    std::ofstream f(p.string() + ".partial");
    f << text;
    f.close();
    if (!f) return usage("cannot write " + p.string());
    fs::rename(p.string() + ".partial", p, ec);
  }

  // ---- assertions ----
  int unmet = 0;
  for (const std::string& req : o.require) {
    const auto ge = req.find(">=");
    const auto key = split(req.substr(0, ge), '/');
    const int k = std::atoi(req.c_str() + ge + 2);
    const auto it = std::find_if(cells.begin(), cells.end(), [&](const Cell& c) {
      return c.scenario == key[0] && c.robot == key[1] && c.gait == key[2];
    });
    if (it == cells.end()) {
      std::cerr << "wbc-suite: --require " << req << ": no such cell in this run\n";
      ++unmet;
    } else if (it->pass < k) {
      std::cerr << "wbc-suite: --require " << req << ": only " << it->pass << " of " << it->n
                << " passed\n";
      ++unmet;
    }
  }
  return unmet > 0 ? 1 : 0;
}
