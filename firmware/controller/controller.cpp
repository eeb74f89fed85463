#include "controller/controller.hpp"

#include <chrono>
#include <cmath>

#include "common/rotation.hpp"
#include "gait/rough_terrain.hpp"

namespace wbc {

namespace {

using Clock = std::chrono::steady_clock;
std::int64_t nsSince(Clock::time_point t0) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
}

bool allFinite(const VecJ& v) { return v.allFinite(); }

}  // namespace

const char* toString(Mode m) {
  switch (m) {
    case Mode::kIdle:
      return "idle";
    case Mode::kStandUp:
      return "stand_up";
    case Mode::kActive:
      return "active";
    case Mode::kStandDown:
      return "stand_down";
    case Mode::kDamping:
      return "damping";
  }
  return "unknown";
}

bool Controller::configure(const RobotModel& model, const ControllerParams& params,
                           Scalar control_period) {
  configured_ = false;
  if (model.constants == nullptr || model.kinematics == nullptr || model.dynamics == nullptr)
    return false;
  if (!(control_period > 0) || !(control_period < Scalar(0.1))) return false;
  model_ = &model;
  params_ = params;
  dt_ = control_period;
  shaper_.configure(params_);
  wpg_.configure(model, params_);
  terrain_.configure(params_.terrain);
  // Joint ranges of the qdd bounds (eq. 12 addition: the URDF's, the knees kept off the
  // straight leg, gait/joint_range.hpp) and effort limits of the torque rows (eq. 4/10-12
  // addition): constants. The safety's joint-limit check keeps the URDF's.
  for (int j = 0; j < kNj; ++j) {
    wbc_in_.q_min[j] = wpg_.jointRange().q_min[j];
    wbc_in_.q_max[j] = wpg_.jointRange().q_max[j];
    wbc_in_.tau_max[j] = model.constants->tau_max[j];
  }
  stand::StandParams sp = standUpParams(params_);
  if (!stand_up_.configure(model, sp)) return false;
  // Crouch: hips and knees folded further than nominal (inside the joint limits), so the
  // trunk is lowered before the joints go to damping.
  const RobotConstants& rc = *model.constants;
  for (int i = 0; i < kNFeet; ++i) {
    sp.q_nominal[3 * i + 1] *= Scalar(1.5);
    sp.q_nominal[3 * i + 2] *= Scalar(1.5);
  }
  for (int j = 0; j < kNj; ++j)
    sp.q_nominal[j] = std::fmin(rc.q_max[j], std::fmax(rc.q_min[j], sp.q_nominal[j]));
  sp.ramp_duration = params_.stand_down_time;
  if (!stand_down_.configure(model, sp)) return false;
  configured_ = true;
  reset();
  return true;
}

stand::StandParams standUpParams(const ControllerParams& p) {
  stand::StandParams sp;
  sp.q_nominal = p.q_nominal;
  for (int j = 0; j < kNj; ++j) {
    sp.kp[j] = p.stand_kp[j % 3];
    sp.kd[j] = p.stand_kd[j % 3];
  }
  sp.ramp_duration = p.stand_up_time;
  return sp;
}

void Controller::reset() {
  tel_ = ControllerTelemetry{};
  tel_.mode = Mode::kIdle;
  stack_.reset();
  terrain_.reset();
  measured_acc_.reset();
  qp_health_.reset();
  ramp_t_ = 0;
  x_.setZero();
}

void Controller::setStack(bool use_s3) {
  if (params_.use_s3 != use_s3) {
    params_.use_s3 = use_s3;
    stack_.reset();
  }
}

