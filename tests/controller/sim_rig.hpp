// tests/controller — a hand-driven closed loop: MuJoCo World + SimHal + the
// firmware wbc::Controller, without runSim, so a test can wrap exactly the
// Controller::tick call (allocation counter, command comparison, timing).
//
// It reproduces what runSim + the `wbc` SimController do (sim_host/runner.cpp,
// sim_host/wbc_sim_controller.cpp): spawn in the stand-in controller's nominal
// posture, the robot's robots/<name>/params.yaml, the operator command of the
// scenario with stamp = sensor stamp, and a StandUp request on the first tick.
// The controller sees only hal::SensorData; ground truth is read for checks only.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "app/params_yaml.hpp"
#include "controller/controller.hpp"
#include "registry.hpp"
#include "scenario.hpp"
#include "sim_hal.hpp"
#include "stand/stand_controller.hpp"
#include "world.hpp"

namespace wbc::test {

/// The robot's params.yaml path in the source tree.
inline std::string robotParamsPath(const std::string& robot) {
  return std::string(WBC_SOURCE_DIR) + "/robots/" + robot + "/params.yaml";
}

/// World config spawning `robot` in its nominal posture (as runSim's spawn_nominal).
inline bool nominalWorldConfig(const std::string& robot, sim::WorldConfig& cfg,
                               std::string& error) {
  const RobotModel* model = findRobotModel(robot.c_str());
  if (model == nullptr || model->constants == nullptr) {
    error = "no generated model for " + robot;
    return false;
  }
  cfg.robot = robot;
  ControllerParams params;
  const app::ParamsLoadResult r = app::loadParams(robotParamsPath(robot), params);
  if (!r.ok) {
    error = r.error;
    return false;
  }
  for (int i = 0; i < sim::kSimJoints; ++i)
    cfg.q_init[static_cast<std::size_t>(i)] = params.q_nominal[i];
  cfg.has_q_init = true;
  return true;
}

/// One world + HAL + controller, stepped tick by tick.
class SimRig {
 public:
  /// Builds everything; false + `error` on failure. `cfg.robot` names the robot; `tweak`, if
  /// given, changes the loaded params.yaml values before the controller is configured.
  bool init(const sim::WorldConfig& cfg, std::string& error,
            const std::function<void(ControllerParams&)>& tweak = {}) {
    model_ = findRobotModel(cfg.robot.c_str());
    if (model_ == nullptr) {
      error = "unknown robot " + cfg.robot;
      return false;
    }
    const app::ParamsLoadResult r = app::loadParams(robotParamsPath(cfg.robot), params_);
    if (!r.ok) {
      error = r.error;
      return false;
    }
    if (tweak) tweak(params_);
    world_ = sim::World::create(cfg, error);
    if (!world_) return false;
    hal_ = std::make_unique<sim::SimHal>(*world_, sim::SimHalConfig{});
    if (hal_->configure() != hal::HalResult::kOk || hal_->activate() != hal::HalResult::kOk) {
      error = "SimHal configure/activate failed";
      return false;
    }
    ctrl_ = std::make_unique<Controller>();
    if (!ctrl_->configure(*model_, params_, Scalar(0.001))) {
      error = "Controller::configure rejected the model/params";
      return false;
    }
    return true;
  }

  /// Reads the sensors and builds the operator command of tick k (not the tick itself).
  void prepare(const sim::Scenario& scenario) {
    (void)hal_->read(sensors_);
    command_ = scenario.commandAt(sensors_.stamp);
    command_.stamp = sensors_.stamp;  // a live operator: never stale
    if (!requested_ && command_.mode == ModeRequest::kNone) {
      command_.mode = ModeRequest::kStandUp;
      requested_ = true;
    }
  }
  /// The controller tick alone (what the tests wrap).
  void tick() { ctrl_->tick(sensors_, command_, act_); }
  /// Sends the actuation and steps the physics for one control period.
  void advance() {
    (void)hal_->write(act_);
    hal_->advance();
  }
  /// prepare + tick + advance.
  void step(const sim::Scenario& scenario) {
    prepare(scenario);
    tick();
    advance();
  }

  sim::World& world() { return *world_; }
  sim::SimHal& hal() { return *hal_; }
  Controller& controller() { return *ctrl_; }
  const ControllerParams& params() const { return params_; }
  const RobotModel& model() const { return *model_; }
  const hal::SensorData& sensors() const { return sensors_; }
  /// The sensors prepare() read, for a test that stages a measurement before tick().
  hal::SensorData& mutableSensors() { return sensors_; }
  const OperatorCommand& command() const { return command_; }
  const hal::ActuatorCommand& actuation() const { return act_; }

 private:
  const RobotModel* model_ = nullptr;
  ControllerParams params_{};
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::SimHal> hal_;
  std::unique_ptr<Controller> ctrl_;
  hal::SensorData sensors_{};
  OperatorCommand command_{};
  hal::ActuatorCommand act_{};
  bool requested_ = false;
};

/// Stand until t_trot, then trot at (vx, vy, wz).
inline sim::Scenario trotScenario(double t_trot, double vx, double vy, double wz) {
  sim::Scenario s;
  sim::CommandEvent e0;
  e0.t = 0;
  e0.cmd.gait = Gait::kStand;
  s.events.push_back(e0);
  sim::CommandEvent e1;
  e1.t = t_trot;
  e1.cmd.gait = Gait::kTrot;
  e1.cmd.vx = vx;
  e1.cmd.vy = vy;
  e1.cmd.wz = wz;
  s.events.push_back(e1);
  return s;
}

}  // namespace wbc::test
