// wbc-timing — worst-case timing of the controller tick (issue #7). See
// `wbc-timing --help` and README.md "Timing and memory figures".
//
// Room: tool on the host and on the robot computer (firmware/app): it links the
// firmware libraries, the params loader and the real-time set-up (wbc_rt), never
// MuJoCo or urdfdom, so it cross-compiles. Host-style code (std containers,
// threads) is fine here: only Controller::tick, which it times, is firmware.
//
// Modes:
//   replay (default)  LOG... replayed through a fresh Controller per pass, each tick
//                     timed with CLOCK_MONOTONIC around tick(); stage split from the
//                     controller's own stage timestamps (ControllerTelemetry::times)
//   --replay-tick K   one tick of one log alone: replay ticks 0..K-1 untimed, keep a
//                     copy of the controller, then restore it and time tick K repeatedly
//                     (--callgrind: the single instrumented tick for valgrind)
//   --cyclic S        cyclictest-style: wake-up latency of clock_nanosleep(TIMER_ABSTIME)
//                     against absolute deadlines at --period-us (default 1000 = 1 kHz)
//   --sizes           sizeof of the controller and the solver state / workspaces
//
// Exit codes: 0 ok, 2 bad input (message names the file and the problem), 3 runtime error.
#include <pthread.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/params_yaml.hpp"
#include "app/rt/rt.hpp"
#include "app/sensor_log.hpp"
#include "app/timing/callgrind.hpp"
#include "app/timing/timing_stats.hpp"
#include "controller/controller.hpp"
#include "qp/qp_shapes.hpp"
#include "registry.hpp"

namespace {

using namespace wbc;
using timing::jarr;
using timing::jbool;
using timing::JFields;
using timing::jint;
using timing::jnum;
using timing::jobj;
using timing::jstr;
using timing::jsummary;
using timing::summarize;
using timing::Summary;

const char* kUsage =
    "usage: wbc-timing [options] LOG...          replay sensor logs, time every tick\n"
    "       wbc-timing --replay-tick K|last LOG  time one tick alone (state restored before it)\n"
    "       wbc-timing --cyclic SECONDS          wake-up latency on absolute 1 kHz deadlines\n"
    "       wbc-timing --sizes                   static memory of the controller and solver\n"
    "logs: written by wbc-sim --record-sensors (format: firmware/app/sensor_log.hpp),\n"
    "      scripts/record_timing_logs.sh records the standard set\n"
    "options:\n"
    "  --params FILE        params file for every log (default: the path in the log header;\n"
    "                       its contents must hash-equal the recorded one)\n"
    "  --allow-params-mismatch  replay although the params file differs from the recorded one\n"
    "  --robot NAME         fail unless every log was recorded with this robot\n"
    "  --min-ticks N        replay passes until >= N ticks are timed (default 100000)\n"
    "  --passes N           exactly N passes over the logs (overrides --min-ticks)\n"
    "  --repeat N           --replay-tick: timed repetitions (default 1000)\n"
    "  --burst-ms N         replay in bursts of N ms of ticks, each followed by an N ms sleep\n"
    "                       (default 5; 0 = back to back). A SCHED_FIFO thread that never\n"
    "                       sleeps is stopped by RT throttling (sched_rt_runtime_us) for\n"
    "                       50 ms every second; the robot's loop sleeps between ticks too\n"
    "  --pace-us N          instead: every tick on an absolute deadline grid of N us (the\n"
    "                       robot loop's cache conditions; 1e5 ticks at 1000 us = 100 s)\n"
    "  --callgrind          --replay-tick: collect only that tick (run under valgrind\n"
    "                       --tool=callgrind --instr-atstart=no --collect-atstart=no)\n"
    "  --period-us N        --cyclic: period [us] (default 1000)\n"
    "  --fifo PRIO          SCHED_FIFO priority 1..99 for the timed thread\n"
    "  --cpu N              pin the timed thread to CPU N\n"
    "  --mlock              mlockall(MCL_CURRENT|MCL_FUTURE) + 256 KiB stack prefault\n"
    "  --load N             N background load threads (memory-streaming busy loops) on the\n"
    "                       CPUs other than --cpu's (unpinned without --cpu)\n"
    "  --json FILE          JSON report ('-' = stdout, then the text report goes to stderr)\n"
    "  --out DIR            report.txt, report.json, histogram.dat/.png, worst_tick.wbclog\n"
    "  --png FILE           latency histogram as PNG (needs gnuplot on PATH)\n"
    "  --dump-worst FILE    the worst tick's log prefix (replay: --replay-tick last FILE)\n"
    "  --sizes              also print the static memory figures\n"
    "exit: 0 ok, 2 bad input, 3 runtime error\n";

int bad(const std::string& msg) {
  std::fprintf(stderr, "wbc-timing: error: %s\n", msg.c_str());
  return 2;
}

bool parseLong(const char* s, long long& v) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoll(s, &end, 10);
  return *end == '\0' && errno == 0;
}

struct Options {
  std::vector<std::string> logs;
  std::string params, robot, json, out_dir, png, dump_worst;
  bool allow_params_mismatch = false, callgrind = false, sizes = false, mlock = false;
  long long min_ticks = 100000, passes = 0, repeat = 1000, period_us = 1000;
  long long burst_ms = 5, pace_us = 0;
  long long replay_tick = -2;  ///< -2: not in that mode; -1: last
  double cyclic_s = 0;
  int fifo = 0, cpu = -1, load = 0;
};

// ---------------------------------------------------------------- conditions

struct RtState {
  std::string text;  ///< human-readable lines
  std::string json;
};

std::string readFirstLine(const char* path) {
  std::ifstream f(path);
  std::string s;
  std::getline(f, s);
  return s;
}

/// Hypervisor steal time of all CPUs so far [ms] (/proc/stat "cpu" line, 8th value;
/// USER_HZ resolution, typically 10 ms), -1 if unknown. On a VM, time the vCPU was
/// runnable but the host ran something else: no guest priority prevents it.
double stealMs() {
  std::ifstream f("/proc/stat");
  std::string cpu;
  long long v[8] = {0, 0, 0, 0, 0, 0, 0, -1};
  f >> cpu;
  for (long long& x : v) f >> x;
  const long hz = sysconf(_SC_CLK_TCK);
  if (!f || cpu != "cpu" || v[7] < 0 || hz <= 0) return -1;
  return static_cast<double>(v[7]) * 1000.0 / static_cast<double>(hz);
}

#ifndef WBC_MARCH_STRING
#define WBC_MARCH_STRING ""
#endif
/// The CPU the tick was compiled for (CMake WBC_MARCH) and the widest vector ISA the
/// compiler was allowed: instruction counts and tick times depend on both.
std::string buildMarch() {
  const std::string m = WBC_MARCH_STRING;
  return m.empty() ? std::string("compiler default") : "-march=" + m;
}
const char* buildVectorIsa() {
#if defined(__AVX512F__)
  return "AVX-512";
#elif defined(__AVX2__) && defined(__FMA__)
  return "AVX2 + FMA";
#elif defined(__AVX__)
  return "AVX";
#elif defined(__SSE2__)
  return "SSE2";
#elif defined(__ARM_NEON)
  return "NEON";
#else
  return "none";
#endif
}

std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0 || line.rfind("Model", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return line.substr(c + 2);
    }
  }
  return "unknown";
}