std::uint32_t Controller::checkSensors(const hal::SensorData& s) const {
  std::uint32_t f = 0;
  if (!allFinite(s.q) || !allFinite(s.qd) || !allFinite(s.tau) ||
      !s.imu.W_q_B.coeffs().allFinite() || !s.imu.B_omega.allFinite() ||
      !s.imu.B_acc.allFinite() ||  // eq. 18's inertial term reads it (contact_accel_window)
      std::abs(s.imu.W_q_B.norm() - 1) > Scalar(0.1))
    f |= fault::kSensorNotFinite;
  bool stale = (s.imu.status &
                (hal::status::kStale | hal::status::kCommError | hal::status::kDriverFault)) != 0 &&
               (s.stamp - s.imu.stamp) > params_.sensor_timeout;
  for (int j = 0; j < kNj; ++j) {
    const bool bad =
        (s.joint_status[j] & (hal::status::kDriverFault | hal::status::kOutOfRange)) != 0;
    const bool old = (s.stamp - s.joint_stamp[j]) > params_.sensor_timeout;
    stale = stale || bad || old;
  }
  if (stale) f |= fault::kSensorStale;
  return f;
}

std::uint32_t Controller::checkState(const hal::SensorData& s) const {
  std::uint32_t f = 0;
  const RobotConstants& rc = *model_->constants;
  for (int j = 0; j < kNj; ++j) {
    if (s.q[j] < rc.q_min[j] - params_.joint_limit_margin ||
        s.q[j] > rc.q_max[j] + params_.joint_limit_margin)
      f |= fault::kJointLimit;
  }
  // tilt = angle between the base z axis and the vertical
  const Scalar cos_tilt = base_.W_R_B(2, 2);
  if (cos_tilt < std::cos(params_.tilt_limit)) f |= fault::kTilt;
  return f;
}

void Controller::damping(hal::ActuatorCommand& out) const { out.setAll(hal::JointMode::kDamping); }

void Controller::standTick(stand::StandController& sc, const hal::SensorData& s,
                           hal::ActuatorCommand& out) {
  stand::StandInput in;
  in.t = ramp_t_;
  in.q = s.q;
  in.qd = s.qd;
  in.W_q_B = s.imu.W_q_B;
  sc.update(in, stand_out_);
  if (!stand_out_.ok) {
    tel_.faults |= fault::kOutputNotFinite;
    damping(out);
    return;
  }
  // The joint PD runs in the driver (hal.hpp torque law); tau_ff carries the weight.
  out.setAll(hal::JointMode::kTorque);
  out.tau_ff = stand_out_.tau_ff;
  out.q_ref = stand_out_.q_ref;
  out.qd_ref = stand_out_.qd_ref;
  out.kp = stand_out_.kp;
  out.kd = stand_out_.kd;
  tel_.q_des = stand_out_.q_ref;
  tel_.tau = stand_out_.tau_ff + stand_out_.kp.cwiseProduct(stand_out_.q_ref - s.q) +
             stand_out_.kd.cwiseProduct(stand_out_.qd_ref - s.qd);
}

