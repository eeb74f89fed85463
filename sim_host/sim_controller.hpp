// sim_host — the controller plug-in point of wbc-sim.
//
// Host only (virtual dispatch is fine here). A SimController wraps a firmware
// controller for the simulator: it sees exactly what the robot's firmware sees
// (hal::SensorData, the OperatorCommand) and produces a hal::ActuatorCommand.
// It never receives ground truth. Named telemetry columns are appended to the
// wbc-sim log (plot_log.py understands the `ref_*` names listed in README.md).
//
// To add a controller: implement SimController in its own file and add one
// row to the table in controllers.cpp (the only file to touch).
#pragma once

#include <memory>
#include <string>

#include "common/command.hpp"
#include "hal/hal.hpp"
#include "model/robot_model.hpp"

namespace wbc::sim {

/// What a controller learns at reset, besides the first sensor reading.
struct ControllerContext {
  const char* robot = "";             ///< robot name ("hyq", "anymal")
  const RobotModel* model = nullptr;  ///< generated model (nullptr if not compiled in)
  double control_period = 0.001;      ///< tick period [s]
  const char* stack = "S1";           ///< --stack (S1|S3), for the whole-body controller
  const char* params_file = "";       ///< --params FILE, or "" for the robot's default
  /// --record-sensors FILE ("" = none): the controller writes every tick's inputs there
  /// (firmware/app/sensor_log.hpp); one that cannot record fails reset() when it is set.
  const char* sensor_log = "";
  const char* run_description = "";  ///< free text for the sensor log header
};

class SimController {
 public:
  virtual ~SimController() = default;
  /// Prepares for a run. `first` is the first HAL reading. false + `error` on failure.
  virtual bool reset(const ControllerContext& ctx, const hal::SensorData& first,
                     std::string& error) = 0;
  /// One control tick: sensors + command in, actuation out.
  virtual void tick(const hal::SensorData& sensors, const OperatorCommand& command,
                    hal::ActuatorCommand& out) = 0;
  /// End of a run (also after a fall): completes what reset() opened (the sensor log).
  virtual bool finish(std::string& /*error*/) { return true; }
  /// Telemetry columns (fixed for a run once reset() has returned).
  virtual int telemetryCount() const { return 0; }
  virtual const char* telemetryName(int /*i*/) const { return ""; }
  virtual double telemetryValue(int /*i*/) const { return 0.0; }
};

/// A controller by --controller name; nullptr + `error` (listing the known names) if unknown.
std::unique_ptr<SimController> makeController(const std::string& name, std::string& error);
/// Known controller names, comma-separated (for --help).
std::string controllerNames();

// Built-in controllers (constructors used by the table in controllers.cpp).
std::unique_ptr<SimController> makeStandSimController();  ///< stand_sim_controller.cpp
std::unique_ptr<SimController> makeWbcSimController();    ///< wbc_sim_controller.cpp
std::unique_ptr<SimController> makePassiveSimController(hal::JointMode mode);  ///< controllers.cpp

}  // namespace wbc::sim