/// Background load: each thread streams through its own 8 MiB buffer (cache and
/// memory-bus pressure, not just a spinning ALU), pinned to one of `cpus` if given.
class LoadGenerator {
 public:
  ~LoadGenerator() { stop(); }
  void start(int n, const std::vector<int>& cpus) {
    for (int i = 0; i < n; ++i) {
      const int cpu = cpus.empty() ? -1 : cpus[static_cast<std::size_t>(i) % cpus.size()];
      threads_.emplace_back([this, cpu] {
        if (cpu >= 0) (void)rt::pinToCpu(cpu);
        std::vector<std::uint64_t> buf(1 << 20, 1);
        std::uint64_t acc = 0;
        while (!stop_.load(std::memory_order_relaxed)) {
          for (std::size_t j = 0; j < buf.size(); j += 8) {
            buf[j] = buf[j] * 6364136223846793005ull + acc;
            acc += buf[j] >> 7;
          }
        }
        sink_.fetch_add(acc, std::memory_order_relaxed);
      });
      cpus_used_.push_back(cpu);
    }
  }
  void stop() {
    stop_ = true;
    for (auto& t : threads_)
      if (t.joinable()) t.join();
    threads_.clear();
  }
  const std::vector<int>& cpus() const { return cpus_used_; }

 private:
  std::vector<std::thread> threads_;
  std::vector<int> cpus_used_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sink_{0};
};

/// Applies the requested RT options to the calling thread (load threads first, so
/// they do not inherit SCHED_FIFO or the pinning) and describes what is in effect.
RtState setUpRealTime(const Options& o, LoadGenerator& load) {
  RtState st;
  std::vector<std::string> lines;
  std::vector<int> other;
  const int ncpu = rt::onlineCpus();
  if (o.cpu >= 0)
    for (int c = 0; c < ncpu; ++c)
      if (c != o.cpu) other.push_back(c);
  if (o.load > 0) load.start(o.load, other);

  auto item = [&](const char* name, bool requested, const rt::RtResult& r,
                  const std::string& extra_text, const std::string& extra_json) {
    std::string t = "  ";  // appended piecewise: GCC 12 -Wrestrict false positive on a + b + c
    t += name;
    t += ": ";
    if (!requested)
      t += "off (not requested)";
    else if (r.ok)
      t += "IN EFFECT" + extra_text;
    else
      t += std::string("NOT in effect: ") + r.reason;
    lines.push_back(t);
    return jobj({{"requested", jbool(requested)},
                 {"in_effect", jbool(requested && r.ok)},
                 {"errno", jint(requested ? r.err : 0)},
                 {"reason", jstr(requested ? r.reason : "not requested")},
                 {"value", extra_json}});
  };
  rt::RtResult r_lock, r_cpu, r_fifo;
  if (o.mlock) {
    r_lock = rt::lockMemory();
    if (r_lock.ok) rt::prefaultStack(256 * 1024);
  }
  if (o.cpu >= 0) r_cpu = rt::pinToCpu(o.cpu);
  if (o.fifo > 0) r_fifo = rt::setFifoPriority(o.fifo);
  const std::string j_lock =
      item("mlockall", o.mlock, r_lock, " (+256 KiB stack prefault)", "null");
  const std::string j_cpu =
      item("affinity", o.cpu >= 0, r_cpu, " (CPU " + std::to_string(o.cpu) + ")", jint(o.cpu));
  const std::string j_fifo = item("sched_fifo", o.fifo > 0, r_fifo,
                                  " (priority " + std::to_string(o.fifo) + ")", jint(o.fifo));
  std::string load_cpus = "unpinned";
  std::vector<std::string> jl;
  if (!other.empty()) {
    load_cpus = "CPUs";
    for (int c : other) {
      load_cpus += ' ';
      load_cpus += std::to_string(c);
      jl.push_back(jint(c));
    }
  }
  lines.push_back("  load: " +
                  (o.load > 0 ? std::to_string(o.load) + " memory-streaming thread(s), " + load_cpus
                              : std::string("none generated")));
  int prio = 0;
  const char* policy = rt::currentPolicyName(&prio);
  utsname u{};
  uname(&u);
  const std::string kernel = std::string(u.release) + " " + u.version;
  const bool preempt_rt = kernel.find("PREEMPT_RT") != std::string::npos;
  const std::string loadavg = readFirstLine("/proc/loadavg");
  const std::string rt_runtime = readFirstLine("/proc/sys/kernel/sched_rt_runtime_us");
  const std::string rt_period = readFirstLine("/proc/sys/kernel/sched_rt_period_us");
  lines.push_back(std::string("  timed thread: ") + policy + " priority " + std::to_string(prio) +
                  "; kernel " + u.release + (preempt_rt ? " (PREEMPT_RT)" : " (no PREEMPT_RT)") +
                  "; " + std::to_string(ncpu) + " CPUs online (" + cpuModel() +
                  "); loadavg at start " + loadavg);
  lines.push_back("  build: " + buildMarch() + " (vector ISA " + buildVectorIsa() + "), scalar " +
                  (sizeof(Scalar) == 4 ? "float" : "double"));
  lines.push_back("  RT throttling: sched_rt_runtime_us " + rt_runtime + " of sched_rt_period_us " +
                  rt_period + "; replay pacing: " +
                  (o.cyclic_s > 0   ? std::string("n/a (cyclic mode)")
                   : o.pace_us > 0  ? "one tick per " + std::to_string(o.pace_us) + " us deadline"
                   : o.burst_ms > 0 ? "bursts of " + std::to_string(o.burst_ms) + " ms + " +
                                          std::to_string(o.burst_ms) + " ms sleep"
                                    : std::string("back to back")));
  for (const auto& l : lines) st.text += l + "\n";
  st.json = jobj({{"mlockall", j_lock},
                  {"affinity", j_cpu},
                  {"sched_fifo", j_fifo},
                  {"load_threads", jint(o.load)},
                  {"load_cpus", jarr(jl)},
                  {"policy", jstr(policy)},
                  {"priority", jint(prio)},
                  {"kernel", jstr(kernel)},
                  {"preempt_rt", jbool(preempt_rt)},
                  {"cpus_online", jint(ncpu)},
                  {"cpu_model", jstr(cpuModel())},
                  {"march", jstr(buildMarch())},
                  {"vector_isa", jstr(buildVectorIsa())},
                  {"loadavg_start", jstr(loadavg)},
                  {"sched_rt_runtime_us", jstr(rt_runtime)},
                  {"sched_rt_period_us", jstr(rt_period)},
                  {"pace_us", jint(o.pace_us)},
                  {"burst_ms", jint(o.pace_us > 0 ? 0 : o.burst_ms)}});
  return st;
}

// ---------------------------------------------------------------- logs

struct LoadedLog {
  std::string path;
  app::SensorLog log;
  ControllerParams params{};
  const RobotModel* model = nullptr;
  std::string params_path;
};

