#include "registry.hpp"

#include <cstring>

#include "wbc_model_anymal.hpp"
#include "wbc_model_hyq.hpp"

namespace wbc {

namespace {
constexpr const char* kNames[] = {"hyq", "anymal", nullptr};
}

const RobotModel* findRobotModel(const char* name) {
  if (name == nullptr) return nullptr;
  if (std::strcmp(name, "hyq") == 0) return &gen::hyq::robotModel();
  if (std::strcmp(name, "anymal") == 0) return &gen::anymal::robotModel();
  return nullptr;
}

const char* const* robotNames() { return kNames; }

}  // namespace wbc
