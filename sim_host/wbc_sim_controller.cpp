// sim_host — the `wbc` SimController: the whole-body locomotion controller
// (firmware/controller) in the simulator, through the same hal structs it has on
// the robot. The scenario plays the operator: its command is fresh every tick and
// the first tick asks for StandUp (idle -> stand up -> active). With --record-sensors
// every tick's inputs, exactly as handed to Controller::tick (after that rewrite),
// and its answer go to a sensor log (firmware/app/sensor_log.hpp) for wbc-timing.
#include <array>
#include <cmath>
#include <string>

#include "app/sensor_log.hpp"
#include "controller/controller.hpp"
#include "robot_params.hpp"
#include "sim_controller.hpp"

namespace wbc::sim {

namespace {

class WbcSimController final : public SimController {
 public:
  bool reset(const ControllerContext& ctx, const hal::SensorData& /*first*/,
             std::string& error) override {
    if (ctx.model == nullptr || ctx.model->constants == nullptr) {
      error = std::string("controller 'wbc': no generated model for robot '") + ctx.robot + "'";
      return false;
    }
    if (!loadRobotParams(ctx.robot, ctx.params_file != nullptr ? ctx.params_file : "", params_,
                         error)) {
      error = "controller 'wbc': " + error;
      return false;
    }
    const std::string stack = ctx.stack != nullptr ? ctx.stack : "";
    if (stack == "S3") params_.use_s3 = true;
    if (stack == "S1") params_.use_s3 = false;
    if (!ctrl_.configure(*ctx.model, params_, Scalar(ctx.control_period))) {
      error = "controller 'wbc': configuration rejected (model or control period)";
      return false;
    }
    requested_ = false;
    if (ctx.sensor_log != nullptr && ctx.sensor_log[0] != '\0') {
      const std::string file =
          robotParamsFile(ctx.robot, ctx.params_file != nullptr ? ctx.params_file : "");
      app::SensorLogHeader h;
      h.robot = ctx.robot;
      h.params_file = file;
      h.description = ctx.run_description != nullptr ? ctx.run_description : "";
      h.dt_s = ctx.control_period;
      h.use_s3 = params_.use_s3;
      h.recorder_scalar_bytes = static_cast<std::uint8_t>(sizeof(Scalar));
      if (!app::hashFile(file, h.params_hash, error) || !recorder_.open(ctx.sensor_log, h, error)) {
        error = "--record-sensors: " + error;
        return false;
      }
    }
    return true;
  }

  bool finish(std::string& error) override {
    if (!recorder_.isOpen()) return true;
    if (recorder_.commit(error)) return true;
    error = "--record-sensors: " + error;
    return false;
  }

  void tick(const hal::SensorData& s, const OperatorCommand& command,
            hal::ActuatorCommand& out) override {
    OperatorCommand c = command;
    c.stamp = s.stamp;  // the scenario is a live operator: never stale
    if (!requested_ && c.mode == ModeRequest::kNone) {
      c.mode = ModeRequest::kStandUp;
      requested_ = true;
    }
    ctrl_.tick(s, c, out);
    if (recorder_.isOpen()) {
      rec_.sensors = s;
      rec_.command = c;
      rec_.actuation = out;
      rec_.mode_after = static_cast<std::uint8_t>(ctrl_.mode());
      (void)recorder_.append(rec_);  // an I/O error surfaces in finish()
    }
  }