bool loadLog(const std::string& path, const Options& o, LoadedLog& out, std::string& error) {
  out.path = path;
  if (!app::readSensorLog(path, out.log, error)) return false;
  const app::SensorLogHeader& h = out.log.header;
  if (!o.robot.empty() && h.robot != o.robot) {
    error = "sensor log '" + path + "' was recorded with robot '" + h.robot + "', --robot says '" +
            o.robot + "'";
    return false;
  }
  out.model = findRobotModel(h.robot.c_str());
  if (out.model == nullptr || out.model->constants == nullptr) {
    error = "sensor log '" + path + "': robot '" + h.robot + "' is not compiled into this build";
    return false;
  }
  out.params_path = o.params.empty() ? h.params_file : o.params;
  if (out.params_path.empty()) {
    error = "sensor log '" + path + "' names no params file; pass --params FILE";
    return false;
  }
  std::uint64_t hash = 0;
  if (!app::hashFile(out.params_path, hash, error)) {
    error = "params for '" + path + "': " + error + (o.params.empty() ? " (pass --params)" : "");
    return false;
  }
  if (hash != h.params_hash && !o.allow_params_mismatch) {
    error = "params file '" + out.params_path + "' differs from the one '" + path +
            "' was recorded with (FNV-1a " + std::to_string(hash) + " vs " +
            std::to_string(h.params_hash) + "); pass --allow-params-mismatch to replay anyway";
    return false;
  }
  // The params files name their robot (top-level "robot: NAME"); a params file of
  // another robot would configure the controller with the wrong posture and gains.
  {
    std::ifstream pf(out.params_path);
    std::string line;
    while (std::getline(pf, line)) {
      if (line.rfind("robot:", 0) != 0) continue;
      std::istringstream ls(line.substr(6));
      std::string name;
      ls >> name;
      if (!name.empty() && name != h.robot) {
        error = "params file '" + out.params_path + "' is for robot '" + name + "', sensor log '" +
                path + "' was recorded with robot '" + h.robot + "'";
        return false;
      }
      break;
    }
  }
  const app::ParamsLoadResult r = app::loadParams(out.params_path, out.params);
  if (!r.ok) {
    error = r.error;
    return false;
  }
  out.params.use_s3 = h.use_s3;
  return true;
}

std::unique_ptr<Controller> freshController(const LoadedLog& l) {
  auto c = std::make_unique<Controller>();
  if (!c->configure(*l.model, l.params, static_cast<Scalar>(l.log.header.dt_s))) return nullptr;
  return c;
}

/// Bitwise comparison of a replayed command with the recorded one (as doubles).
bool sameAsRecorded(const hal::ActuatorCommand& a, const hal::ActuatorCommand& rec,
                    double& max_tau_diff) {
  bool same = a.mode == rec.mode;
  for (int j = 0; j < kNj; ++j) {
    const double d =
        std::abs(static_cast<double>(a.tau_ff[j]) - static_cast<double>(rec.tau_ff[j]));
    max_tau_diff = std::max(max_tau_diff, d);
    same = same && static_cast<double>(a.tau_ff[j]) == static_cast<double>(rec.tau_ff[j]) &&
           static_cast<double>(a.q_ref[j]) == static_cast<double>(rec.q_ref[j]) &&
           static_cast<double>(a.kp[j]) == static_cast<double>(rec.kp[j]) &&
           static_cast<double>(a.kd[j]) == static_cast<double>(rec.kd[j]);
  }
  return same;
}

int qpIterations(const ControllerTelemetry& t) {
  return t.qp.iterations[0] + t.qp.iterations[1] + t.qp.iterations[2];
}

// ---------------------------------------------------------------- output helpers

bool writeFile(const std::string& path, const std::string& text, std::string& error) {
  const std::string part = path + ".part";
  {
    std::ofstream f(part);
    f << text;
    if (!f) {
      error = "cannot write '" + path + "'";
      std::remove(part.c_str());
      return false;
    }
  }
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    error = "cannot rename '" + part + "' to '" + path + "'";
    return false;
  }
  return true;
}

bool haveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

/// histogram.dat (1 us bins up to the maximum) and, if gnuplot is on PATH, the PNG.
/// Returns a line saying what was written.
std::string writeHistogramFiles(const std::vector<std::int64_t>& ns, const std::string& png,
                                const std::string& title, std::string& png_status) {
  png_status = "not requested";
  if (png.empty()) return "";
  std::int64_t mx = 0;
  for (std::int64_t x : ns) mx = std::max(mx, x);
  const int bins = static_cast<int>(std::min<std::int64_t>(mx / 1000 + 2, 100000));
  const timing::Histogram h = timing::histogram(ns, 1000, bins);
  std::string dat = "# bin_lo_us count (1 us bins)\n";
  for (std::size_t i = 0; i < h.counts.size(); ++i)
    if (h.counts[i] > 0) dat += std::to_string(i) + " " + std::to_string(h.counts[i]) + "\n";
  const std::string dat_path = png + ".dat";
  std::string err;
  if (!writeFile(dat_path, dat, err)) {
    png_status = "not written: " + err;
    return "  histogram: " + png_status + "\n";
  }
  if (!haveGnuplot()) {
    png_status = "not written: gnuplot not found on PATH (data in " + dat_path + ")";
    return "  histogram PNG " + png_status + "\n";
  }
  const std::string gp = png + ".gp";
  std::string script =
      "set terminal pngcairo size 1000,600 noenhanced\n"
      "set output '" +
      png +
      "'\n"
      "set title '" +
      title +
      "'\n"
      "set xlabel 'latency [us] (1 us bins)'\nset ylabel 'count'\nset logscale y\n"
      "set logscale x\nset yrange [0.5:*]\nset grid\nset style fill solid\n"
      "plot '" +
      dat_path + "' using ($1+0.5):2 with impulses lw 2 title 'samples'\n";
  if (!writeFile(gp, script, err)) {
    png_status = "not written: " + err;
    return "  histogram: " + png_status + "\n";
  }
  const std::string cmd = "gnuplot '" + gp + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    // pngcairo may be missing (gnuplot-nox has it; minimal builds may not): try png.
    script.replace(0, script.find('\n'), "set terminal png size 1000,600");
    if (!writeFile(gp, script, err) || std::system(cmd.c_str()) != 0) {
      png_status = "not written: gnuplot failed";
      return "  histogram PNG " + png_status + "\n";
    }
  }
  png_status = "written";
  return "  histogram PNG: " + png + " (data " + dat_path + ")\n";
}

std::string fmtSummary(const char* name, const Summary& s) {
  char b[256];
  std::snprintf(b, sizeof b,
                "  %-12s n %8zu  min %7.2f  median %7.2f  p99 %7.2f  p99.9 %7.2f  max %8.2f  "
                "mean %7.2f us\n",
                name, s.count, static_cast<double>(s.min_ns) * 1e-3,
                static_cast<double>(s.median_ns) * 1e-3, static_cast<double>(s.p99_ns) * 1e-3,
                static_cast<double>(s.p999_ns) * 1e-3, static_cast<double>(s.max_ns) * 1e-3,
                s.mean_ns * 1e-3);
  return b;
}

/// Text histogram rows of 2 us up to 2 x p99.9 (at least 40 us), then "above".
std::string textHist(const std::vector<std::int64_t>& v, const Summary& s) {
  const std::int64_t to = std::max<std::int64_t>(40000, 2 * s.p999_ns);
  const std::int64_t row = std::max<std::int64_t>(1000, (to / 30 + 999) / 1000 * 1000);
  return timing::textHistogram(v, row, to);
}

// ---------------------------------------------------------------- --sizes

