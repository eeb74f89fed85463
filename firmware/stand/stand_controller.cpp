// firmware/stand — stand-in controller (see stand_controller.hpp).
#include "stand/stand_controller.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace wbc::stand {

namespace {

bool finite(const VecJ& v) { return v.allFinite(); }

}  // namespace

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