void Controller::tick(const hal::SensorData& s, const OperatorCommand& cmd,
                      hal::ActuatorCommand& out) {
  const auto t_start = Clock::now();
  tel_.times = StageTimes{};
  out.stamp = s.stamp;
  if (!configured_) {
    tel_.faults |= fault::kNotConfigured;
    damping(out);
    return;
  }

  // ---- estimation + model (every mode: the safety checks need them) ----
  auto t0 = Clock::now();
  const std::uint32_t sensor_faults = checkSensors(s);
  if (sensor_faults != 0) {
    tel_.faults |= sensor_faults;
    tel_.mode = Mode::kDamping;
    measured_acc_.reset();  // no differencing across the gap of rejected samples
    damping(out);
    tel_.times.total = nsSince(t_start);
    return;
  }
  model_in_.W_q_B = s.imu.W_q_B.normalized();
  model_in_.q = s.q;
  model_in_.W_omega_B = model_in_.W_q_B * s.imu.B_omega;
  model_in_.qd = s.qd;
  const auto t_model = Clock::now();
  model_->dynamics(model_in_, kin_, dyn_);
  tel_.times.model = nsSince(t_model);
  std::array<bool, kNFeet> stance_for_height{true, true, true, true};
  if (tel_.mode == Mode::kActive) stance_for_height = wpg_out_.stance;
  updateBaseState(s.imu.W_q_B, s.imu.B_omega, kin_, stance_for_height, base_);
  updateKinematicVelocity(kin_, s.qd, stance_for_height, base_);
  // eq. 18's threshold along the terrain normal (the estimate of the last tick).
  const Vec3 W_n_contact = params_.terrain.enabled ? terrain_.estimate().W_n : Vec3::UnitZ();
  // Eq. 18's inertial term (params.hpp contact_accel_window; 0 = the paper's, neglected).
  static_assert(MeasuredAcceleration::kMaxWindow == 8, "params_yaml.cpp bounds the window by 8");
  // The IMU point's acceleration, taken for the base origin's (the lever arm to imu_link,
  // 5-9 cm, is neglected); the differencing assumes the fixed control period dt_.
  const Vec3 W_a_B = base_.W_R_B * s.imu.B_acc - Vec3(0, 0, model_->constants->gravity);
  const bool vdot_valid = measured_acc_.update(s.qd, base_.W_omega_B, W_a_B,
                                               params_.contact_accel_window, dt_, vdot_measured_);
  estimateContacts(dyn_, s.tau, W_n_contact, params_.contact_threshold, contacts_,
                   vdot_valid ? &vdot_measured_ : nullptr);
  tel_.times.estimation = nsSince(t0) - tel_.times.model;

  // ---- operator mode requests and the command watchdog ----
  const double age = s.stamp - cmd.stamp;
  const bool cmd_timeout = age > params_.command_timeout;
  if (cmd.mode == ModeRequest::kDamp) tel_.mode = Mode::kDamping;
  if (cmd.mode == ModeRequest::kStandUp &&
      (tel_.mode == Mode::kIdle || tel_.mode == Mode::kDamping) && !cmd_timeout) {
    tel_.faults = 0;  // explicit recovery
    qp_health_.reset();
    stand_up_.reset(s.q, 0);
    ramp_t_ = 0;
    tel_.mode = Mode::kStandUp;
  }
  if ((cmd.mode == ModeRequest::kStandDown ||
       (cmd_timeout && age > 10 * params_.command_timeout)) &&
      (tel_.mode == Mode::kActive || tel_.mode == Mode::kStandUp)) {
    if (cmd_timeout) tel_.faults |= fault::kCommandTimeout;
    stand_down_.reset(s.q, 0);
    ramp_t_ = 0;
    tel_.mode = Mode::kStandDown;
  }

  // ---- the mode machine ----
  switch (tel_.mode) {
    case Mode::kIdle:
    case Mode::kDamping:
      damping(out);
      break;
    case Mode::kStandUp: {
      ramp_t_ += dt_;
      standTick(stand_up_, s, out);
      if (ramp_t_ > params_.stand_up_time + Scalar(0.25)) {
        tel_.mode = Mode::kActive;
        wpg_.reset(s.q);
        wpg_out_ = WpgOutput{};
        wpg_out_.stance = {true, true, true, true};
        shaper_.reset(base_.yaw, base_.height_valid ? base_.height : params_.nominal_height);
        terrain_.reset();  // footholds from the first active tick on (all four feet down)
        stack_.reset();
        qp_health_.reset();
      }
      break;
    }
    case Mode::kActive:
      activeTick(s, cmd, out);
      break;
    case Mode::kStandDown: {
      ramp_t_ += dt_;
      standTick(stand_down_, s, out);
      if (ramp_t_ > params_.stand_down_time) tel_.mode = Mode::kDamping;
      break;
    }
  }

  // ---- safety on the resulting state ----
  if (tel_.mode == Mode::kActive || tel_.mode == Mode::kStandUp) {
    const std::uint32_t f =
        checkState(s) |
        (tel_.faults & (fault::kQpFailure | fault::kOutputNotFinite | fault::kTorqueLimit));
    if (f != 0) {
      tel_.faults |= f;
      tel_.mode = Mode::kDamping;
    }
  }
  if (tel_.mode == Mode::kDamping || tel_.mode == Mode::kIdle) damping(out);

  // ---- telemetry ----
  tel_.rpy = base_.rpy;
  tel_.height = base_.height;
  for (int i = 0; i < kNFeet; ++i) {
    tel_.contact[i] = contacts_.contact[i];
    tel_.normal_force[i] = contacts_.normal_force[i];
    tel_.W_p_foot[i] = kin_.W_p_foot[i];
  }
  tel_.times.total = nsSince(t_start);
}