std::string sizesReport(std::string& json) {
  struct Item {
    const char* name;
    std::size_t bytes;
    const char* what;
  };
  using Eng1 = qp::detail::Engine<qp::kS1rVars, 0, qp::kS1rMaxIneq>;
  using Eng3 = qp::detail::Engine<qp::kS1Vars, qp::kS3MaxEq, qp::kS1MaxIneq>;
  const Item items[] = {
      {"Controller", sizeof(Controller), "everything the tick keeps (static/member storage)"},
      {"WbcStack", sizeof(WbcStack), "part of Controller: S1 + S3 problems, workspaces, results"},
      {"qp::S1Problem", sizeof(qp::S1Problem), "part of WbcStack (S1 in x, with eq. 4)"},
      {"qp::S1rProblem", sizeof(qp::S1rProblem), "part of WbcStack (S1 as solved)"},
      {"qp::S1rWorkspace", sizeof(qp::S1rWorkspace), "part of WbcStack (warm start, factors)"},
      {"qp::S1rResult", sizeof(qp::S1rResult), "part of WbcStack"},
      {"qp::S3Problem", sizeof(qp::S3Problem), "part of WbcStack"},
      {"qp::S3Workspace", sizeof(qp::S3Workspace), "part of WbcStack (x3 levels)"},
      {"qp::S3Result", sizeof(qp::S3Result), "part of WbcStack (x3 levels)"},
      {"qp Engine (S1)", sizeof(Eng1), "on the stack during a solve (qp::solve local)"},
      {"qp Engine (S3)", sizeof(Eng3), "on the stack during a solve (qp::solve local)"},
      {"WbcTasks", sizeof(WbcTasks), "part of Controller"},
      {"WalkingPatternGenerator", sizeof(WalkingPatternGenerator), "part of Controller"},
      {"ModelDynamics", sizeof(ModelDynamics), "part of Controller"},
      {"ControllerTelemetry", sizeof(ControllerTelemetry), "part of Controller"},
      {"hal::SensorData", sizeof(hal::SensorData), "tick input"},
      {"hal::ActuatorCommand", sizeof(hal::ActuatorCommand), "tick output"},
  };
  std::string t = "static memory (sizeof, this build: Scalar " + std::to_string(sizeof(Scalar)) +
                  " bytes, qp::Real " + std::to_string(sizeof(qp::Real)) + " bytes):\n";
  JFields jf;
  for (const Item& i : items) {
    char b[200];
    std::snprintf(b, sizeof b, "  %-24s %9zu B  %7.1f KiB  %s\n", i.name, i.bytes,
                  static_cast<double>(i.bytes) / 1024.0, i.what);
    t += b;
    jf.emplace_back(i.name, jint(static_cast<long long>(i.bytes)));
  }
  json = jobj(jf);
  return t;
}

// ---------------------------------------------------------------- replay mode

struct TickRef {
  std::size_t log = 0;
  std::size_t tick = 0;
};

