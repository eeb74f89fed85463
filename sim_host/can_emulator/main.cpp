// sim_host/can_emulator — wbc-can-emulator command line (host only).
//
//   wbc-can-emulator --robot hyq --hardware robots/hyq/hardware.yaml --socket-dir DIR
//                    [--duration S] [--stats START:END] [--json FILE] [--log FILE]
//                    [--fault-start S] [--drop P] [--delay P:TICKS] [--silent JOINT]
//                    [--busoff BUS] [--corrupt P] [--seed N]
// Exit: 0 run completed, 2 bad input, 3 runtime error. JOINT is an index 0..11 or a URDF
// joint name, BUS a bus name of the hardware file.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "app/hardware_yaml.hpp"
#include "app/rt/rt.hpp"
#include "can_emulator.hpp"
#include "registry.hpp"

using namespace wbc;
using namespace wbc::sim::can_emu;

namespace {

int usage(const char* msg) {
  std::cerr << "wbc-can-emulator: " << msg
            << "\nusage: wbc-can-emulator --robot NAME --hardware FILE --socket-dir DIR "
               "[--duration S] [--stats START:END] [--json FILE] [--log FILE] [--fault-start S] "
               "[--drop P] [--delay P:TICKS] [--silent JOINT] [--busoff BUS] [--corrupt P] "
               "[--seed N] [--rt-priority N] [--cpu N] [--spawn nominal|crouch] [--params FILE]\n";
  return 2;
}

bool toDouble(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  EmulatorConfig cfg;
  std::string hw_path, silent, busoff;
  int rt_prio = 0, rt_cpu = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    double x = 0;
    if (a == "--robot" && (v = val()))
      cfg.robot = v;
    else if (a == "--hardware" && (v = val()))
      hw_path = v;
    else if (a == "--socket-dir" && (v = val()))
      cfg.socket_dir = v;
    else if (a == "--json" && (v = val()))
      cfg.json_path = v;
    else if (a == "--log" && (v = val()))
      cfg.log_path = v;
    else if (a == "--duration" && (v = val()) && toDouble(v, x) && x > 0)
      cfg.duration = x;
    else if (a == "--fault-start" && (v = val()) && toDouble(v, x) && x >= 0)
      cfg.faults.start = x;
    else if (a == "--drop" && (v = val()) && toDouble(v, x) && x >= 0 && x <= 1)
      cfg.faults.drop = x;
    else if (a == "--corrupt" && (v = val()) && toDouble(v, x) && x >= 0 && x <= 1)
      cfg.faults.corrupt = x;
    else if (a == "--seed" && (v = val()) && toDouble(v, x) && x >= 0)
      cfg.faults.seed = static_cast<std::uint64_t>(x);
    else if (a == "--silent" && (v = val()))
      silent = v;
    else if (a == "--rt-priority" && (v = val()) && toDouble(v, x) && x >= 1 && x <= 99)
      rt_prio = static_cast<int>(x);
    else if (a == "--cpu" && (v = val()) && toDouble(v, x) && x >= 0)
      rt_cpu = static_cast<int>(x);
    else if (a == "--busoff" && (v = val()))
      busoff = v;
    else if (a == "--stats" && (v = val())) {
      if (std::sscanf(v, "%lf:%lf", &cfg.stats_start, &cfg.stats_end) != 2 ||
          !(cfg.stats_end > cfg.stats_start))
        return usage("--stats wants START:END with END > START [s]");
    } else if (a == "--delay" && (v = val())) {
      if (std::sscanf(v, "%lf:%d", &cfg.faults.delay_prob, &cfg.faults.delay_ticks) != 2 ||
          cfg.faults.delay_prob < 0 || cfg.faults.delay_prob > 1 || cfg.faults.delay_ticks < 1)
        return usage("--delay wants P:TICKS with P in [0, 1], TICKS >= 1");
    } else {
      return usage(("bad or incomplete argument '" + a + "'").c_str());
    }
  }
  if (hw_path.empty() || cfg.socket_dir.empty())
    return usage("--hardware and --socket-dir are required");
  if (cfg.params_path.empty())
    cfg.params_path = std::string(WBC_ROBOTS_DIR) + "/" + cfg.robot + "/params.yaml";
  const RobotModel* model = findRobotModel(cfg.robot.c_str());
  if (model == nullptr) return usage(("unknown robot '" + cfg.robot + "'").c_str());
  const app::HardwareLoadResult hr = app::loadHardware(hw_path, *model->constants, cfg.hw);
  if (!hr.ok) {
    std::cerr << "wbc-can-emulator: " << hr.error << "\n";
    return 2;
  }
  if (!silent.empty()) {
    for (int j = 0; j < kNj; ++j)
      if (silent == model->constants->joint_names[static_cast<std::size_t>(j)] ||
          silent == std::to_string(j))
        cfg.faults.silent_joint = j;
    if (cfg.faults.silent_joint < 0)
      return usage(("--silent: unknown joint '" + silent + "'").c_str());
  }
  if (!busoff.empty()) {
    for (int b = 0; b < cfg.hw.hal.n_buses; ++b)
      if (busoff == cfg.hw.bus_name[static_cast<std::size_t>(b)]) cfg.faults.bus_off = b;
    if (cfg.faults.bus_off < 0) return usage(("--busoff: unknown bus '" + busoff + "'").c_str());
  }
  // Real drivers run their loops in hardware; the emulator stands in for them, so it may
  // ask for SCHED_FIFO (below the firmware's priority) to answer within the tick on a
  // loaded machine. Not permitted: a warning, and it runs as SCHED_OTHER.
  if (rt_prio > 0) {
    const wbc::rt::RtResult f = wbc::rt::setFifoPriority(rt_prio);
    if (!f.ok)
      std::cerr << "wbc-can-emulator: warning: " << f.reason << "; continuing with SCHED_OTHER\n";
  }
  if (rt_cpu >= 0) {
    const wbc::rt::RtResult a = wbc::rt::pinToCpu(rt_cpu);
    if (!a.ok) std::cerr << "wbc-can-emulator: warning: " << a.reason << "; continuing unpinned\n";
  }
  EmulatorSummary s;
  const int rc = runEmulator(cfg, s);
  if (rc != 0) return rc;
  std::fprintf(
      stderr,
      "wbc-can-emulator: %s after %.3f s sim (%ld ticks, %ld partial), %.1f s wall; "
      "mean vx %.4f vy %.4f m/s wz %.4f rad/s over [%.1f, %.1f] s; fell %s; replies %llu, "
      "dropped %llu, delayed %llu, corrupted %llu, silent %llu, bus-off %llu; worst gap between "
      "ticks "
      "%.3f ms (t = %.3f s)\n",
      s.end_reason.c_str(), s.sim_time, s.ticks, s.partial_ticks, s.wall_time, s.mean_vx, s.mean_vy,
      s.mean_wz, cfg.stats_start, std::min(cfg.stats_end, s.sim_time), s.fell ? "yes" : "no",
      static_cast<unsigned long long>(s.replies), static_cast<unsigned long long>(s.dropped),
      static_cast<unsigned long long>(s.delayed), static_cast<unsigned long long>(s.corrupted),
      static_cast<unsigned long long>(s.silent_skipped),
      static_cast<unsigned long long>(s.bus_off_injected), 1e3 * s.max_tick_gap,
      s.max_tick_gap_sim_time);
  if (!cfg.json_path.empty() && !writeSummaryJson(cfg.json_path, cfg, s)) {
    std::cerr << "wbc-can-emulator: cannot write " << cfg.json_path << "\n";
    return 3;
  }
  return 0;
}
