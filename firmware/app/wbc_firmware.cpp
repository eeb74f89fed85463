// firmware/app — wbc-firmware, the deployment binary: the controller (firmware/controller)
// on the CAN Hal (hal/can/can_hal.hpp) at the hardware file's loop rate (1 kHz).
//
// Room: deployment binary. Start-up (argument parsing, YAML, opening buses) may allocate
// and use the standard library; the loop (read -> operator -> tick -> write -> log push ->
// sleep to the next absolute deadline) allocates nothing and makes no system call but the
// CAN sends/receives and clock_nanosleep. Logging is a lock-free SPSC ring (spsc_ring.hpp)
// drained by a logger thread that writes the CSV log.
//
//   wbc-firmware --robot hyq [--params FILE] [--hardware FILE]
//                [--transport socketcan | unix:DIR]  [--duration S] [--log FILE]
//                [--can-log FILE] [--udp-address A] [--udp-port N] [--joystick /dev/input/jsN]
//                [--script "T:ACTION;..."] [--no-rt] [--rt-priority N] [--cpu N]
//
// Operator (firmware/app/operator, wbc_operator): the UDP command socket (bound to
// 127.0.0.1:9870 by default, every packet validated; `wbc-command` sends them) and, with
// --joystick, a Linux joystick. Each tick both are polled; the command of the source
// that was heard from last is used, and a mode request from either is honoured (the
// safest of the two). No valid packet/joystick event for command_timeout stops the
// robot walking (the controller's watchdog on the command's stamp). --script replaces
// both by a timed list of commands (bench use without an operator).
//
// --can-log: every frame sent and received, in candump -L format (can_log.hpp; decode
// with wbc-canlog), written by the logger thread from a second lock-free ring.
// Transport: socketcan opens each bus's `device` of the hardware file; unix:DIR connects
// bus b to DIR/<bus name>.sock (the joint-driver emulator, sim_host/can_emulator).
// Start-up: params + hardware files validated (the bus-load check prints each bus's
// computed load and refuses an overloaded config), buses opened, the CAN Hal's start-up
// read (positions with the drivers in rest mode), then motor mode in damping.
// Real time (firmware/app/rt): mlockall, SCHED_FIFO, CPU pinning; each step that is not
// permitted prints a warning and the loop runs without it.
// SIGINT / SIGTERM (or the end of --duration): stand down -> damping -> the drivers leave
// motor mode -> the log is closed -> exit 0.
// Exit status: 0 clean exit, 2 bad input (arguments, params, hardware), 3 start-up or
// run-time failure (a bus cannot be opened, a driver does not answer).
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/can_log.hpp"
#include "app/hardware_yaml.hpp"
#include "app/params_yaml.hpp"
#include "app/rt/rt.hpp"
#include "app/spsc_ring.hpp"
#include "controller/controller.hpp"
#include "hal/can/can_hal.hpp"
#include "hal/can/socketcan.hpp"
#include "hal/can/userspace_can.hpp"
#include "operator/joystick.hpp"
#include "operator/udp_command.hpp"
#include "registry.hpp"