void Controller::activeTick(const hal::SensorData& s, const OperatorCommand& cmd,
                            hal::ActuatorCommand& out) {
  const RobotConstants& rc = *model_->constants;
  const bool stop = (s.stamp - cmd.stamp) > params_.command_timeout;

  // ---- terrain estimator (§3.3, §4.6): footholds of the leg state machines' stance ----
  tel_.times.wbc = true;
  auto t0 = Clock::now();
  terrain_.update(dt_, kin_.W_p_foot, wpg_out_.stance, base_.yaw);
  const TerrainEstimate& te = terrain_.estimate();
  const bool use_terrain = params_.terrain.enabled;
  tel_.terrain = te;

  // ---- walking pattern generator (§3) ----
  shaper_.update(cmd, dt_, stop);
  const ShapedCommand& sc = shaper_.shaped();
  WpgInput wi;
  wi.dt = dt_;
  wi.H_v_des = sc.H_v;
  wi.H_v_kin = base_.H_v_kin.head<2>();
  wi.yaw_rate_des = sc.wz;
  // Angular velocity of the orientation reference from the roll/pitch/yaw offsets; with the
  // commanded yaw rate it is omega_d of eq. 8 below.
  const Scalar yaw_des = sc.yaw_integrated + sc.yaw_offset;
  const Vec3 W_omega_offset =
      omegaFromRpyRates(sc.pitch, yaw_des, sc.roll_rate, sc.pitch_rate, sc.yaw_offset_rate);
  wi.W_omega_offset_des = W_omega_offset;
  wi.height_des = sc.height;
  wi.gait = sc.gait;
  wi.contact = contacts_.contact;
  wi.W_F_foot = contacts_.W_F_foot;
  if (use_terrain) wi.H_n_terrain = te.H_n;  // swing frame of eq. 27 on the terrain
  wpg_.update(wi, base_, kin_, s.q, wpg_out_);
  tel_.times.gait = nsSince(t0);

  // ---- whole-body QP (§2) ----
  t0 = Clock::now();
  // §4.6: on a slope the trunk reference follows the terrain inclination (in H).
  const Scalar k_t = use_terrain ? params_.terrain.trunk_alignment : Scalar(0);
  const Scalar roll_des = sc.roll + k_t * te.roll;
  // Slope posture (params.hpp slope_pitch_relief): on a steep estimated pitch the trunk
  // follows the slope less, which keeps HyQ's front HFE (uphill) inside its range.
  const Scalar pitch_des =
      sc.pitch + (use_terrain ? slopeTrunkPitch(te.pitch, k_t, params_.slope_pitch_relief,
                                                params_.slope_spread_start)
                              : Scalar(0));
  const Mat3 W_R_des = rotRpy(roll_des, pitch_des, yaw_des);
  wbc_in_.dyn = &dyn_;
  wbc_in_.base = &base_;
  wbc_in_.q = s.q;
  wbc_in_.qd = s.qd;
  wbc_in_.q_des = wpg_out_.q_des;
  wbc_in_.qd_des = wpg_out_.qd_des;
  wbc_in_.W_q_B_des = Quat(W_R_des);
  // omega_d of eq. 8: the rate of the shaped reference (commanded yaw rate plus the
  // rates of the roll/pitch/yaw offsets), so a reference ramp is tracked without lag.
  wbc_in_.W_omega_des = W_omega_offset + Vec3(0, 0, sc.wz);
  wbc_in_.W_omegadot_des.setZero();
  wbc_in_.stance = wpg_out_.stance;
  wbc_in_.load_scale = wpg_out_.load_scale;
  wbc_in_.min_load = wpg_out_.min_load;
  wbc_in_.W_n_terrain = use_terrain ? te.W_n : Vec3::UnitZ();  // friction cones, eq. 10
  wbc_in_.friction_mu = params_.friction_mu;
  buildTasks(wbc_in_, params_, tasks_);
  tel_.times.qp_build = nsSince(t0);

  t0 = Clock::now();
  VecX x = x_;
  if (params_.use_s3)
    stack_.solveS3(tasks_, params_, x, tel_.qp);
  else
    stack_.solveS1(tasks_, params_, x, tel_.qp);
  tel_.times.qp_solve = nsSince(t0);

  // ---- torques from the actuated rows of eq. 3 ----
  t0 = Clock::now();
  // kFailed: hold the last good solution for this tick; max_qp_failures in a row ->
  // damping. kPartial (step budget reached, issue 7): hold it too (the GI iterate's
  // violations are in tel_.qp.viol_*), the next tick continues the solve;
  // max_qp_partial_ticks in a row without an optimal QP -> damping (qp_health.hpp).
  if (qp_health_.update(tel_.qp.status, params_.max_qp_failures, params_.max_qp_partial_ticks))
    tel_.faults |= fault::kQpFailure;
  if (QpHealth::usable(tel_.qp.status)) x_ = x;
  VecJ tau = inverseDynamicsTorques(dyn_, x_);
  if (!tau.allFinite()) {
    tel_.faults |= fault::kOutputNotFinite;
    tau.setZero();
  }
  // Torques beyond the effort limit are clipped (the drivers would clip them anyway);
  // clipping that persists for torque_limit_time means the QP asks for the impossible.
  int saturated = 0;
  for (int j = 0; j < kNj; ++j) {
    if (std::abs(tau[j]) > rc.tau_max[j]) {
      ++saturated;
      tau[j] = std::copysign(rc.tau_max[j], tau[j]);
    }
  }
  saturated_ticks_ = saturated > 0 ? saturated_ticks_ + 1 : 0;
  if (Scalar(saturated_ticks_) * dt_ > params_.torque_limit_time)
    tel_.faults |= fault::kTorqueLimit;
  out.setAll(hal::JointMode::kTorque);
  out.tau_ff = tau;
  tel_.times.torques = nsSince(t0);

  // ---- telemetry ----
  tel_.tau = tau;
  tel_.torque_saturations = saturated;
  tel_.gait = wpg_out_.schedule.gait;
  tel_.phase = wpg_out_.schedule.phase;
  tel_.leg_state = wpg_out_.state;
  tel_.roughness = wpg_out_.roughness;
  tel_.trot_frequency = wpg_out_.trot_frequency;
  tel_.support_offset = wpg_out_.support_offset;
  tel_.trot_hold = wpg_out_.trot_hold;
  tel_.v_scale = wpg_out_.v_scale;
  tel_.speed_boost = wpg_out_.speed_boost;
  tel_.swing_back_force = wpg_out_.swing_back_force;
  tel_.reflexes = wpg_out_.reflexes;
  tel_.swing_height = wpg_out_.swing_height;
  tel_.stance = wpg_out_.stance;
  tel_.q_des = wpg_out_.q_des;
  tel_.rpy_des = Vec3(roll_des, pitch_des, wrapAngle(yaw_des));
  tel_.height_des = sc.height;
  tel_.H_v_cmd = sc.H_v;
  tel_.wz_cmd = sc.wz;
  for (int i = 0; i < kNFeet; ++i) {
    tel_.W_p_foot_des[i] = wpg_out_.W_p_foot_des[i];
    tel_.W_F_qp[i] = x_.template segment<3>(kNv + 3 * i);
  }
  tel_.qdd_qp = x_.template segment<kNj>(6);
  tel_.qdd_at_bound = qddAtBound(tasks_, x_);
  tel_.residuals = taskResiduals(tasks_, x_);
}

}  // namespace wbc
