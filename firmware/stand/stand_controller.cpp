// firmware/stand — stand-in controller (see stand_controller.hpp).
#include "stand/stand_controller.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstring>

namespace wbc::stand {

namespace {

bool finite(const VecJ& v) { return v.allFinite(); }

}  // namespace

bool defaultStandParams(const RobotConstants& robot, StandParams& out) {
  // Per leg (HAA, HFE, KFE); left/right and front/hind signs per make_urdfs.py.
  Scalar haa = 0, hfe = 0, kfe = 0;
  if (robot.name != nullptr && std::strcmp(robot.name, "hyq") == 0) {
    haa = Scalar(0.1);  // HyQ-class: +0.1 left, -0.1 right
    hfe = Scalar(0.75);
    kfe = Scalar(-1.5);
  } else if (robot.name != nullptr && std::strcmp(robot.name, "anymal") == 0) {
    haa = Scalar(-0.1);  // ANYmal-class: -0.1 left, +0.1 right
    hfe = Scalar(0.7);
    kfe = Scalar(-1.0);
  } else {
    return false;
  }
  out = StandParams{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Scalar side = (leg == 0 || leg == 2) ? Scalar(1) : Scalar(-1);   // LF, LH left
    const Scalar front = (leg == 0 || leg == 1) ? Scalar(1) : Scalar(-1);  // LF, RF front
    out.q_nominal[jointIndex(leg, 0)] = side * haa;
    out.q_nominal[jointIndex(leg, 1)] = front * hfe;
    out.q_nominal[jointIndex(leg, 2)] = front * kfe;
  }
  // Gains scaled by the effort limit: kp = 2 tau_max / rad, kd = 0.08 tau_max s/rad
  // (HyQ 300 N m/rad, 12 N m s/rad; ANYmal 80, 3.2): stiff enough to hold the
  // posture within a few centiradians, damped enough at 1 kHz driver rate.
  for (int i = 0; i < kNj; ++i) {
    out.kp[i] = 2 * robot.tau_max[static_cast<std::size_t>(i)];
    out.kd[i] = Scalar(0.08) * robot.tau_max[static_cast<std::size_t>(i)];
  }
  return true;
}

bool StandController::configure(const RobotModel& model, const StandParams& params) {
  model_ = nullptr;
  if (model.constants == nullptr || model.dynamics == nullptr) return false;
  if (!finite(params.q_nominal) || !finite(params.kp) || !finite(params.kd)) return false;
  if ((params.kp.array() < 0).any() || (params.kd.array() < 0).any()) return false;
  if (!(params.ramp_duration > 0) || !std::isfinite(params.ramp_duration)) return false;
  if (!(params.tangential_weight >= 1) || !std::isfinite(params.tangential_weight)) return false;
  model_ = &model;
  params_ = params;
  q_start_ = params.q_nominal;
  return true;
}

void StandController::reset(const VecJ& q_start, Scalar t_start) {
  q_start_ = finite(q_start) ? q_start : params_.q_nominal;
  t_start_ = t_start;
}

void StandController::update(const StandInput& in, StandOutput& out) {
  out = StandOutput{};
  if (model_ == nullptr || !finite(in.q) || !finite(in.qd) || !in.W_q_B.coeffs().allFinite() ||
      !std::isfinite(in.t)) {
    return;  // ok = false, all zero: the caller goes to damping
  }
  // Ramp s in [0, 1] (smoothstep: zero rate at both ends).
  const Scalar x =
      std::fmin(std::fmax((in.t - t_start_) / params_.ramp_duration, Scalar(0)), Scalar(1));
  const Scalar s = x * x * (3 - 2 * x);
  const Scalar ds = 6 * x * (1 - x) / params_.ramp_duration;
  out.progress = s;
  out.q_ref = q_start_ + s * (params_.q_nominal - q_start_);
  out.qd_ref = ds * (params_.q_nominal - q_start_);
  out.kp = params_.kp;
  out.kd = params_.kd;

  if (params_.weight_compensation) {
    min_.W_q_B = in.W_q_B.normalized();
    min_.q = in.q;
    min_.W_omega_B.setZero();
    min_.qd.setZero();
    model_->dynamics(min_, kin_, dyn_);
    // A (6x12): A F = g_b; weighted least norm with W = diag(wt, wt, 1) per foot.
    Eigen::Matrix<Scalar, 6, 3 * kNFeet> A;
    Eigen::Matrix<Scalar, 3 * kNFeet, 1> w_inv;
    for (int i = 0; i < kNFeet; ++i) {
      A.template block<6, 3>(0, 3 * i) =
          dyn_.W_J_foot[static_cast<std::size_t>(i)].template leftCols<6>().transpose();
      w_inv.template segment<3>(3 * i) << 1 / params_.tangential_weight,
          1 / params_.tangential_weight, 1;
    }
    const Eigen::Matrix<Scalar, 6, 1> g_b = dyn_.g.template head<6>();
    const Eigen::Matrix<Scalar, 6, 6> AWA = A * w_inv.asDiagonal() * A.transpose();
    const Eigen::LDLT<Eigen::Matrix<Scalar, 6, 6>> ldlt(AWA);
    const Eigen::Matrix<Scalar, 3 * kNFeet, 1> F =
        w_inv.asDiagonal() * A.transpose() * ldlt.solve(g_b);
    VecJ tau_wc = dyn_.g.template tail<kNj>();
    for (int i = 0; i < kNFeet; ++i) {
      const Vec3 f = F.template segment<3>(3 * i);
      out.W_f_foot[static_cast<std::size_t>(i)] = f;
      tau_wc -=
          dyn_.W_J_foot[static_cast<std::size_t>(i)].template rightCols<kNj>().transpose() * f;
    }
    if (!tau_wc.allFinite() || ldlt.info() != Eigen::Success) {
      out = StandOutput{};
      return;
    }
    out.tau_ff = s * tau_wc;
  }
  out.ok = true;
}

}  // namespace wbc::stand
