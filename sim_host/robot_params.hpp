// sim_host — which parameter file a simulated robot uses, loaded once for every part of
// wbc-sim that needs it (the wbc and stand controllers, the nominal-posture spawn).
//
// Host only (std::string, yaml-cpp through firmware/app/params_yaml).
#pragma once

#include <string>

#include "controller/params.hpp"

namespace wbc::sim {

/// `params_file` when non-empty, else robots/<robot>/params.yaml of the source tree.
std::string robotParamsFile(const std::string& robot, const std::string& params_file);

/// Loads and validates robotParamsFile(robot, params_file) into `out`. False with `error`
/// naming the file and the key on failure.
bool loadRobotParams(const std::string& robot, const std::string& params_file,
                     ControllerParams& out, std::string& error);

}  // namespace wbc::sim