int runReplay(const Options& o, std::vector<LoadedLog>& logs, const RtState& rts, std::string& text,
              std::string& json, std::vector<std::int64_t>& hist_ns) {
  std::size_t per_pass = 0;
  for (const auto& l : logs) per_pass += l.log.records.size();
  const long long passes =
      o.passes > 0 ? o.passes
                   : std::max<long long>(1, (o.min_ticks + static_cast<long long>(per_pass) - 1) /
                                                static_cast<long long>(per_pass));
  // Samples [ns]: every tick; the whole-body ticks; per stage (whole-body ticks only).
  std::vector<std::int64_t> all, wbc_ticks, internal;
  constexpr int kStages = 6;
  const char* stage_names[kStages] = {"estimation", "model",    "gait",
                                      "qp_build",   "qp_solve", "torques"};
  std::vector<std::int64_t> stage[kStages];
  const std::size_t total = per_pass * static_cast<std::size_t>(passes);
  all.reserve(total);
  internal.reserve(total);
  wbc_ticks.reserve(total);
  for (auto& s : stage) s.reserve(total);
  // Per log and tick: min / max over passes (min = the tick's own cost, max = + preemption),
  // the QP iterations and stage split of pass 0.
  std::vector<std::vector<std::int64_t>> tick_min(logs.size()), tick_max(logs.size());
  std::vector<std::vector<int>> tick_iter(logs.size());
  std::vector<std::vector<std::uint8_t>> tick_mode(logs.size()), tick_wbc(logs.size());
  std::vector<long long> mismatches(logs.size(), 0), mode_mismatch(logs.size(), 0);
  std::vector<double> max_tau_diff(logs.size(), 0.0);
  std::vector<Mode> final_mode(logs.size(), Mode::kIdle);
  std::vector<long long> iters_all;
  iters_all.reserve(total);
  for (std::size_t li = 0; li < logs.size(); ++li) {
    const std::size_t n = logs[li].log.records.size();
    tick_min[li].assign(n, INT64_MAX);
    tick_max[li].assign(n, 0);
    tick_iter[li].assign(n, 0);
    tick_mode[li].assign(n, 0);
    tick_wbc[li].assign(n, 0);
  }

  const std::int64_t wall0 = rt::monotonicNs();
  hal::ActuatorCommand out;
  rt::PeriodicClock pace;
  if (o.pace_us > 0) pace.start(o.pace_us * 1000);
  std::int64_t burst0 = wall0;
  // Between ticks, never inside the timed window: the robot loop's sleep (see --burst-ms).
  // `timed` false: an untimed replay tick (to reach a candidate), never paced, only
  // interrupted by the burst sleeps (5 ms in --pace-us mode) against RT throttling.
  auto rest = [&](bool timed = true) {
    const long long burst_ms = o.pace_us > 0 ? 5 : o.burst_ms;
    if (o.pace_us > 0 && timed) {
      (void)pace.wait();
    } else if (burst_ms > 0 && rt::monotonicNs() - burst0 >= burst_ms * 1000000) {
      const timespec ts{0, static_cast<long>(burst_ms * 1000000)};
      (void)clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
      burst0 = rt::monotonicNs();
    }
  };
  for (long long pass = 0; pass < passes; ++pass) {
    for (std::size_t li = 0; li < logs.size(); ++li) {
      const LoadedLog& l = logs[li];
      auto ctrl = freshController(l);
      if (!ctrl) {
        text += "wbc-timing: error: Controller::configure rejected the model/params of '" + l.path +
                "'\n";
        return 3;
      }
      const auto& recs = l.log.records;
      for (std::size_t k = 0; k < recs.size(); ++k) {
        const app::SensorLogRecord& r = recs[k];
        rest();
        const std::int64_t t0 = rt::monotonicNs();
        ctrl->tick(r.sensors, r.command, out);
        const std::int64_t t1 = rt::monotonicNs();
        const std::int64_t dt = t1 - t0;
        const ControllerTelemetry& tel = ctrl->telemetry();
        all.push_back(dt);
        internal.push_back(tel.times.total);
        tick_min[li][k] = std::min(tick_min[li][k], dt);
        tick_max[li][k] = std::max(tick_max[li][k], dt);
        if (tel.times.wbc) {
          wbc_ticks.push_back(dt);
          const StageTimes& st = tel.times;
          const std::int64_t v[kStages] = {st.estimation, st.model,    st.gait,
                                           st.qp_build,   st.qp_solve, st.torques};
          for (int s = 0; s < kStages; ++s) stage[s].push_back(v[s]);
          iters_all.push_back(qpIterations(tel));
        }
        if (pass == 0) {
          tick_iter[li][k] = tel.times.wbc ? qpIterations(tel) : 0;
          tick_mode[li][k] = static_cast<std::uint8_t>(ctrl->mode());
          tick_wbc[li][k] = tel.times.wbc ? 1 : 0;
          if (!sameAsRecorded(out, r.actuation, max_tau_diff[li])) ++mismatches[li];
          if (static_cast<std::uint8_t>(ctrl->mode()) != r.mode_after) ++mode_mismatch[li];
        }
      }
      final_mode[li] = ctrl->mode();
    }
  }
  const double wall_s = static_cast<double>(rt::monotonicNs() - wall0) * 1e-9;
  hist_ns = all;

  const Summary s_all = summarize(all), s_wbc = summarize(wbc_ticks), s_int = summarize(internal);
  // The platform's share of the tail: every tick is replayed `passes` times on the same
  // input, so its minimum over the passes is what the tick itself costs here, and a
  // sample's excess over that minimum is time the tick did not use (preemption, interrupts,
  // the hypervisor, cache eviction by others). `all` is in pass, log, tick order.
  std::vector<std::int64_t> own, excess;
  const bool have_own = passes >= 2 && all.size() == per_pass * static_cast<std::size_t>(passes);
  if (have_own) {
    own.reserve(per_pass);
    excess.reserve(all.size());
    for (std::size_t li = 0; li < logs.size(); ++li)
      own.insert(own.end(), tick_min[li].begin(), tick_min[li].end());
    std::size_t i = 0;
    for (long long pass = 0; pass < passes; ++pass)
      for (std::size_t li = 0; li < logs.size(); ++li)
        for (const std::int64_t m : tick_min[li]) excess.push_back(all[i++] - m);
  }
  const Summary s_own = summarize(own), s_excess = summarize(excess);
  Summary s_stage[kStages];
  for (int s = 0; s < kStages; ++s) s_stage[s] = summarize(stage[s]);
  std::vector<std::int64_t> iters64(iters_all.begin(), iters_all.end());
  const Summary s_iter = summarize(iters64);

  // Worst ticks: by the minimum over passes (what the tick itself costs, robust to
  // preemption), by the single largest sample, and by QP iterations.
  std::vector<TickRef> order;
  for (std::size_t li = 0; li < logs.size(); ++li)
    for (std::size_t k = 0; k < tick_min[li].size(); ++k) order.push_back({li, k});
  auto by_min = order;
  std::sort(by_min.begin(), by_min.end(), [&](const TickRef& a, const TickRef& b) {
    return tick_min[a.log][a.tick] > tick_min[b.log][b.tick];
  });
  TickRef raw_worst{};
  for (const TickRef& t : order)
    if (tick_max[t.log][t.tick] > tick_max[raw_worst.log][raw_worst.tick]) raw_worst = t;
  auto by_iter = order;
  std::stable_sort(by_iter.begin(), by_iter.end(), [&](const TickRef& a, const TickRef& b) {
    return tick_iter[a.log][a.tick] > tick_iter[b.log][b.tick];
  });

  auto tickJson = [&](const TickRef& t, const char* why) {
    const auto& rec = logs[t.log].log.records[t.tick];
    return jobj({{"why", jstr(why)},
                 {"log", jstr(logs[t.log].path)},
                 {"tick", jint(static_cast<long long>(t.tick))},
                 {"t_s", jnum(rec.sensors.stamp)},
                 {"min_us", jnum(static_cast<double>(tick_min[t.log][t.tick]) * 1e-3)},
                 {"max_us", jnum(static_cast<double>(tick_max[t.log][t.tick]) * 1e-3)},
                 {"qp_iterations", jint(tick_iter[t.log][t.tick])},
                 {"wbc", jbool(tick_wbc[t.log][t.tick] != 0)},
                 {"mode_after", jstr(toString(static_cast<Mode>(tick_mode[t.log][t.tick])))}});
  };
  auto tickText = [&](const TickRef& t, const char* why) {
    char b[320];
    std::snprintf(b, sizeof b,
                  "  %-22s %s tick %zu (t %.3f s): min %.2f us, max %.2f us over %lld passes, "
                  "%d QP iterations, mode %s\n",
                  why, logs[t.log].path.c_str(), t.tick,
                  logs[t.log].log.records[t.tick].sensors.stamp,
                  static_cast<double>(tick_min[t.log][t.tick]) * 1e-3,
                  static_cast<double>(tick_max[t.log][t.tick]) * 1e-3, passes,
                  tick_iter[t.log][t.tick], toString(static_cast<Mode>(tick_mode[t.log][t.tick])));
    return std::string(b);
  };
  // Candidates: the kCandMin slowest by min over passes and the kCandIter with the most
  // QP iterations. A preemption can hit the same tick in every pass (a periodic
  // disturbance in phase with the replay), so each candidate is then timed alone
  // (state restored before it, kAloneRepeats times, the minimum kept): the worst tick
  // is the candidate slowest alone.
  constexpr std::size_t kCandMin = 10, kCandIter = 3;
  constexpr int kAloneRepeats = 30;
  struct Cand {
    TickRef ref;
    const char* why;
    std::int64_t alone_min_ns = 0;
  };
  std::vector<Cand> cands;
  auto addCand = [&](const TickRef& t, const char* why) {
    for (const Cand& c : cands)
      if (c.ref.log == t.log && c.ref.tick == t.tick) return;
    cands.push_back({t, why, 0});
  };
  for (std::size_t i = 0; i < std::min(kCandMin, by_min.size()); ++i)
    addCand(by_min[i], "min_over_passes");
  for (std::size_t i = 0; i < std::min(kCandIter, by_iter.size()); ++i)
    addCand(by_iter[i], "qp_iterations");
  std::vector<std::size_t> cand_order(cands.size());
  for (std::size_t i = 0; i < cands.size(); ++i) cand_order[i] = i;
  std::sort(cand_order.begin(), cand_order.end(), [&](std::size_t x, std::size_t y) {
    return cands[x].ref.log != cands[y].ref.log ? cands[x].ref.log < cands[y].ref.log
                                                : cands[x].ref.tick < cands[y].ref.tick;
  });
  {
    std::unique_ptr<Controller> ctrl, snap;
    std::size_t cur_log = SIZE_MAX, next = 0;  // next tick of the current log to replay
    for (std::size_t ci : cand_order) {
      Cand& c = cands[ci];
      const auto& recs = logs[c.ref.log].log.records;
      if (c.ref.log != cur_log) {
        ctrl = freshController(logs[c.ref.log]);
        cur_log = c.ref.log;
        next = 0;
      }
      for (; next < c.ref.tick; ++next) {
        rest(false);
        ctrl->tick(recs[next].sensors, recs[next].command, out);
      }
      if (!snap)
        snap = std::make_unique<Controller>(*ctrl);
      else
        *snap = *ctrl;
      std::int64_t best = INT64_MAX;
      for (int r = 0; r < kAloneRepeats; ++r) {
        *ctrl = *snap;  // same object: its internal pointers stay valid
        rest();
        const std::int64_t t0 = rt::monotonicNs();
        ctrl->tick(recs[next].sensors, recs[next].command, out);
        best = std::min(best, rt::monotonicNs() - t0);
      }
      c.alone_min_ns = best;
      ++next;  // the state is now the one after the candidate tick
    }
  }
  std::vector<std::string> cand;
  TickRef worst{};
  std::int64_t worst_alone = -1;
  for (const Cand& c : cands) {
    std::string j = tickJson(c.ref, c.why);
    j.pop_back();
    cand.push_back(j + ", \"alone_min_us\": " + jnum(static_cast<double>(c.alone_min_ns) * 1e-3) +
                   "}");
    if (c.alone_min_ns > worst_alone) {
      worst_alone = c.alone_min_ns;
      worst = c.ref;
    }
  }

  // ---- text
  char b[512];
  text += "wbc-timing: replay of " + std::to_string(logs.size()) + " log(s), " +
          std::to_string(passes) + " pass(es), " + std::to_string(all.size()) + " ticks timed in " +
          jnum(wall_s) + " s (Scalar " + std::to_string(sizeof(Scalar)) + " bytes)\n";
  text += "conditions:\n" + rts.text;
  text += "logs (replay check against the recorded commands, pass 0):\n";
  std::vector<std::string> jlogs;
  for (std::size_t li = 0; li < logs.size(); ++li) {
    const LoadedLog& l = logs[li];
    const auto n = l.log.records.size();
    const Mode rec_final = static_cast<Mode>(l.log.records.back().mode_after);
    std::snprintf(b, sizeof b,
                  "  %s: %s, %zu ticks (%.1f s), %s; bitwise-identical commands %lld/%zu "
                  "(max |dtau| %.3g N m), final mode %s (recorded %s)\n",
                  l.path.c_str(), l.log.header.robot.c_str(), n,
                  static_cast<double>(n) * l.log.header.dt_s, l.log.header.use_s3 ? "S3" : "S1",
                  static_cast<long long>(n) - mismatches[li], n, max_tau_diff[li],
                  toString(final_mode[li]), toString(rec_final));
    text += b;
    jlogs.push_back(
        jobj({{"path", jstr(l.path)},
              {"robot", jstr(l.log.header.robot)},
              {"description", jstr(l.log.header.description)},
              {"params", jstr(l.params_path)},
              {"stack", jstr(l.log.header.use_s3 ? "S3" : "S1")},
              {"ticks", jint(static_cast<long long>(n))},
              {"dt_s", jnum(l.log.header.dt_s)},
              {"replay_identical_ticks", jint(static_cast<long long>(n) - mismatches[li])},
              {"replay_mode_mismatches", jint(mode_mismatch[li])},
              {"replay_max_tau_diff_Nm", jnum(max_tau_diff[li])},
              {"final_mode", jstr(toString(final_mode[li]))},
              {"final_mode_recorded", jstr(toString(rec_final))}}));
  }
  text += "per tick (CLOCK_MONOTONIC around Controller::tick):\n";
  text += fmtSummary("all ticks", s_all);
  text += fmtSummary("whole-body", s_wbc);
  text += fmtSummary("internal", s_int);
  if (have_own) {
    text += "per tick, the tick's own cost and the platform's share (" + std::to_string(passes) +
            " passes): own cost = each tick's minimum over the passes, excess = each sample minus "
            "its tick's own cost (0 for one sample of each tick, by definition):\n";
    text += fmtSummary("own cost", s_own);
    text += fmtSummary("excess", s_excess);
  } else {
    text += "own cost / platform share: needs --passes >= 2\n";
  }
  text += "per stage (the controller's own stage timestamps, whole-body ticks):\n";
  for (int s = 0; s < kStages; ++s) text += fmtSummary(stage_names[s], s_stage[s]);
  std::snprintf(b, sizeof b,
                "QP iterations per whole-body tick: median %lld, p99.9 %lld, max %lld\n",
                static_cast<long long>(s_iter.median_ns), static_cast<long long>(s_iter.p999_ns),
                static_cast<long long>(s_iter.max_ns));
  text += b;
  text += "latency histogram, all ticks (log-scale bars):\n" + textHist(all, s_all);
  text += "worst ticks:\n";
  text += tickText(worst, "slowest alone:");
  std::snprintf(b, sizeof b,
                "  %-22s %.2f us (min of %d runs alone, state restored; %zu candidates: %zu "
                "slowest by min over passes + %zu most QP iterations)\n",
                "", static_cast<double>(worst_alone) * 1e-3, kAloneRepeats, cands.size(), kCandMin,
                kCandIter);
  text += b;
  text += tickText(raw_worst, "largest single sample:");
  if (!by_iter.empty()) text += tickText(by_iter.front(), "most QP iterations:");
  text += "  (replay one alone: wbc-timing --replay-tick " + std::to_string(worst.tick) + " " +
          logs[worst.log].path + ")\n";
  // Targets of issue #7 (dev machine).
  auto target = [&](const char* name, std::int64_t v_ns, double lim_us) {
    const double v = static_cast<double>(v_ns) * 1e-3;
    std::snprintf(b, sizeof b, "  %-8s %8.2f us  target <= %5.0f us  %s", name, v, lim_us,
                  v <= lim_us ? "met" : "MISSED");
    std::string s = b;
    if (v > lim_us) {
      std::snprintf(b, sizeof b, " by %.2f us (%.0f%%)", v - lim_us, 100.0 * (v - lim_us) / lim_us);
      s += b;
    }
    return s + "\n";
  };
  text += "targets (issue #7, all ticks):\n";
  text += target("median", s_all.median_ns, 25) + target("p99.9", s_all.p999_ns, 60) +
          target("max", s_all.max_ns, 150);
  if (have_own) {
    // Not the measure (that is every sample): what the same targets say of the
    // tick's own cost, to tell a slow tick from a slow platform.
    text +=
        "  the same targets on the ticks' own cost (min over passes; not the issue's measure):\n";
    text += target("median", s_own.median_ns, 25) + target("p99.9", s_own.p999_ns, 60) +
            target("max", s_own.max_ns, 150);
  }

  // ---- json
  JFields stages_j;
  for (int s = 0; s < kStages; ++s) stages_j.emplace_back(stage_names[s], jsummary(s_stage[s]));
  json = jobj(
      {{"tool", jstr("wbc-timing")},
       {"mode", jstr("replay")},
       {"scalar_bytes", jint(static_cast<long long>(sizeof(Scalar)))},
       {"conditions", rts.json},
       {"logs", jarr(jlogs)},
       {"passes", jint(passes)},
       {"ticks_timed", jint(static_cast<long long>(all.size()))},
       {"wall_s", jnum(wall_s)},
       {"tick", jsummary(s_all)},
       {"tick_wbc", jsummary(s_wbc)},
       {"tick_internal", jsummary(s_int)},
       {"tick_own_cost", have_own ? jsummary(s_own) : std::string("null")},
       {"tick_excess", have_own ? jsummary(s_excess) : std::string("null")},
       {"stages", jobj(stages_j)},
       {"qp_iterations", jobj({{"median", jint(s_iter.median_ns)},
                               {"p999", jint(s_iter.p999_ns)},
                               {"max", jint(s_iter.max_ns)}})},
       {"worst",
        [&] {
          std::string j = tickJson(worst, "slowest_alone");
          j.pop_back();
          return j + ", \"alone_min_us\": " + jnum(static_cast<double>(worst_alone) * 1e-3) + "}";
        }()},
       {"worst_raw", tickJson(raw_worst, "largest_single_sample")},
       {"candidates", jarr(cand)},
       {"targets", jobj({{"median_us", jnum(25)},
                         {"p999_us", jnum(60)},
                         {"max_us", jnum(150)},
                         {"median_met", jbool(s_all.median_ns <= 25000)},
                         {"p999_met", jbool(s_all.p999_ns <= 60000)},
                         {"max_met", jbool(s_all.max_ns <= 150000)}})}});

  // ---- worst-tick dump: the log prefix up to and including the worst tick
  std::string dump = o.dump_worst;
  if (dump.empty() && !o.out_dir.empty()) dump = o.out_dir + "/worst_tick.wbclog";
  if (!dump.empty() && !cands.empty()) {
    app::SensorLog d;
    d.header = logs[worst.log].log.header;
    char desc[220];
    std::snprintf(desc, sizeof desc, "wbc-timing worst tick %zu of %s", worst.tick,
                  logs[worst.log].path.c_str());
    d.header.description = desc;
    d.records.assign(
        logs[worst.log].log.records.begin(),
        logs[worst.log].log.records.begin() + static_cast<std::ptrdiff_t>(worst.tick + 1));
    std::string err;
    if (!app::writeSensorLog(dump, d, err)) {
      text += "wbc-timing: error: " + err + "\n";
      return 3;
    }
    text +=
        "  worst tick dumped: " + dump + " (replay: wbc-timing --replay-tick last " + dump + ")\n";
  }
  return 0;
}

