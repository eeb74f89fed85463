// sim_host — the simulated robot behind the wbc::hal::Hal interface.
//
// Host only. SimHal hands the controller ONLY what a real robot measures:
// encoders (q, qd), joint torque sensing (the torque the actuator applied),
// and the IMU (orientation, gyro, accelerometer, rotated into the base frame
// B). Ground truth (base pose/twist, feet, contacts) is NOT reachable from
// here: it is read from World::groundTruth() by the metrics/log code only.
//
// Timing: read() returns the state after the last physics step; the
// accelerometer and joint torque are those of the last step taken (a real IMU
// and torque sensor measure the past, too). write() latches a command; the
// runner then calls advance(), which runs the joint drivers (hal::jointTorque,
// the torque law of hal.hpp, at the physics rate on the true joint state, as
// a driver's inner loop does) and steps the physics for one control period.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "hal/hal.hpp"
#include "world.hpp"

namespace wbc::sim {

/// Sensor models. Every one is off (zero) by default.
struct SensorNoiseConfig {
  int encoder_bits = 0;   ///< encoder resolution: 2 pi / 2^bits per count; 0 = ideal [-]
  double qd_noise = 0;    ///< joint rate white noise, std dev [rad/s]
  double tau_noise = 0;   ///< joint torque white noise, std dev [N m]
  double gyro_noise = 0;  ///< gyro white noise, std dev per axis [rad/s]
  std::array<double, 3> gyro_bias{};  ///< constant gyro bias in B [rad/s]
  double gyro_bias_walk = 0;          ///< gyro bias random walk [rad/s/sqrt(s)]
  double acc_noise = 0;               ///< accelerometer white noise, std dev per axis [m/s^2]
  double orientation_noise = 0;       ///< orientation error, std dev per axis (small angle) [rad]
};

struct SimHalConfig {
  SensorNoiseConfig noise{};
  double kd_damp = 4.0;           ///< damping-mode gain of the simulated drivers [N m s/rad]
  double control_period = 0.001;  ///< control period [s]; an integer multiple of the timestep
  std::uint64_t seed = 1;         ///< noise RNG seed
};

class SimHal final : public hal::Hal {
 public:
  /// `world` must outlive the SimHal.
  SimHal(World& world, const SimHalConfig& cfg);

  /// Runs the drivers and the physics for one control period with the latched command.
  void advance();
  /// Physics steps per control period.
  int substeps() const { return substeps_; }
  /// Torque the drivers applied in the last physics step [N m] (for logs).
  const std::array<double, kSimJoints>& appliedTorque() const { return applied_; }

 protected:
  hal::HalResult onConfigure() override;
  hal::HalResult onActivate() override;
  hal::HalResult onRead(hal::SensorData& out) override;
  hal::HalResult onWrite(const hal::ActuatorCommand& cmd) override;
  hal::HalResult onDeactivate() override;

 private:
  double gauss(double sigma);

  World& world_;
  SimHalConfig cfg_;
  int substeps_ = 1;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  hal::ActuatorCommand cmd_{};  // latched; kDisabled until written
  std::array<double, 3> bias_{};
  std::array<double, kSimJoints> applied_{};
};

}  // namespace wbc::sim
