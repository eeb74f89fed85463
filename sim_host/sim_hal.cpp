// sim_host — SimHal (see sim_hal.hpp).
#include "sim_hal.hpp"

#include <cmath>

namespace wbc::sim {

SimHal::SimHal(World& world, const SimHalConfig& cfg)
    : world_(world), cfg_(cfg), rng_(cfg.seed ^ 0x51a7e5e45011d00dull) {
  cmd_.setAll(hal::JointMode::kDisabled);
}

double SimHal::gauss(double sigma) { return sigma > 0 ? sigma * normal_(rng_) : 0.0; }

hal::HalResult SimHal::onConfigure() {
  const double ratio = cfg_.control_period / world_.timestep();
  substeps_ = static_cast<int>(std::lround(ratio));
  if (substeps_ < 1 || std::abs(ratio - substeps_) > 1e-6 || !(cfg_.kd_damp >= 0) ||
      cfg_.noise.encoder_bits < 0 || cfg_.noise.encoder_bits > 40) {
    return hal::HalResult::kConfigError;
  }
  return hal::HalResult::kOk;
}

hal::HalResult SimHal::onActivate() {
  cmd_.setAll(hal::JointMode::kDamping);
  bias_ = cfg_.noise.gyro_bias;
  return hal::HalResult::kOk;
}

hal::HalResult SimHal::onDeactivate() {
  cmd_.setAll(hal::JointMode::kDisabled);
  return hal::HalResult::kOk;
}

hal::HalResult SimHal::onWrite(const hal::ActuatorCommand& cmd) {
  cmd_ = cmd;
  return hal::HalResult::kOk;
}

void SimHal::advance() {
  for (int s = 0; s < substeps_; ++s) {
    for (int i = 0; i < kSimJoints; ++i) {
      applied_[static_cast<std::size_t>(i)] = hal::jointTorque(
          cmd_, i, world_.jointPos(i), world_.jointVel(i), cfg_.kd_damp, world_.effortLimit(i));
    }
    world_.setJointTorques(applied_);
    world_.step();
  }
  if (cfg_.noise.gyro_bias_walk > 0) {
    const double sd = cfg_.noise.gyro_bias_walk * std::sqrt(cfg_.control_period);
    for (double& b : bias_) b += gauss(sd);
  }
}

hal::HalResult SimHal::onRead(hal::SensorData& out) {
  const double t = world_.time();
  out.stamp = t;
  const double res = cfg_.noise.encoder_bits > 0
                         ? 2.0 * 3.14159265358979323846 / std::ldexp(1.0, cfg_.noise.encoder_bits)
                         : 0.0;
  for (int i = 0; i < kSimJoints; ++i) {
    double q = world_.jointPos(i);
    if (res > 0) q = std::round(q / res) * res;
    out.q[i] = static_cast<Scalar>(q);
    out.qd[i] = static_cast<Scalar>(world_.jointVel(i) + gauss(cfg_.noise.qd_noise));
    out.tau[i] = static_cast<Scalar>(world_.jointTorque(i) + gauss(cfg_.noise.tau_noise));
    out.joint_status[static_cast<std::size_t>(i)] = hal::status::kOk;
    out.joint_stamp[static_cast<std::size_t>(i)] = t;
  }
  // IMU: site readings rotated into B.
  double W_q_S[4], S_omega[3], S_acc[3];
  world_.imuRaw(W_q_S, S_omega, S_acc);
  const auto& m = world_.imuMount();
  const Quat B_q_S(static_cast<Scalar>(m[0]), static_cast<Scalar>(m[1]), static_cast<Scalar>(m[2]),
                   static_cast<Scalar>(m[3]));
  const Quat Wq(static_cast<Scalar>(W_q_S[0]), static_cast<Scalar>(W_q_S[1]),
                static_cast<Scalar>(W_q_S[2]), static_cast<Scalar>(W_q_S[3]));
  Quat W_q_B = (Wq * B_q_S.conjugate()).normalized();
  if (cfg_.noise.orientation_noise > 0) {
    const Vec3 dth(static_cast<Scalar>(gauss(cfg_.noise.orientation_noise)),
                   static_cast<Scalar>(gauss(cfg_.noise.orientation_noise)),
                   static_cast<Scalar>(gauss(cfg_.noise.orientation_noise)));
    const Scalar a = dth.norm();
    if (a > 0) W_q_B = (W_q_B * Quat(Eigen::AngleAxis<Scalar>(a, dth / a))).normalized();
  }
  const Mat3 B_R_S = B_q_S.toRotationMatrix();
  Vec3 w(static_cast<Scalar>(S_omega[0]), static_cast<Scalar>(S_omega[1]),
         static_cast<Scalar>(S_omega[2]));
  Vec3 acc(static_cast<Scalar>(S_acc[0]), static_cast<Scalar>(S_acc[1]),
           static_cast<Scalar>(S_acc[2]));
  w = B_R_S * w;
  acc = B_R_S * acc;
  for (int i = 0; i < 3; ++i) {
    w[i] += static_cast<Scalar>(bias_[static_cast<std::size_t>(i)] + gauss(cfg_.noise.gyro_noise));
    acc[i] += static_cast<Scalar>(gauss(cfg_.noise.acc_noise));
  }
  out.imu.W_q_B = W_q_B;
  out.imu.B_omega = w;
  out.imu.B_acc = acc;
  out.imu.stamp = t;
  out.imu.status = hal::status::kOk;
  return hal::HalResult::kOk;
}

}  // namespace wbc::sim
