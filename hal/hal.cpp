// hal/ — lifecycle enforcement and the shared torque law (see hal.hpp).
#include "hal/hal.hpp"

#include <cmath>

namespace wbc::hal {

const char* toString(HalResult r) {
  switch (r) {
    case HalResult::kOk:
      return "ok";
    case HalResult::kWrongState:
      return "wrong_state";
    case HalResult::kInvalidCommand:
      return "invalid_command";
    case HalResult::kConfigError:
      return "config_error";
    case HalResult::kTimeout:
      return "timeout";
    case HalResult::kHardwareFault:
      return "hardware_fault";
    case HalResult::kNotSupported:
      return "not_supported";
  }
  return "unknown";
}

const char* toString(HalState s) {
  switch (s) {
    case HalState::kUnconfigured:
      return "unconfigured";
    case HalState::kInactive:
      return "inactive";
    case HalState::kActive:
      return "active";
    case HalState::kFault:
      return "fault";
  }
  return "unknown";
}

bool SensorData::allOk() const {
  if (imu.status != status::kOk) return false;
  for (std::uint16_t s : joint_status) {
    if (s != status::kOk) return false;
  }
  return true;
}

void ActuatorCommand::setAll(JointMode m) {
  tau_ff.setZero();
  q_ref.setZero();
  qd_ref.setZero();
  kp.setZero();
  kd.setZero();
  mode.fill(m);
}

bool validate(const ActuatorCommand& cmd, int* bad_joint) {
  if (bad_joint != nullptr) *bad_joint = -1;
  for (int i = 0; i < kNj; ++i) {
    const bool finite = std::isfinite(cmd.tau_ff[i]) && std::isfinite(cmd.q_ref[i]) &&
                        std::isfinite(cmd.qd_ref[i]) && std::isfinite(cmd.kp[i]) &&
                        std::isfinite(cmd.kd[i]);
    const bool gains_ok = finite && cmd.kp[i] >= 0 && cmd.kd[i] >= 0;
    const auto m = static_cast<std::uint8_t>(cmd.mode[i]);
    const bool mode_ok = m <= static_cast<std::uint8_t>(JointMode::kTorque);
    if (!gains_ok || !mode_ok) {
      if (bad_joint != nullptr) *bad_joint = i;
      return false;
    }
  }
  return std::isfinite(cmd.stamp);
}

Scalar jointTorque(const ActuatorCommand& cmd, int i, Scalar q, Scalar qd, Scalar kd_damp,
                   Scalar tau_max) {
  Scalar tau = 0;
  switch (cmd.mode[i]) {
    case JointMode::kDisabled:
      tau = 0;
      break;
    case JointMode::kDamping:
      tau = -kd_damp * qd;
      break;
    case JointMode::kTorque:
      tau = cmd.tau_ff[i] + cmd.kp[i] * (cmd.q_ref[i] - q) + cmd.kd[i] * (cmd.qd_ref[i] - qd);
      break;
  }
  if (!std::isfinite(tau)) return 0;
  if (tau > tau_max) return tau_max;
  if (tau < -tau_max) return -tau_max;
  return tau;
}

HalResult Hal::finish(HalResult r) {
  if (r != HalResult::kOk) last_error_ = r;
  if (r == HalResult::kHardwareFault) state_ = HalState::kFault;
  return r;
}

HalResult Hal::configure() {
  if (state_ != HalState::kUnconfigured && state_ != HalState::kInactive) {
    return finish(HalResult::kWrongState);
  }
  const HalResult r = onConfigure();
  if (r == HalResult::kOk) {
    state_ = HalState::kInactive;
    damping_.setAll(JointMode::kDamping);
  }
  return finish(r);
}

HalResult Hal::activate() {
  if (state_ != HalState::kInactive) return finish(HalResult::kWrongState);
  const HalResult r = onActivate();
  if (r == HalResult::kOk) {
    state_ = HalState::kActive;
    seq_ = 0;
  }
  return finish(r);
}

HalResult Hal::read(SensorData& out) {
  if (state_ != HalState::kActive) return finish(HalResult::kWrongState);
  const HalResult r = onRead(out);
  out.seq = seq_++;
  return finish(r);
}

HalResult Hal::write(const ActuatorCommand& cmd) {
  if (state_ == HalState::kFault) {
    (void)onWrite(damping_);  // best effort: keep asking for the safe state
    return finish(HalResult::kWrongState);
  }
  if (state_ != HalState::kActive) return finish(HalResult::kWrongState);
  if (!validate(cmd)) {
    damping_.stamp = std::isfinite(cmd.stamp) ? cmd.stamp : 0.0;
    (void)onWrite(damping_);
    return finish(HalResult::kInvalidCommand);
  }
  return finish(onWrite(cmd));
}

HalResult Hal::deactivate() {
  if (state_ != HalState::kActive && state_ != HalState::kFault) {
    return finish(HalResult::kWrongState);
  }
  const HalResult r = onDeactivate();
  state_ = HalState::kInactive;  // the joints are in damping/disabled whatever the backend said
  if (r != HalResult::kOk) last_error_ = r;
  return r;
}

}  // namespace wbc::hal