// ---------------------------------------------------------------- --replay-tick

int runReplayTick(const Options& o, LoadedLog& l, const RtState& rts, std::string& text,
                  std::string& json, std::vector<std::int64_t>& hist_ns) {
  const auto& recs = l.log.records;
  const long long k = o.replay_tick == -1 ? static_cast<long long>(recs.size()) - 1 : o.replay_tick;
  if (k < 0 || k >= static_cast<long long>(recs.size())) {
    text += "wbc-timing: error: --replay-tick " + std::to_string(k) + ": '" + l.path + "' has " +
            std::to_string(recs.size()) + " ticks (0.." + std::to_string(recs.size() - 1) + ")\n";
    return 2;
  }
  auto ctrl = freshController(l);
  if (!ctrl) {
    text += "wbc-timing: error: Controller::configure rejected the model/params\n";
    return 3;
  }
  hal::ActuatorCommand out;
  for (long long i = 0; i < k; ++i) {
    const auto& r = recs[static_cast<std::size_t>(i)];
    ctrl->tick(r.sensors, r.command, out);
  }
  // The state before tick k. Restoring by assignment into the same object keeps the
  // controller's internal pointers (to its own params and model buffers) valid.
  const auto snapshot = std::make_unique<Controller>(*ctrl);
  const auto& r = recs[static_cast<std::size_t>(k)];
  const long long repeats = o.callgrind ? 1 : std::max<long long>(1, o.repeat);
  std::vector<std::int64_t> ns;
  ns.reserve(static_cast<std::size_t>(repeats));
  long long identical = 0;
  double max_diff = 0;
  for (long long i = 0; i < repeats; ++i) {
    *ctrl = *snapshot;
    const std::int64_t t0 = rt::monotonicNs();
    if (o.callgrind) timing::callgrindBegin();
    ctrl->tick(r.sensors, r.command, out);
    if (o.callgrind) timing::callgrindEnd();
    ns.push_back(rt::monotonicNs() - t0);
    if (sameAsRecorded(out, r.actuation, max_diff)) ++identical;
  }
  hist_ns = ns;
  const Summary s = summarize(ns);
  const ControllerTelemetry& tel = ctrl->telemetry();
  text += "wbc-timing: tick " + std::to_string(k) + " of " + l.path + " (t " +
          jnum(r.sensors.stamp) + " s) alone, state restored before each of " +
          std::to_string(repeats) + " repetition(s)\n";
  text += "conditions:\n" + rts.text;
  text += fmtSummary("tick", s);
  char b[300];
  std::snprintf(b, sizeof b,
                "  mode after %s, whole-body path %s, QP iterations %d; output bitwise equal to "
                "the recording in %lld/%lld repetitions\n",
                toString(ctrl->mode()), tel.times.wbc ? "yes" : "no", qpIterations(tel), identical,
                repeats);
  text += b;
  if (o.callgrind)
    text += WBC_HAVE_CALLGRIND
                ? "  callgrind: collection toggled on around this one tick only\n"
                : "  callgrind: NOT available (built without valgrind/callgrind.h)\n";
  json = jobj({{"tool", jstr("wbc-timing")},
               {"mode", jstr("replay_tick")},
               {"log", jstr(l.path)},
               {"tick_index", jint(k)},
               {"t_s", jnum(r.sensors.stamp)},
               {"repeats", jint(repeats)},
               {"conditions", rts.json},
               {"tick", jsummary(s)},
               {"qp_iterations", jint(qpIterations(tel))},
               {"wbc", jbool(tel.times.wbc)},
               {"mode_after", jstr(toString(ctrl->mode()))},
               {"identical_to_recording", jint(identical)},
               {"callgrind", jbool(o.callgrind && WBC_HAVE_CALLGRIND)}});
  return 0;
}