  int telemetryCount() const override { return kCount; }
  const char* telemetryName(int i) const override { return kNames[static_cast<std::size_t>(i)]; }
  double telemetryValue(int i) const override {
    const ControllerTelemetry& t = ctrl_.telemetry();
    const auto leg = [](int k) { return static_cast<std::size_t>(k); };
    if (i < 2) return i == 0 ? double(static_cast<int>(t.mode)) : double(t.faults);
    i -= 2;
    if (i < 2) return i == 0 ? double(static_cast<int>(t.gait)) : double(t.phase);
    i -= 2;
    if (i < 4) return double(static_cast<int>(t.leg_state[leg(i)]));
    i -= 4;
    if (i < 4) return t.contact[leg(i)] ? 1.0 : 0.0;
    i -= 4;
    if (i < 4) return double(t.normal_force[leg(i)]);
    i -= 4;
    if (i < 4) return double(t.W_F_qp[leg(i)].z());
    i -= 4;
    // References exist only while the whole-body controller is active (NaN: a gap in plots).
    const bool active = t.mode == Mode::kActive;
    if (i < 3) return active ? double(t.rpy_des[i]) : NAN;
    i -= 3;
    if (i < 2) return i == 0 ? (active ? double(t.height_des) : NAN) : double(t.height);
    i -= 2;
    if (i < 12) return active ? double(t.W_p_foot_des[leg(i / 3)][i % 3]) : NAN;
    i -= 12;
    if (i < 3)
      return i == 0 ? double(t.H_v_cmd.x()) : (i == 1 ? double(t.H_v_cmd.y()) : double(t.wz_cmd));
    i -= 3;
    switch (i) {
      case 0:
        return double(static_cast<int>(t.qp.status));
      case 1:
        return double(t.qp.iterations[0] + t.qp.iterations[1] + t.qp.iterations[2]);
      case 2:
        return double(t.times.qp_solve) * 1e-3;
      case 3:
        return double(t.times.total) * 1e-3;
      case 4:
        return double(t.torque_saturations);
      case 5:
        return double(t.qp.solve_ns[0]) * 1e-3;
      case 6:
        return double(t.qp.solve_ns[1]) * 1e-3;
      case 7:
        return double(t.qp.solve_ns[2]) * 1e-3;
      case 8:
        return double(t.roughness);
      case 9:
        return double(t.trot_frequency);
      case 10:
        return t.qp.torque_rows_dropped ? 1.0 : 0.0;
      default:
        break;
    }
    i -= 11;
    if (i < 4) return double(t.swing_back_force[leg(i)]);
    i -= 4;
    if (i < 4) return double(t.reflexes[leg(i)]);
    i -= 4;
    switch (i) {
      case 0:  // QP step budget reached: last optimal solution held (issue 7)
        return t.qp.status == WbcStatus::kPartial ? 1.0 : 0.0;
      case 1:  // the GI iterate's violations (not applied)
        return double(t.qp.viol_friction);
      case 2:
        return double(t.qp.viol_torque);
      case 3:
        return double(t.qp.viol_qdd_bound);
      case 4:
        return double(t.qp.viol_force_bound);
      case 5:  // trot's next support line (gait/trot_support.hpp)
        return double(t.support_offset.x());
      case 6:
        return double(t.support_offset.y());
      case 7:
        return t.trot_hold ? 1.0 : 0.0;
      default:
        break;
    }
    i -= 8;
    if (i < 4) return double(t.swing_height[leg(i)]);
    i -= 4;
    if (i == 0) return double(t.v_scale);          // trailing-leg governor
    if (i == 1) return double(t.speed_boost.x());  // speed loop (crawl, trot)
    if (i == 2) return double(t.speed_boost.y());
    i -= 3;
    // The postural reference q_a,d of eq. 9 (CLIK, §3.4), the joint angles the posture task
    // tracks; NaN outside the whole-body mode.
    if (i < 12) return active ? double(t.q_des[i]) : NAN;
    i -= 12;
    // The applied QP solution's joint accelerations, and which sit on their eq. 12 box
    // (-1 / +1; wbc::qddAtBound): a swing that does not follow while the QP gives all it may.
    if (i < 12) return active ? double(t.qdd_qp[i]) : NAN;
    i -= 12;
    if (i < 12) return active ? double(t.qdd_at_bound[leg(i)]) : NAN;
    return 0.0;
  }