namespace {

using namespace wbc;
namespace can = wbc::hal::can;

volatile sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

/// One scripted operator event: from time t [s after start], this command.
struct ScriptEvent {
  double t = 0;
  OperatorCommand cmd{};
};

bool parseScript(const std::string& s, std::vector<ScriptEvent>& out, std::string& err) {
  std::stringstream ss(s);
  std::string item;
  OperatorCommand cur;
  while (std::getline(ss, item, ';')) {
    if (item.empty()) continue;
    const auto colon = item.find(':');
    if (colon == std::string::npos) {
      err = "script event '" + item + "' is not T:ACTION";
      return false;
    }
    ScriptEvent e;
    char* end = nullptr;
    e.t = std::strtod(item.c_str(), &end);
    if (end != item.c_str() + colon || !(e.t >= 0)) {
      err = "script event '" + item + "': bad time";
      return false;
    }
    std::string act = item.substr(colon + 1), args;
    const auto comma = act.find(',');
    if (comma != std::string::npos) {
      args = act.substr(comma + 1);
      act = act.substr(0, comma);
    }
    cur.mode = ModeRequest::kNone;
    if (act == "standup")
      cur.mode = ModeRequest::kStandUp;
    else if (act == "standdown")
      cur.mode = ModeRequest::kStandDown;
    else if (act == "damp")
      cur.mode = ModeRequest::kDamp;
    else if (act == "stand") {
      cur.gait = Gait::kStand;
      cur.vx = cur.vy = cur.wz = 0;
    } else if (act == "trot" || act == "crawl") {
      double vx = 0, vy = 0, wz = 0;
      if (std::sscanf(args.c_str(), "%lf,%lf,%lf", &vx, &vy, &wz) != 3) {
        err = "script event '" + item + "': " + act + " wants VX,VY,WZ";
        return false;
      }
      cur.gait = act == "trot" ? Gait::kTrot : Gait::kCrawl;
      cur.vx = Scalar(vx);
      cur.vy = Scalar(vy);
      cur.wz = Scalar(wz);
    } else {
      err = "script event '" + item + "': unknown action '" + act + "'";
      return false;
    }
    e.cmd = cur;
    out.push_back(e);
  }
  return true;
}

/// One log line (plain data, copied through the ring).
struct LogRecord {
  double t = 0;           ///< HAL stamp [s] since start
  std::uint32_t seq = 0;  ///< tick counter
  std::uint8_t mode = 0, gait = 0, hal_read = 0, act_damping = 0, act_torque = 0;
  std::uint32_t faults = 0;
  std::uint16_t status_or = 0, imu_status = 0;
  float max_age = 0;  ///< oldest joint sample [s]
  float imu_age = 0;  ///< [s]
  std::array<float, kNj> q{}, qd{}, tau{}, tau_cmd{};
  std::array<std::uint16_t, kNj> status{};
  std::int64_t latency_ns = 0, tick_ns = 0;
  std::uint32_t missed = 0;
  // CAN Hal fault counters (cumulative)
  std::uint64_t missing = 0, stale_flags = 0, stale_replies = 0, out_of_range = 0, wrong_id = 0,
                wrong_length = 0, bad_flags = 0, unexpected = 0, error_frames = 0, bus_off = 0,
                tx_failures = 0, imu_missing = 0, replies = 0, late_reads = 0;
};

constexpr std::size_t kRingSize = 8192;
using Ring = app::SpscRing<LogRecord, kRingSize>;

void writeHeader(std::FILE* f, const RobotConstants& rc) {
  std::fprintf(f,
               "t,seq,mode,faults,gait,hal_read,act_damping,act_torque,status_or,imu_status,"
               "max_age,imu_age,latency_ns,tick_ns,missed,can_missing,can_stale_flags,"
               "can_stale_replies,can_out_of_range,can_wrong_id,can_wrong_length,can_bad_flags,"
               "can_unexpected,can_error_frames,can_bus_off,can_tx_failures,can_imu_missing,"
               "can_replies,can_late_reads");
  for (const char* pre : {"q_", "qd_", "tau_", "tau_cmd_", "status_"})
    for (int j = 0; j < kNj; ++j)
      std::fprintf(f, ",%s%s", pre, rc.joint_names[static_cast<std::size_t>(j)]);
  std::fprintf(f, "\n");
}

void writeRecord(std::FILE* f, const LogRecord& r) {
  std::fprintf(
      f,
      "%.6f,%u,%u,%u,%u,%u,%u,%u,%u,%u,%.6f,%.6f,%lld,%lld,%u,%llu,%llu,%llu,%llu,%llu,"
      "%llu,%llu,%llu,%llu,%llu,%llu,%llu,%llu,%llu",
      r.t, r.seq, r.mode, r.faults, r.gait, r.hal_read, r.act_damping, r.act_torque, r.status_or,
      r.imu_status, static_cast<double>(r.max_age), static_cast<double>(r.imu_age),
      static_cast<long long>(r.latency_ns), static_cast<long long>(r.tick_ns), r.missed,
      static_cast<unsigned long long>(r.missing), static_cast<unsigned long long>(r.stale_flags),
      static_cast<unsigned long long>(r.stale_replies),
      static_cast<unsigned long long>(r.out_of_range), static_cast<unsigned long long>(r.wrong_id),
      static_cast<unsigned long long>(r.wrong_length), static_cast<unsigned long long>(r.bad_flags),
      static_cast<unsigned long long>(r.unexpected),
      static_cast<unsigned long long>(r.error_frames), static_cast<unsigned long long>(r.bus_off),
      static_cast<unsigned long long>(r.tx_failures),
      static_cast<unsigned long long>(r.imu_missing), static_cast<unsigned long long>(r.replies),
      static_cast<unsigned long long>(r.late_reads));
  for (const auto* a : {&r.q, &r.qd, &r.tau, &r.tau_cmd})
    for (float v : *a) std::fprintf(f, ",%.5g", static_cast<double>(v));
  for (std::uint16_t s : r.status) std::fprintf(f, ",%u", s);
  std::fprintf(f, "\n");
}

int usage(const char* msg) {
  std::fprintf(stderr,
               "wbc-firmware: %s\nusage: wbc-firmware --robot NAME [--params FILE] "
               "[--hardware FILE] [--transport socketcan|unix:DIR] [--duration S] [--log FILE] "
               "[--can-log FILE] [--udp-address A] [--udp-port N] [--joystick DEV] [--script "
               "\"T:ACTION;...\"] "
               "[--no-rt] [--rt-priority N] [--cpu N]\n"
               "  ACTION: standup | standdown | damp | stand | trot,VX,VY,WZ | crawl,VX,VY,WZ\n",
               msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot = "hyq", params_path, hw_path, transport = "socketcan", log_path, can_log_path,
              script, udp_address = "127.0.0.1", joystick_path;
  int udp_port = 9870;
  double duration = 0;
  bool use_rt = true;
  int rt_priority = 80, cpu = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--robot" && (v = val()))
      robot = v;
    else if (a == "--params" && (v = val()))
      params_path = v;
    else if (a == "--hardware" && (v = val()))
      hw_path = v;
    else if (a == "--transport" && (v = val()))
      transport = v;
    else if (a == "--log" && (v = val()))
      log_path = v;
    else if (a == "--script" && (v = val()))
      script = v;
    else if (a == "--can-log" && (v = val()))
      can_log_path = v;
    else if (a == "--udp-address" && (v = val()))
      udp_address = v;
    else if (a == "--joystick" && (v = val()))
      joystick_path = v;
    else if (a == "--udp-port" && (v = val())) {
      udp_port = std::atoi(v);
      if (udp_port < 1 || udp_port > 65535) return usage("--udp-port wants 1..65535");
    } else if (a == "--duration" && (v = val())) {
      char* end = nullptr;
      duration = std::strtod(v, &end);
      if (*end != '\0' || !(duration >= 0)) return usage("--duration wants seconds >= 0");
    } else if (a == "--rt-priority" && (v = val())) {
      rt_priority = std::atoi(v);
      if (rt_priority < 1 || rt_priority > 99) return usage("--rt-priority wants 1..99");
    } else if (a == "--cpu" && (v = val())) {
      cpu = std::atoi(v);
    } else if (a == "--no-rt") {
      use_rt = false;
    } else {
      return usage(("bad or incomplete argument '" + a + "'").c_str());
    }
  }
  const RobotModel* model = findRobotModel(robot.c_str());
  if (model == nullptr) return usage(("unknown robot '" + robot + "'").c_str());
  const std::string robot_dir = std::string(WBC_ROBOTS_DIR) + "/" + robot;
  if (params_path.empty()) params_path = robot_dir + "/params.yaml";
  if (hw_path.empty()) hw_path = robot_dir + "/hardware.yaml";
  std::vector<ScriptEvent> events;
  std::string err;
  if (!script.empty() && !parseScript(script, events, err)) return usage(err.c_str());

  // ---- configuration ----
  ControllerParams params;
  const app::ParamsLoadResult pr = app::loadParams(params_path, params);
  if (!pr.ok) {
    std::fprintf(stderr, "wbc-firmware: %s\n", pr.error.c_str());
    return 2;
  }
  app::HardwareConfig hw;
  const app::HardwareLoadResult hr = app::loadHardware(hw_path, *model->constants, hw);
  if (!hr.ok) {
    std::fprintf(stderr, "wbc-firmware: %s\n", hr.error.c_str());
    return 2;
  }
  std::fprintf(stderr, "wbc-firmware: %s, bus load at %.0f Hz (worst-case stuffing):\n%s",
               robot.c_str(), hw.hal.loop_rate, app::describeBusLoads(hw).c_str());
  const double dt = 1.0 / hw.hal.loop_rate;
  Controller ctrl;
  if (!ctrl.configure(*model, params, Scalar(dt))) {
    std::fprintf(stderr, "wbc-firmware: the controller rejected %s for %s\n", params_path.c_str(),
                 robot.c_str());
    return 2;
  }

  // ---- operator ----
  op::UdpCommandSource udp;
  op::JoystickReader joystick;
  const bool scripted = !script.empty();
  if (!scripted) {
    op::UdpCommandConfig uc;
    uc.address = udp_address.c_str();
    uc.port = static_cast<std::uint16_t>(udp_port);
    uc.timeout_s = params.command_timeout;
    uc.limits.vx_max = static_cast<float>(params.vx_max);
    uc.limits.vy_max = static_cast<float>(params.vy_max);
    uc.limits.wz_max = static_cast<float>(params.wz_max);
    int e = 0;
    const char* why = "";
    if (!udp.open(uc, e, why)) {
      std::fprintf(stderr, "wbc-firmware: UDP command socket %s:%d: %s (errno %d: %s)\n",
                   udp_address.c_str(), udp_port, why, e, std::strerror(e));
      return 3;
    }
    std::fprintf(stderr, "wbc-firmware: operator: UDP commands on %s:%u\n", udp_address.c_str(),
                 udp.port());
    if (!joystick_path.empty()) {
      op::JoystickMapping jm;
      jm.limits = uc.limits;
      if (!joystick.open(joystick_path.c_str(), jm, e))
        std::fprintf(stderr, "wbc-firmware: warning: joystick %s: %s; retrying while running\n",
                     joystick_path.c_str(), std::strerror(e));
      else
        std::fprintf(stderr, "wbc-firmware: operator: joystick %s\n", joystick_path.c_str());
    }
  }

  // ---- buses ----
  const int nb = hw.hal.n_buses;
  std::vector<std::unique_ptr<can::FrameSocketBus>> buses;
  std::vector<std::string> paths(static_cast<std::size_t>(nb));
  can::CanIface* ptrs[can::kMaxBuses] = {};
  for (int b = 0; b < nb; ++b) {
    const std::size_t ub = static_cast<std::size_t>(b);
    can::OpenResult r;
    if (transport == "socketcan") {
      auto s = std::make_unique<can::SocketCan>();
      can::SocketCanConfig sc;
      sc.ifname = hw.device[ub].c_str();
      sc.fd_frames = false;
      r = s->open(sc);
      buses.push_back(std::move(s));
    } else if (transport.rfind("unix:", 0) == 0) {
      auto s = std::make_unique<can::UserspaceCan>();
      paths[ub] = transport.substr(5) + "/" + hw.bus_name[ub] + ".sock";
      can::UserspaceCanConfig uc;
      uc.kind = can::UserspaceCanConfig::Kind::kUnixConnect;
      uc.path = paths[ub].c_str();
      uc.fd_frames = false;
      uc.name = hw.bus_name[ub].c_str();
      r = s->open(uc);
      buses.push_back(std::move(s));
    } else {
      return usage(("unknown transport '" + transport + "'").c_str());
    }
    if (!r.ok()) {
      std::fprintf(stderr, "wbc-firmware: bus %s (%s): cannot open: %s (errno %d: %s)\n",
                   hw.bus_name[ub].c_str(),
                   transport == "socketcan" ? hw.device[ub].c_str() : paths[ub].c_str(), r.reason,
                   r.err, std::strerror(r.err));
      return 3;
    }
    ptrs[b] = buses.back().get();
  }
  // CAN log: each bus behind a LoggingCanIface (push into a ring; the logger thread writes)
  auto can_ring = std::make_unique<app::CanLogRing>();
  std::vector<std::unique_ptr<app::LoggingCanIface>> logged;
  if (!can_log_path.empty()) {
    for (int b = 0; b < nb; ++b) {
      logged.push_back(
          std::make_unique<app::LoggingCanIface>(*ptrs[b], *can_ring, b, &can::monotonicNow));
      ptrs[b] = logged.back().get();
    }
  }
  can::CanHal hal(hw.hal, ptrs, nb);
  if (hal.configure() != hal::HalResult::kOk) {
    std::fprintf(stderr, "wbc-firmware: CAN Hal configuration refused: %s\n",
                 hal.configCheck().what);
    return 2;
  }

  // ---- logger thread ----
  auto ring = std::make_unique<Ring>();
  std::atomic<bool> log_done{false};
  std::FILE* logf = nullptr;
  const std::string log_part = log_path + ".part";
  if (!log_path.empty()) {
    logf = std::fopen(log_part.c_str(), "w");
    if (logf == nullptr) {
      std::fprintf(stderr, "wbc-firmware: cannot write %s: %s\n", log_part.c_str(),
                   std::strerror(errno));
      return 3;
    }
    writeHeader(logf, *model->constants);
  }
  std::FILE* canf = nullptr;
  const std::string can_part = can_log_path + ".part";
  if (!can_log_path.empty()) {
    canf = std::fopen(can_part.c_str(), "w");
    if (canf == nullptr) {
      std::fprintf(stderr, "wbc-firmware: cannot write %s: %s\n", can_part.c_str(),
                   std::strerror(errno));
      if (logf != nullptr) std::fclose(logf);
      std::remove(log_part.c_str());  // nothing half-written
      return 3;
    }
  }
  // realtime - monotonic: candump -L prints wall-clock time
  timespec rts{}, mts{};
  clock_gettime(CLOCK_REALTIME, &rts);
  clock_gettime(CLOCK_MONOTONIC, &mts);
  const double rt_offset =
      (static_cast<double>(rts.tv_sec) - static_cast<double>(mts.tv_sec)) +
      1e-9 * (static_cast<double>(rts.tv_nsec) - static_cast<double>(mts.tv_nsec));
  std::thread logger([&] {
    LogRecord r;
    app::CanLogRecord cr;
    char line[256];
    auto drain = [&]() {
      bool any = false;
      while (ring->pop(r)) {
        any = true;
        if (logf != nullptr) writeRecord(logf, r);
      }
      while (can_ring->pop(cr)) {
        any = true;
        if (canf == nullptr) continue;
        const int len = app::formatCandumpLine(cr, rt_offset, hw.device[cr.bus].c_str(), line,
                                               static_cast<int>(sizeof line));
        std::fwrite(line, 1, static_cast<std::size_t>(len), canf);
      }
      return any;
    };
    for (;;) {
      if (!drain()) {
        if (log_done.load(std::memory_order_acquire)) {
          drain();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
  });

  // ---- real time (after the threads exist: the logger stays SCHED_OTHER) ----
  if (use_rt) {
    const rt::RtResult m = rt::lockMemory();
    if (!m.ok) std::fprintf(stderr, "wbc-firmware: warning: %s; continuing without\n", m.reason);
    rt::prefaultStack(64 * 1024);
    const rt::RtResult f = rt::setFifoPriority(rt_priority);
    if (!f.ok)
      std::fprintf(stderr, "wbc-firmware: warning: %s; continuing with SCHED_OTHER\n", f.reason);
    const int c = cpu >= 0 ? cpu : rt::onlineCpus() - 1;
    const rt::RtResult a = rt::pinToCpu(c);
    if (!a.ok) std::fprintf(stderr, "wbc-firmware: warning: %s; continuing unpinned\n", a.reason);
    int prio = 0;
    const char* pol = rt::currentPolicyName(&prio);
    std::fprintf(stderr, "wbc-firmware: loop thread %s priority %d, cpu %d\n", pol, prio, c);
  } else {
    std::fprintf(stderr, "wbc-firmware: real-time set-up skipped (--no-rt)\n");
  }
  // ---- start-up read and motor mode, right before the loop (the first tick's data is
  // fresh: the controller's sensor_timeout is a few ticks) ----
  const hal::HalResult ar = hal.activate();
  if (ar != hal::HalResult::kOk) {
    const int j = hal.startupFaultJoint();
    std::fprintf(stderr, "wbc-firmware: start-up failed (%s): joint %s %s\n", hal::toString(ar),
                 j >= 0 ? model->constants->joint_names[static_cast<std::size_t>(j)] : "?",
                 ar == hal::HalResult::kTimeout
                     ? "did not answer the start-up read"
                     : "reported an implausible position or its bus is bus-off");
    log_done.store(true, std::memory_order_release);
    logger.join();
    if (logf != nullptr) std::fclose(logf);
    if (canf != nullptr) std::fclose(canf);
    std::remove(log_part.c_str());
    std::remove(can_part.c_str());
    return 3;
  }
  std::fprintf(stderr, "wbc-firmware: start-up read done, drivers in motor mode (damping)\n");
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  // ---- the loop ----
  hal::SensorData s;
  hal::ActuatorCommand act;
  act.setAll(hal::JointMode::kDamping);
  OperatorCommand cmd, udp_cmd, js_cmd;
  rt::PeriodicClock clk;
  clk.start(static_cast<std::int64_t>(std::llround(dt * 1e9)));
  const double t0 = hal.now();
  std::size_t next_event = 0;
  bool stopping = false;
  double stop_t = 0;
  int damping_ticks = 0;
  std::uint32_t seq = 0;
  std::int64_t max_latency = 0;
  const char* stop_reason = "";
  for (;;) {
    const rt::PeriodicClock::Wake w = clk.wait();
    const auto tick_start = std::chrono::steady_clock::now();
    const hal::HalResult rr = hal.read(s);
    const double t = s.stamp - t0;
    OperatorCommand c;
    if (scripted) {
      // the scripted events (stamped now: a live operator)
      while (next_event < events.size() && events[next_event].t <= t)
        cmd = events[next_event++].cmd;
      c = cmd;
      c.stamp = s.stamp;
    } else {
      (void)udp.poll(s.stamp, udp_cmd);
      const ModeRequest udp_mode = udp_cmd.mode;
      ModeRequest js_mode = ModeRequest::kNone;
      if (!joystick_path.empty()) {
        joystick.poll(s.stamp, js_cmd);
        js_mode = js_cmd.mode;
        js_cmd.mode = ModeRequest::kNone;  // an edge: handed out once
      }
      c = (!joystick_path.empty() && js_cmd.stamp > udp_cmd.stamp) ? js_cmd : udp_cmd;
      c.mode = op::modePriority(js_mode) > op::modePriority(udp_mode) ? js_mode : udp_mode;
    }
    if (!stopping && (g_stop != 0 || (duration > 0 && t >= duration))) {
      stopping = true;
      stop_t = t;
      stop_reason = g_stop != 0 ? "signal" : "duration";
    }
    if (stopping) {
      c.gait = Gait::kStand;
      c.vx = c.vy = c.wz = 0;
      c.mode = ModeRequest::kStandDown;
      if (t - stop_t > params.stand_down_time + 1.0) c.mode = ModeRequest::kDamp;
    } else if (scripted && c.mode != ModeRequest::kNone) {
      cmd.mode = ModeRequest::kNone;  // a mode request is an edge, not a level
    }
    ctrl.tick(s, c, act);
    (void)hal.write(act);
    // log
    LogRecord r;
    r.t = t;
    r.seq = seq++;
    r.mode = static_cast<std::uint8_t>(ctrl.mode());
    r.faults = ctrl.faults();
    r.gait = static_cast<std::uint8_t>(ctrl.telemetry().gait);
    r.hal_read = static_cast<std::uint8_t>(rr);
    int nd = 0, nt = 0;
    for (int j = 0; j < kNj; ++j) {
      const std::size_t uj = static_cast<std::size_t>(j);
      nd += act.mode[uj] == hal::JointMode::kDamping;
      nt += act.mode[uj] == hal::JointMode::kTorque;
      r.q[uj] = static_cast<float>(s.q[j]);
      r.qd[uj] = static_cast<float>(s.qd[j]);
      r.tau[uj] = static_cast<float>(s.tau[j]);
      r.tau_cmd[uj] = static_cast<float>(ctrl.telemetry().tau[j]);
      r.status[uj] = s.joint_status[uj];
      r.status_or = static_cast<std::uint16_t>(r.status_or | s.joint_status[uj]);
      r.max_age = std::max(r.max_age, static_cast<float>(s.stamp - s.joint_stamp[uj]));
    }
    r.act_damping = static_cast<std::uint8_t>(nd);
    r.act_torque = static_cast<std::uint8_t>(nt);
    r.imu_status = s.imu.status;
    r.imu_age = static_cast<float>(s.stamp - s.imu.stamp);
    r.latency_ns = w.latency_ns;
    r.missed = w.missed;
    max_latency = std::max(max_latency, w.latency_ns);
    const can::CanHalStats& hs = hal.stats();
    r.missing = hs.missing_replies;
    r.stale_flags = hs.stale_flags;
    r.stale_replies = hs.stale_replies;
    r.late_reads = hs.late_reads;
    r.out_of_range = hs.out_of_range;
    r.wrong_id = hs.wrong_id;
    r.wrong_length = hs.wrong_length;
    r.bad_flags = hs.bad_flags;
    r.unexpected = hs.unexpected_frames;
    r.error_frames = hs.error_frames;
    r.bus_off = hs.bus_off_events;
    r.tx_failures = hs.tx_failures;
    r.imu_missing = hs.imu_missing;
    r.replies = hs.replies;
    r.tick_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::steady_clock::now() - tick_start)
                    .count();
    (void)ring->push(r);
    if (stopping && (ctrl.mode() == Mode::kDamping || ctrl.mode() == Mode::kIdle)) {
      if (++damping_ticks > 100) break;  // 0.1 s of damping commands, then leave
    }
  }
  (void)hal.deactivate();
  log_done.store(true, std::memory_order_release);
  logger.join();
  if (logf != nullptr) {
    const bool ok = std::fclose(logf) == 0;
    if (!ok || std::rename(log_part.c_str(), log_path.c_str()) != 0) {
      std::fprintf(stderr, "wbc-firmware: cannot finish the log %s\n", log_path.c_str());
      return 3;
    }
  }
  if (canf != nullptr) {
    const bool ok = std::fclose(canf) == 0;
    if (!ok || std::rename(can_part.c_str(), can_log_path.c_str()) != 0) {
      std::fprintf(stderr, "wbc-firmware: cannot finish the CAN log %s\n", can_log_path.c_str());
      return 3;
    }
  }
  const can::CanHalStats& hs = hal.stats();
  std::fprintf(
      stderr,
      "wbc-firmware: stopped (%s) after %u ticks, %llu deadlines missed, max wake latency "
      "%.3f ms; CAN: %llu replies, %llu missing, %llu stale flags, %llu stale replies, %llu "
      "late reads, "
      "%llu out of range, %llu wrong id, %llu wrong length, %llu bad flags, %llu "
      "unexpected, %llu error frames, %llu bus-off, %llu tx failures, %llu IMU missing; "
      "log records dropped %llu (CAN log %llu); faults 0x%x; UDP packets %llu valid, %llu "
      "invalid\n",
      stop_reason, seq, static_cast<unsigned long long>(clk.missedTotal()),
      1e-6 * static_cast<double>(max_latency), static_cast<unsigned long long>(hs.replies),
      static_cast<unsigned long long>(hs.missing_replies),
      static_cast<unsigned long long>(hs.stale_flags),
      static_cast<unsigned long long>(hs.stale_replies),
      static_cast<unsigned long long>(hs.late_reads),
      static_cast<unsigned long long>(hs.out_of_range),
      static_cast<unsigned long long>(hs.wrong_id),
      static_cast<unsigned long long>(hs.wrong_length),
      static_cast<unsigned long long>(hs.bad_flags),
      static_cast<unsigned long long>(hs.unexpected_frames),
      static_cast<unsigned long long>(hs.error_frames),
      static_cast<unsigned long long>(hs.bus_off_events),
      static_cast<unsigned long long>(hs.tx_failures),
      static_cast<unsigned long long>(hs.imu_missing),
      static_cast<unsigned long long>(ring->dropped()),
      static_cast<unsigned long long>(can_ring->dropped()), ctrl.faults(),
      static_cast<unsigned long long>(udp.stats().valid),
      static_cast<unsigned long long>(udp.stats().invalid));
  return 0;
}