// ---------------------------------------------------------------- --cyclic

int runCyclic(const Options& o, const RtState& rts, std::string& text, std::string& json,
              std::vector<std::int64_t>& hist_ns) {
  rt::PeriodicClock clk;
  rt::RtResult r;
  if (!clk.start(o.period_us * 1000, &r)) {
    text += std::string("wbc-timing: error: ") + r.reason + "\n";
    return 2;
  }
  const long long n =
      std::max<long long>(1, std::llround(o.cyclic_s * 1e6 / static_cast<double>(o.period_us)));
  std::vector<std::int64_t> lat;
  lat.reserve(static_cast<std::size_t>(n));
  long long errors = 0;
  for (long long i = 0; i < n; ++i) {
    const rt::PeriodicClock::Wake w = clk.wait();
    if (w.err != 0)
      ++errors;
    else
      lat.push_back(w.latency_ns);
  }
  hist_ns = lat;
  const Summary s = summarize(lat);
  char b[300];
  std::snprintf(b, sizeof b,
                "wbc-timing: cyclic wake-up latency, clock_nanosleep(CLOCK_MONOTONIC, "
                "TIMER_ABSTIME), period %lld us, %lld wake-ups (%.2f s)\n",
                o.period_us, n, static_cast<double>(n * o.period_us) * 1e-6);
  text += b;
  text += "conditions:\n" + rts.text;
  text += fmtSummary("wake-up", s);
  std::snprintf(b, sizeof b,
                "  missed deadlines (skipped after an overrun): %llu; sleep errors %lld\n",
                static_cast<unsigned long long>(clk.missedTotal()), errors);
  text += b;
  text += "latency histogram (log-scale bars):\n" + textHist(lat, s);
  json = jobj({{"tool", jstr("wbc-timing")},
               {"mode", jstr("cyclic")},
               {"period_us", jint(o.period_us)},
               {"wakeups", jint(n)},
               {"conditions", rts.json},
               {"latency", jsummary(s)},
               {"missed_deadlines", jint(static_cast<long long>(clk.missedTotal()))},
               {"sleep_errors", jint(errors)}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    auto num = [&](long long& out, long long lo, long long hi) {
      std::string v;
      if (!val(v) || !parseLong(v.c_str(), out) || out < lo || out > hi) {
        bad(a + " needs an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return false;
      }
      return true;
    };
    long long x = 0;
    std::string v;
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--params") {
      if (!val(o.params)) return bad("--params needs a file");
    } else if (a == "--allow-params-mismatch") {
      o.allow_params_mismatch = true;
    } else if (a == "--robot") {
      if (!val(o.robot)) return bad("--robot needs a name");
    } else if (a == "--min-ticks") {
      if (!num(o.min_ticks, 1, 1000000000)) return 2;
    } else if (a == "--passes") {
      if (!num(o.passes, 1, 100000)) return 2;
    } else if (a == "--repeat") {
      if (!num(o.repeat, 1, 100000000)) return 2;
    } else if (a == "--replay-tick") {
      if (!val(v)) return bad("--replay-tick needs a tick index or 'last'");
      if (v == "last")
        o.replay_tick = -1;
      else if (!parseLong(v.c_str(), o.replay_tick) || o.replay_tick < 0)
        return bad("--replay-tick needs a tick index >= 0 or 'last', got '" + v + "'");
    } else if (a == "--callgrind") {
      o.callgrind = true;
    } else if (a == "--cyclic") {
      if (!val(v)) return bad("--cyclic needs a duration [s]");
      char* end = nullptr;
      o.cyclic_s = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(o.cyclic_s > 0) || o.cyclic_s > 86400)
        return bad("--cyclic needs a duration in (0, 86400] s, got '" + v + "'");
    } else if (a == "--burst-ms") {
      if (!num(o.burst_ms, 0, 1000)) return 2;
    } else if (a == "--pace-us") {
      if (!num(o.pace_us, 10, 1000000)) return 2;
    } else if (a == "--period-us") {
      if (!num(o.period_us, 10, 1000000)) return 2;
    } else if (a == "--fifo") {
      if (!num(x, 1, 99)) return 2;
      o.fifo = static_cast<int>(x);
    } else if (a == "--cpu") {
      if (!num(x, 0, 1023)) return 2;
      o.cpu = static_cast<int>(x);
    } else if (a == "--mlock") {
      o.mlock = true;
    } else if (a == "--load") {
      if (!num(x, 0, 256)) return 2;
      o.load = static_cast<int>(x);
    } else if (a == "--json") {
      if (!val(o.json)) return bad("--json needs a file or '-'");
    } else if (a == "--out") {
      if (!val(o.out_dir)) return bad("--out needs a directory");
    } else if (a == "--png") {
      if (!val(o.png)) return bad("--png needs a file");
    } else if (a == "--dump-worst") {
      if (!val(o.dump_worst)) return bad("--dump-worst needs a file");
    } else if (a == "--sizes") {
      o.sizes = true;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      return bad("unknown option '" + a + "' (see --help)");
    } else {
      o.logs.push_back(a);
    }
  }
  const bool cyclic = o.cyclic_s > 0, one_tick = o.replay_tick != -2;
  if (cyclic && (one_tick || !o.logs.empty()))
    return bad("--cyclic takes no logs and excludes --replay-tick");
  if (one_tick && o.logs.size() != 1) return bad("--replay-tick needs exactly one log");
  if (o.callgrind && !one_tick) return bad("--callgrind needs --replay-tick");
  if (!cyclic && o.logs.empty() && !o.sizes) return bad("no sensor log given (see --help)");
  if (!o.out_dir.empty()) {
    if (o.json.empty()) o.json = o.out_dir + "/report.json";
    if (o.png.empty()) o.png = o.out_dir + "/histogram.png";
  }

  std::string sizes_json = "null";
  const std::string sizes_text = o.sizes ? sizesReport(sizes_json) : "";
  if (!cyclic && o.logs.empty()) {  // --sizes alone
    std::fputs(sizes_text.c_str(), stdout);
    if (!o.json.empty()) {
      const std::string j = jobj({{"tool", jstr("wbc-timing")}, {"sizes", sizes_json}}) + "\n";
      std::string err;
      if (o.json == "-")
        std::fputs(j.c_str(), stdout);
      else if (!writeFile(o.json, j, err))
        return bad(err);
    }
    return 0;
  }

  // Load and validate every input before touching the scheduler.
  std::vector<LoadedLog> logs(o.logs.size());
  for (std::size_t i = 0; i < o.logs.size(); ++i) {
    std::string err;
    if (!loadLog(o.logs[i], o, logs[i], err)) return bad(err);
  }
  if (!o.out_dir.empty()) {
    const std::string cmd = "mkdir -p '" + o.out_dir + "'";
    if (std::system(cmd.c_str()) != 0)
      return bad("cannot create --out directory '" + o.out_dir + "'");
  }

  LoadGenerator load;
  const RtState rts = setUpRealTime(o, load);
  std::string text, json;
  std::vector<std::int64_t> hist_ns;
  int rc = 0;
  const double steal0 = stealMs();
  if (cyclic)
    rc = runCyclic(o, rts, text, json, hist_ns);
  else if (one_tick)
    rc = runReplayTick(o, logs[0], rts, text, json, hist_ns);
  else
    rc = runReplay(o, logs, rts, text, json, hist_ns);
  const double steal1 = stealMs();
  load.stop();
  if (rc != 0) {
    std::fputs(text.c_str(), stderr);
    return rc;
  }
  std::string png_status;
  text += writeHistogramFiles(
      hist_ns, o.png,
      cyclic ? "wbc-timing: cyclic wake-up latency" : "wbc-timing: Controller::tick latency",
      png_status);
  if (o.png.empty()) text += "  histogram PNG: not requested (--png FILE or --out DIR)\n";
  // A hypervisor that does not account steal time leaves the counter at 0 since boot.
  const double steal = steal0 >= 0 && steal1 > 0 ? steal1 - steal0 : -1;
  if (steal < 0) {
    text +=
        "  hypervisor steal time: not reported by this machine (/proc/stat steal = 0 since "
        "boot): a VM's descheduling cannot be told apart from the tick's own time\n";
  } else {
    char b[200];
    std::snprintf(b, sizeof b,
                  "  hypervisor steal time during the run: %.0f ms summed over the CPUs "
                  "(/proc/stat, 1/USER_HZ resolution)\n",
                  steal);
    text += b;
  }
  text += sizes_text;
  // Close the JSON object with the histogram status and the sizes.
  json.pop_back();
  json += ", \"steal_ms\": " + jnum(steal) + ", \"png\": " + jstr(o.png) +
          ", \"png_status\": " + jstr(png_status) + ", \"sizes\": " + sizes_json + "}\n";
  std::FILE* text_out = o.json == "-" ? stderr : stdout;
  std::fputs(text.c_str(), text_out);
  std::string err;
  if (!o.out_dir.empty() && !writeFile(o.out_dir + "/report.txt", text, err)) {
    std::fprintf(stderr, "wbc-timing: error: %s\n", err.c_str());
    return 3;
  }
  if (o.json == "-") {
    std::fputs(json.c_str(), stdout);
  } else if (!o.json.empty() && !writeFile(o.json, json, err)) {
    std::fprintf(stderr, "wbc-timing: error: %s\n", err.c_str());
    return 3;
  }
  return 0;
}
