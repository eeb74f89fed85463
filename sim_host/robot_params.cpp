// sim_host — robot parameter file lookup and loading (see robot_params.hpp).
#include "robot_params.hpp"

#include "app/params_yaml.hpp"

namespace wbc::sim {

std::string robotParamsFile(const std::string& robot, const std::string& params_file) {
  if (!params_file.empty()) return params_file;
  return std::string(WBC_ROBOTS_DIR) + "/" + robot + "/params.yaml";
}

bool loadRobotParams(const std::string& robot, const std::string& params_file,
                     ControllerParams& out, std::string& error) {
  const app::ParamsLoadResult r = app::loadParams(robotParamsFile(robot, params_file), out);
  if (!r.ok) error = r.error;
  return r.ok;
}

}  // namespace wbc::sim
