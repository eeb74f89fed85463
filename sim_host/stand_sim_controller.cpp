// sim_host — the `stand` SimController: adapter around firmware/stand.
#include <array>
#include <string>

#include "controller/controller.hpp"
#include "robot_params.hpp"
#include "sim_controller.hpp"
#include "stand/stand_controller.hpp"

namespace wbc::sim {

namespace {

class StandSimController final : public SimController {
 public:
  bool reset(const ControllerContext& ctx, const hal::SensorData& first,
             std::string& error) override {
    if (ctx.model == nullptr || ctx.model->constants == nullptr) {
      error = std::string("controller 'stand': no generated model for robot '") + ctx.robot + "'";
      return false;
    }
    ControllerParams params;
    if (!loadRobotParams(ctx.robot, ctx.params_file != nullptr ? ctx.params_file : "", params,
                         error)) {
      error = "controller 'stand': " + error;
      return false;
    }
    if (!ctrl_.configure(*ctx.model, standUpParams(params))) {
      error = "controller 'stand': invalid parameters";
      return false;
    }
    ctrl_.reset(first.q, static_cast<Scalar>(first.stamp));
    return true;
  }

  void tick(const hal::SensorData& s, const OperatorCommand&, hal::ActuatorCommand& out) override {
    in_.t = static_cast<Scalar>(s.stamp);
    in_.q = s.q;
    in_.qd = s.qd;
    in_.W_q_B = s.imu.W_q_B;
    ctrl_.update(in_, res_);
    out.stamp = s.stamp;
    if (!res_.ok) {
      out.setAll(hal::JointMode::kDamping);
      return;
    }
    out.tau_ff = res_.tau_ff;
    out.q_ref = res_.q_ref;
    out.qd_ref = res_.qd_ref;
    out.kp = res_.kp;
    out.kd = res_.kd;
    out.mode.fill(hal::JointMode::kTorque);
  }

  int telemetryCount() const override { return 6; }
  const char* telemetryName(int i) const override {
    static constexpr std::array<const char*, 6> kNames = {
        "stand_progress", "stand_ok", "stand_fz_LF", "stand_fz_RF", "stand_fz_LH", "stand_fz_RH"};
    return kNames[static_cast<std::size_t>(i)];
  }
  double telemetryValue(int i) const override {
    if (i == 0) return res_.progress;
    if (i == 1) return res_.ok ? 1.0 : 0.0;
    return res_.W_f_foot[static_cast<std::size_t>(i - 2)].z();
  }

 private:
  stand::StandController ctrl_;
  stand::StandInput in_;
  stand::StandOutput res_;
};

}  // namespace

std::unique_ptr<SimController> makeStandSimController() {
  return std::make_unique<StandSimController>();
}

}  // namespace wbc::sim
