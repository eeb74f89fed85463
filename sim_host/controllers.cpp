// sim_host — --controller name -> SimController factory. Extend the table below.
#include <cstring>

#include "sim_controller.hpp"

namespace wbc::sim {

namespace {

/// Motors off (kDisabled) or joint damping (kDamping): the robot collapses.
class PassiveSimController final : public SimController {
 public:
  explicit PassiveSimController(hal::JointMode mode) : mode_(mode) {}
  bool reset(const ControllerContext&, const hal::SensorData&, std::string&) override {
    return true;
  }
  void tick(const hal::SensorData& s, const OperatorCommand&, hal::ActuatorCommand& out) override {
    out.setAll(mode_);
    out.stamp = s.stamp;
  }

 private:
  hal::JointMode mode_;
};

struct Entry {
  const char* name;
  const char* help;
  std::unique_ptr<SimController> (*make)();
};

const Entry kControllers[] = {
    {"stand", "joint PD to the nominal posture + four-feet weight compensation (firmware/stand)",
     [] { return makeStandSimController(); }},
    {"none", "motors disabled (zero torque): the robot falls",
     [] { return makePassiveSimController(hal::JointMode::kDisabled); }},
    {"damp", "joint damping (the safe state): the robot sinks",
     [] { return makePassiveSimController(hal::JointMode::kDamping); }},
    {"wbc", "the whole-body locomotion controller, stack S1 or S3 (firmware/controller)",
     [] { return makeWbcSimController(); }},
};

}  // namespace

std::unique_ptr<SimController> makePassiveSimController(hal::JointMode mode) {
  return std::make_unique<PassiveSimController>(mode);
}

std::unique_ptr<SimController> makeController(const std::string& name, std::string& error) {
  for (const Entry& e : kControllers) {
    if (name == e.name) return e.make();
  }
  error = "unknown controller '" + name + "' (known: " + controllerNames() + ")";
  return nullptr;
}

std::string controllerNames() {
  std::string s;
  for (const Entry& e : kControllers) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

}  // namespace wbc::sim