 private:
  static constexpr int kCount =
      2 + 2 + 4 + 4 + 4 + 4 + 3 + 2 + 12 + 3 + 8 + 3 + 4 + 4 + 8 + 4 + 3 + 12 + 12 + 12;
  static constexpr std::array<const char*, kCount> kNames = {
      "wbc_mode",          "wbc_faults",        "wbc_gait",
      "wbc_phase",         "leg_state_LF",      "leg_state_RF",
      "leg_state_LH",      "leg_state_RH",      "est_contact_LF",
      "est_contact_RF",    "est_contact_LH",    "est_contact_RH",
      "est_fn_LF",         "est_fn_RF",         "est_fn_LH",
      "est_fn_RH",         "qp_fz_LF",          "qp_fz_RF",
      "qp_fz_LH",          "qp_fz_RH",          "ref_roll",
      "ref_pitch",         "ref_yaw",           "ref_height",
      "est_height",        "ref_LF_x",          "ref_LF_y",
      "ref_LF_z",          "ref_RF_x",          "ref_RF_y",
      "ref_RF_z",          "ref_LH_x",          "ref_LH_y",
      "ref_LH_z",          "ref_RH_x",          "ref_RH_y",
      "ref_RH_z",          "cmd_vx_shaped",     "cmd_vy_shaped",
      "cmd_wz_shaped",     "qp_status",         "qp_iterations",
      "qp_solve_us",       "tick_us",           "tau_saturations",
      "qp_level1_us",      "qp_level2_us",      "qp_level3_us",
      "wpg_roughness",     "wpg_trot_f_sw",     "qp_tau_rows_dropped",
      "swing_fback_LF",    "swing_fback_RF",    "swing_fback_LH",
      "swing_fback_RH",    "reflex_LF",         "reflex_RF",
      "reflex_LH",         "reflex_RH",         "qp_partial",
      "qp_viol_fric_N",    "qp_viol_tau_Nm",    "qp_viol_qdd",
      "qp_viol_force_N",   "wpg_support_dx",    "wpg_support_dy",
      "wpg_trot_hold",     "swing_h_LF",        "swing_h_RF",
      "swing_h_LH",        "swing_h_RH",        "wpg_v_scale",
      "wpg_speed_boost_x", "wpg_speed_boost_y", "ref_q_LF_HAA",
      "ref_q_LF_HFE",      "ref_q_LF_KFE",      "ref_q_RF_HAA",
      "ref_q_RF_HFE",      "ref_q_RF_KFE",      "ref_q_LH_HAA",
      "ref_q_LH_HFE",      "ref_q_LH_KFE",      "ref_q_RH_HAA",
      "ref_q_RH_HFE",      "ref_q_RH_KFE",      "qp_qdd_LF_HAA",
      "qp_qdd_LF_HFE",     "qp_qdd_LF_KFE",     "qp_qdd_RF_HAA",
      "qp_qdd_RF_HFE",     "qp_qdd_RF_KFE",     "qp_qdd_LH_HAA",
      "qp_qdd_LH_HFE",     "qp_qdd_LH_KFE",     "qp_qdd_RH_HAA",
      "qp_qdd_RH_HFE",     "qp_qdd_RH_KFE",     "qp_qdd_lim_LF_HAA",
      "qp_qdd_lim_LF_HFE", "qp_qdd_lim_LF_KFE", "qp_qdd_lim_RF_HAA",
      "qp_qdd_lim_RF_HFE", "qp_qdd_lim_RF_KFE", "qp_qdd_lim_LH_HAA",
      "qp_qdd_lim_LH_HFE", "qp_qdd_lim_LH_KFE", "qp_qdd_lim_RH_HAA",
      "qp_qdd_lim_RH_HFE", "qp_qdd_lim_RH_KFE"};

  ControllerParams params_{};
  Controller ctrl_{};
  bool requested_ = false;
  app::SensorLogWriter recorder_;
  app::SensorLogRecord rec_{};
};

}  // namespace

std::unique_ptr<SimController> makeWbcSimController() {
  return std::make_unique<WbcSimController>();
}

}  // namespace wbc::sim
