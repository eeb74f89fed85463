#include "registry.hpp"

#include <cstring>

#include "wbc_model_anymal.hpp"
#include "wbc_model_hyq.hpp"
#if WBC_PUBLISHED_MODELS
#include "wbc_model_pub_anymal_b.hpp"
#include "wbc_model_pub_hyq.hpp"
#endif

namespace wbc {

namespace {
#if WBC_PUBLISHED_MODELS
constexpr const char* kNames[] = {"hyq", "anymal", "pub_hyq", "pub_anymal_b", nullptr};
#else
constexpr const char* kNames[] = {"hyq", "anymal", nullptr};
#endif
}  // namespace

const RobotModel* findRobotModel(const char* name) {
  if (name == nullptr) return nullptr;
  if (std::strcmp(name, "hyq") == 0) return &gen::hyq::robotModel();
  if (std::strcmp(name, "anymal") == 0) return &gen::anymal::robotModel();
#if WBC_PUBLISHED_MODELS
  // Published descriptions (host build with ../shared/models only; robots/CMakeLists.txt).
  if (std::strcmp(name, "pub_hyq") == 0) return &gen::pub_hyq::robotModel();
  if (std::strcmp(name, "pub_anymal_b") == 0) return &gen::pub_anymal_b::robotModel();
#endif
  return nullptr;
}

const char* const* robotNames() { return kNames; }

}  // namespace wbc
