// sim_host — one wbc-sim run: world + SimHal + controller + command schedule,
// lockstep, with ground-truth metrics, the CSV log and the summary.
//
// Data paths (DESIGN.md "What the controller may know"):
//   controller <- SimHal::read (SensorData) + Scenario::commandAt (OperatorCommand)
//   metrics/log <- World::groundTruth (GroundTruth) — never passed to the controller.
#pragma once

#include <iosfwd>
#include <string>

#include "scenario.hpp"
#include "sim_hal.hpp"
#include "world.hpp"

namespace wbc::sim {

struct RunConfig {
  WorldConfig world{};
  SimHalConfig hal{};
  std::string controller = "stand";  ///< --controller
  std::string stack = "S1";          ///< --stack (passed through to the controller)
  std::string params_file;           ///< --params (passed through)
  Scenario scenario{};               ///< command schedule (a constant command is one event)
  std::string scenario_path;         ///< --scenario file ("" = command flags), for the record
  double duration = 10;              ///< [s]
  std::string log_path;         ///< CSV log ("" = none); written to a temp file, renamed at the end
  int log_every = 1;            ///< log every N-th control tick [-]
  std::string json_path;        ///< JSON summary ("" = none)
  std::string sensor_log_path;  ///< --record-sensors: binary log of the controller's inputs
                                ///< (firmware/app/sensor_log.hpp; controller wbc only)
  bool realtime = false;        ///< pace to wall-clock time (else as fast as possible)
  bool progress = true;         ///< progress lines on stderr for long runs
  bool spawn_nominal = true;    ///< spawn in the stand controller's nominal posture
  bool spawn_crouch =
      false;  ///< spawn crouched (HFE, KFE 1.5x nominal, within limits): stand-up test
  double fall_height =
      -1;  ///< base height above terrain counted as a fall [m]; <0: 0.5 x spawn height
  double fall_tilt = 0.8;    ///< trunk tilt counted as a fall [rad]
  double stats_start = 1.0;  ///< metrics window starts here [s] (clamped to duration / 2)
};

/// Summary of a run; key names of the JSON file are the field names (README.md).
struct RunSummary {
  int exit_code = 0;  ///< 0 ok, 1 fall, 2 bad input, 3 runtime error
  std::string error;  ///< message when exit_code >= 2
  double sim_time = 0, wall_time = 0, realtime_factor = 0;
  bool fell = false;
  double fall_time = -1;
  std::string fall_reason;
  double distance = 0, displacement_x = 0, displacement_y = 0;  ///< [m] (W, stats window)
  double mean_vx = 0, mean_vy = 0, mean_wz = 0;                 ///< achieved, in H [m/s, rad/s]
  double cmd_mean_vx = 0, cmd_mean_vy = 0, cmd_mean_wz = 0;
  double vx_rmse = 0, vy_rmse = 0, wz_rmse = 0;  ///< vs command, per tick
  /// Mean over the stats window's ticks of |v - v_cmd|, the planar base velocity in H
  /// against the command (intra-stride oscillation included) [m/s].
  double v_err_mean = 0;
  double roll_rmse = 0, pitch_rmse = 0;  ///< vs command [rad]
  double height_mean = 0, height_std = 0, height_min = 0, height_max = 0,
         height_final = 0;              ///< [m]
  double tilt_max = 0, tilt_final = 0;  ///< [rad] (tilt_max over the stats window)
  double tilt_max_run = 0;              ///< over every tick from t = 0 [rad]
  double stats_start = 0;               ///< [s]
  long ticks = 0;
};

/// Runs a simulation. Messages (errors, progress) go to `err`; the text summary to `out`.
RunSummary runSim(const RunConfig& cfg, std::ostream& out, std::ostream& err);

/// Writes the JSON summary (atomically). false on I/O error.
bool writeJson(const std::string& path, const RunConfig& cfg, const RunSummary& s);

}  // namespace wbc::sim
