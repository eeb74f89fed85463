// robots/ — name -> generated model registry (no heap; a fixed table).
#pragma once

#include "model/robot_model.hpp"

namespace wbc {

/// The generated model of robot `name` ("hyq", "anymal"; "pub_hyq", "pub_anymal_b" when
/// built with WBC_PUBLISHED_MODELS), or nullptr if unknown.
const RobotModel* findRobotModel(const char* name);

/// Names of all robots compiled in, nullptr-terminated.
const char* const* robotNames();

}  // namespace wbc
