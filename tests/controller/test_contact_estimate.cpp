// tests/controller — eq. 18 with and without its inertial term (params.hpp
// contact_accel_window), against MuJoCo's contact forces as the oracle, and the
// MeasuredAcceleration differencing on known signals.
//
// The paper's eq. 18 neglects qdd (footnote 12): a swinging leg's own acceleration then
// reads as a ground force. With the leg rows of M times the measured generalized
// acceleration the estimate of a foot in the air is near zero and the stance estimate
// follows the simulator's contact force more closely.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimation/estimation.hpp"
#include "sim_rig.hpp"

namespace wbc::test {
namespace {

TEST(MeasuredAcceleration, DifferencesRatesAndAveragesTheAccelerometer) {
  // Differences of rates near 1 over 3 ms: float (WBC_USE_FLOAT) keeps about 1e-5 of qdd.
  const double kRelTol = sizeof(Scalar) == 4 ? 1e-4 : 1e-6;
  MeasuredAcceleration m;
  const Scalar dt = Scalar(0.001);
  const int window = 3;
  VecV vdot = VecV::Constant(Scalar(-7));
  // Joint rates and gyro linear in time (constant accelerations), accelerometer alternating.
  VecJ qdd;
  for (int j = 0; j < kNj; ++j) qdd[j] = Scalar(10 * (j + 1));
  const Vec3 omegadot(Scalar(1), Scalar(-2), Scalar(3));
  bool valid = false;
  for (int k = 0; k < 10; ++k) {
    const Scalar t = Scalar(k) * dt;
    const VecJ qd = VecJ::Constant(Scalar(0.5)) + qdd * t;
    const Vec3 omega = Vec3(Scalar(0.1), 0, 0) + omegadot * t;
    const Vec3 a = Vec3(0, 0, (k % 2 == 0) ? Scalar(2) : Scalar(-1));
    valid = m.update(qd, omega, a, window, dt, vdot);
    // Needs `window` earlier samples: valid from the (window + 1)-th update on.
    EXPECT_EQ(valid, k >= window) << k;
    if (!valid) continue;
    for (int j = 0; j < kNj; ++j) EXPECT_NEAR(vdot[6 + j], qdd[j], kRelTol * qdd[j]);
    EXPECT_NEAR((vdot.segment<3>(3) - omegadot).norm(), 0, kRelTol * 10);
    // Mean of the last three accelerometer samples: (2 - 1 + 2) / 3 or (-1 + 2 - 1) / 3.
    EXPECT_NEAR(vdot[2], (k % 2 == 0) ? Scalar(1) : Scalar(0), 1e-6) << k;
    EXPECT_EQ(vdot[0], 0);
  }
  EXPECT_TRUE(valid);
  // Out-of-range windows and reset report no acceleration.
  EXPECT_FALSE(m.update(VecJ::Zero(), Vec3::Zero(), Vec3::Zero(), 0, dt, vdot));
  EXPECT_FALSE(m.update(VecJ::Zero(), Vec3::Zero(), Vec3::Zero(),
                        MeasuredAcceleration::kMaxWindow + 1, dt, vdot));
  m.reset();
  EXPECT_FALSE(m.update(VecJ::Zero(), Vec3::Zero(), Vec3::Zero(), 1, dt, vdot));
  EXPECT_TRUE(m.update(VecJ::Zero(), Vec3::Zero(), Vec3::Zero(), 1, dt, vdot));
  // The longest window: the whole ring; a rate ramp of 1 per tick reads 1 / dt.
  constexpr int kW = MeasuredAcceleration::kMaxWindow;
  m.reset();
  for (int k = 0; k <= kW; ++k) {
    const bool ok = m.update(VecJ::Constant(Scalar(k)), Vec3::Zero(), Vec3::Zero(), kW, dt, vdot);
    EXPECT_EQ(ok, k == kW) << k;
  }
  EXPECT_NEAR(vdot[6], 1 / dt, kRelTol / dt);
}

/// Eq. 18's error against MuJoCo over a flat HyQ trot: the estimated normal force of
/// each foot while the simulator has it in the air (20 ms or more from any contact, so
/// that the touch-down and lift-off transients, where the simulator's contact flag and the
/// force lead or lag each other, do not count), and while it stands.
struct Eq18Error {
  double air_mean_abs = 0;  ///< mean |est| over air ticks [N]
  double air_max_abs = 0;   ///< max |est| over air ticks [N]
  double stance_rms = 0;    ///< RMS of est - truth over ticks with contact (> 50 N) [N]
  int air_ticks = 0, stance_ticks = 0;
};

Eq18Error trotEq18Error(int window) {
  Eq18Error e;
  sim::WorldConfig cfg;
  std::string error;
  if (!nominalWorldConfig("hyq", cfg, error)) {
    ADD_FAILURE() << error;
    return e;
  }
  SimRig rig;
  if (!rig.init(cfg, error, [window](ControllerParams& p) { p.contact_accel_window = window; })) {
    ADD_FAILURE() << error;
    return e;
  }
  const sim::Scenario sc = trotScenario(2.5, 0.3, 0, 0);
  constexpr int kStart = 3500, kEnd = 6000, kMargin = 20;  // ticks
  std::vector<std::array<double, kNFeet>> est, truth;
  std::vector<std::array<bool, kNFeet>> contact;
  for (int k = 0; k < kEnd; ++k) {
    rig.step(sc);
    if (k < kStart) continue;  // a second into the trot
    const sim::GroundTruth gt = rig.world().groundTruth();
    const ControllerTelemetry& tel = rig.controller().telemetry();
    std::array<double, kNFeet> ef{}, tf{};
    std::array<bool, kNFeet> c{};
    for (std::size_t i = 0; i < kNFeet; ++i) {
      ef[i] = tel.normal_force[i];
      tf[i] = gt.W_f_foot[i][2];
      c[i] = gt.contact[i];
    }
    est.push_back(ef);
    truth.push_back(tf);
    contact.push_back(c);
  }
  double air_sum = 0, sq = 0;
  const int n = static_cast<int>(est.size());
  for (int k = kMargin; k + kMargin < n; ++k) {
    for (std::size_t i = 0; i < kNFeet; ++i) {
      bool air = true;
      for (int m = k - kMargin; m <= k + kMargin; ++m)
        air = air && !contact[static_cast<std::size_t>(m)][i];
      const auto ks = static_cast<std::size_t>(k);
      if (air) {
        air_sum += std::abs(est[ks][i]);
        e.air_max_abs = std::max(e.air_max_abs, std::abs(est[ks][i]));
        ++e.air_ticks;
      } else if (contact[ks][i] && truth[ks][i] > 50) {
        sq += (est[ks][i] - truth[ks][i]) * (est[ks][i] - truth[ks][i]);
        ++e.stance_ticks;
      }
    }
  }
  if (e.air_ticks > 0) e.air_mean_abs = air_sum / e.air_ticks;
  if (e.stance_ticks > 0) e.stance_rms = std::sqrt(sq / e.stance_ticks);
  return e;
}

/// Issue 8 (session 11): with the inertial term a foot in the air reads near zero, where
/// the paper's eq. 18 reads the leg's own acceleration, and the stance estimate is no
/// worse. Measured on this trot (HyQ, 0.3 m/s, 2.5 s of it): paper 3.4 N mean / 8.8 N max
/// in the air, 14.9 N stance RMS; window 2: 0.025 / 0.20 N, 12.8 N.
TEST(Eq18InertialTerm, ReadsFeetInTheAirNearZeroAndStanceForcesCloserToMuJoCo) {
  const Eq18Error paper = trotEq18Error(0);
  const Eq18Error inertial = trotEq18Error(2);
  std::printf(
      "[ eq18 ] air mean |F| %.3f / %.3f N, air max %.2f / %.2f N, stance RMS %.2f / %.2f N "
      "(paper / window 2; %d air and %d stance samples)\n",
      paper.air_mean_abs, inertial.air_mean_abs, paper.air_max_abs, inertial.air_max_abs,
      paper.stance_rms, inertial.stance_rms, inertial.air_ticks, inertial.stance_ticks);
  ASSERT_GT(paper.air_ticks, 2000);
  ASSERT_GT(inertial.stance_ticks, 2000);
  EXPECT_LT(inertial.air_mean_abs, 0.05 * paper.air_mean_abs);
  EXPECT_LT(inertial.air_max_abs, 0.1 * paper.air_max_abs);
  EXPECT_LT(inertial.stance_rms, paper.stance_rms);
}

}  // namespace
}  // namespace wbc::test
