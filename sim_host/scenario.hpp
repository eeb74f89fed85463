// sim_host — command schedules for wbc-sim (scenario files and constant commands).
//
// Scenario file syntax (one statement per line, '#' starts a comment):
//   duration 20                  run length [s] (a --duration flag overrides it)
//   terrain slope:10             terrain spec (see terrain.hpp; a --terrain flag overrides it)
//   at T key=value ...           from time T [s] on, set command fields; fields not
//                                named keep their value (step changes: the controller's
//                                command shaper limits and rate-limits them)
//        keys: vx vy [m/s], wz [rad/s], roll pitch yaw [rad], height [m] (0 = nominal),
//              gait=stand|crawl|trot, mode=none|standup|standdown|damp
//   push T fx=.. fy=.. fz=.. dur=..   force [N] in W on the trunk CoM during [T, T + dur) [s]
//   impulse T px=.. py=.. pz=.. dur=.. the same as a momentum [N s] delivered over dur [s]
// Times must be finite, >= 0 and non-decreasing for `at` lines. Every number
// must be finite: NaN/inf is an error naming the file, line and key.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/command.hpp"

namespace wbc::sim {

struct CommandEvent {
  double t = 0;           ///< start time [s]
  OperatorCommand cmd{};  ///< full command from t on (fields carried over from earlier events)
};

struct Push {
  double t = 0;                 ///< start [s]
  double duration = 0.1;        ///< length [s], > 0
  std::array<double, 3> W_f{};  ///< force on the trunk CoM in W [N]
};

struct Scenario {
  std::vector<CommandEvent> events;  ///< sorted by t; the command before the first event is zero
  std::vector<Push> pushes;
  double duration = -1;  ///< [s]; < 0 if not given
  std::string terrain;   ///< "" if not given

  /// The command in force at time t [s] (stamp set to t).
  OperatorCommand commandAt(double t) const;
  /// Total disturbance force in W at time t [s].
  std::array<double, 3> forceAt(double t) const;
};

/// Parses a scenario file. false + message "FILE:LINE: problem" on error.
bool loadScenario(const std::string& path, Scenario& out, std::string& error);
/// Parses scenario text (`name` used in messages).
bool parseScenario(const std::string& text, const std::string& name, Scenario& out,
                   std::string& error);
/// Parses a gait name ("stand", "crawl", "trot").
bool parseGait(const std::string& s, Gait& out);
const char* gaitName(Gait g);

}  // namespace wbc::sim
