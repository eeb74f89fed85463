// sim_host/can_emulator — joint-driver emulator: the MuJoCo robot of sim_host behind
// MIT-mode CAN drivers, over the userspace CAN transport (hal/can/userspace_can.hpp).
//
// Host only (MuJoCo, std library). It speaks exactly what the drivers speak
// (hal/can/mit_codec.hpp, driver side: replies quantised and truncated as the
// reference firmware does), so the unchanged wbc-firmware binary walks the simulated
// robot over CAN frames. The IMU is a CAN device on its own bus (hal/can/can_hal_imu.hpp).
//
// Time: the physics is slaved to the firmware's commands. A tick of the emulator is
// complete when every driver on every live bus has received a frame since the last
// physics step (or 4 ms of wall time after the first one, so a lost command cannot stall
// the world); then the drivers' PD + feed-forward law runs on the true joint state (the
// motor's own loop), the world steps one control period, and every driver that was
// addressed replies with its state after the step, as SimHal's read-after-advance does.
// While the firmware sends nothing, simulated time stands still.
//
// Fault injection (each from sim time FaultConfig::start, each counted):
//   drop P           every reply dropped with probability P
//   delay P:N        every reply held back N ticks with probability P
//   silent J         driver of joint J never replies again
//   busoff B         bus B reports bus-off (error frame CAN_ERR_BUSOFF) and goes quiet
//   corrupt P        a reply replaced, with probability P, by a corrupted frame (cycling:
//                    wrong length, wrong driver id, a foreign CAN id, a CRC error frame)
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "app/hardware_yaml.hpp"
#include "hal/can/mit_codec.hpp"
#include "hal/can/userspace_can.hpp"
#include "world.hpp"

namespace wbc::sim::can_emu {

struct FaultConfig {
  double start = 1e9;      ///< sim time the faults start [s]
  double drop = 0;         ///< reply drop probability [-]
  double delay_prob = 0;   ///< reply delay probability [-]
  int delay_ticks = 0;     ///< delay [ticks]
  int silent_joint = -1;   ///< joint whose driver goes silent
  int bus_off = -1;        ///< bus that goes bus-off
  double corrupt = 0;      ///< reply corruption probability [-]
  std::uint64_t seed = 1;  ///< RNG seed
};

struct EmulatorConfig {
  std::string robot = "hyq";
  std::string params_path;  ///< robot parameter file (spawn posture q_nominal)
  app::HardwareConfig hw{};
  std::string socket_dir;    ///< bus b listens on socket_dir/<bus name>.sock
  double duration = 60;      ///< sim time limit [s]
  double stats_start = 6.0;  ///< metrics window [s]
  double stats_end = 1e9;    ///< [s]
  double idle_exit = 3.0;    ///< wall time without frames (after the first) that ends the run [s]
  double partial_timeout =
      0.004;                  ///< wall time after a tick's first frame that forces the step [s]
  double fall_tilt = 0.8;     ///< [rad]
  bool spawn_crouch = false;  ///< spawn crouched (--spawn crouch) instead of nominal
  FaultConfig faults{};
  std::string json_path;  ///< summary ("" = none)
  std::string log_path;   ///< ground-truth CSV every 10 ticks ("" = none)
};

struct EmulatorSummary {
  long ticks = 0, partial_ticks = 0;
  double sim_time = 0, wall_time = 0;
  bool fell = false;
  double fall_time = -1;
  double mean_vx = 0, mean_vy = 0, mean_wz = 0, tilt_max = 0, height_min = 1e9;
  long stats_ticks = 0;
  std::uint64_t frames_in = 0, commands = 0, specials = 0, invalid_in = 0;
  std::uint64_t replies = 0, dropped = 0, delayed = 0, corrupted = 0, silent_skipped = 0;
  std::uint64_t bus_off_injected = 0, imu_frames = 0;
  /// Worst wall time between two consecutive ticks' replies [s]: how long the firmware went
  /// without data, whoever was stalled (the firmware not sending, this process not running,
  /// the sockets). A run whose sensor-age rule fired without an injected fault is judged
  /// against it (tests/can_e2e).
  double max_tick_gap = 0;
  double max_tick_gap_sim_time = 0;  ///< sim time of the tick that ended that gap [s]
  std::string end_reason;
};

/// Runs the emulator until the firmware disconnects, goes idle, or sim time runs out.
/// Returns 0 on a completed run, 2 on bad input, 3 on a runtime error (message on stderr).
int runEmulator(const EmulatorConfig& cfg, EmulatorSummary& out);

bool writeSummaryJson(const std::string& path, const EmulatorConfig& cfg, const EmulatorSummary& s);

}  // namespace wbc::sim::can_emu
