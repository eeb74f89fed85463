// sim_host — robot parameter file lookup and loading (see robot_params.hpp).
#include "robot_params.hpp"

#include "app/params_yaml.hpp"

namespace wbc::sim {

std::string robotParamsFile(const std::string& robot, const std::string& params_file) {
  if (!params_file.empty()) return params_file;
  // Published descriptions (issue 8): robots/published/<name>/params.yaml, in the
  // published joint conventions.
  if (robot.rfind("pub_", 0) == 0)
    return std::string(WBC_ROBOTS_DIR) + "/published/" + robot + "/params.yaml";
  return std::string(WBC_ROBOTS_DIR) + "/" + robot + "/params.yaml";
}

bool loadRobotParams(const std::string& robot, const std::string& params_file,
                     ControllerParams& out, std::string& error) {
  const app::ParamsLoadResult r = app::loadParams(robotParamsFile(robot, params_file), out);
  if (!r.ok) error = r.error;
  return r.ok;
}

}  // namespace wbc::sim
