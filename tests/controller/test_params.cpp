// Parameter file loading: the shipped files parse; bad files name the key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app/params_yaml.hpp"

namespace wbc::app {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

const std::string kHyq = std::string(WBC_SOURCE_DIR) + "/robots/hyq/params.yaml";

TEST(Params, ShippedFilesLoadWithThePapersValues) {
  ControllerParams p;
  const ParamsLoadResult r = loadParams(kHyq, p);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(p.regularization, 1e-6);     // Table 2
  EXPECT_DOUBLE_EQ(p.f_min_z, 20);              // Table 2
  EXPECT_DOUBLE_EQ(p.qdd_max, 500);             // Table 2
  EXPECT_DOUBLE_EQ(p.clik_gain, 10);            // Table 2
  EXPECT_DOUBLE_EQ(p.trot.swing_frequency, 2);  // Table 2
  EXPECT_DOUBLE_EQ(p.trot.step_height, 0.1);    // Table 2
  EXPECT_DOUBLE_EQ(p.kp_orientation[0], 1000);  // §5
  EXPECT_DOUBLE_EQ(p.swing_gains.kd[1], 12);    // §5
  EXPECT_DOUBLE_EQ(p.contact_threshold, 50);    // §4.3
  ControllerParams a;
  const ParamsLoadResult ra =
      loadParams(std::string(WBC_SOURCE_DIR) + "/robots/anymal/params.yaml", a);
  ASSERT_TRUE(ra.ok) << ra.error;
}

void expectError(const std::string& text, const std::string& needle) {
  ControllerParams p;
  p.w_contact = 123;
  const ParamsLoadResult r = loadParamsFromString(text, "test.yaml", p);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find(needle), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("test.yaml"), std::string::npos) << r.error;
  EXPECT_DOUBLE_EQ(p.w_contact, 123) << "output written on error";
}

std::string replaceLine(const std::string& text, const std::string& key, const std::string& line) {
  std::stringstream in(text), out;
  std::string l;
  while (std::getline(in, l)) {
    if (l.find(key) != std::string::npos)
      out << line << "\n";
    else
      out << l << "\n";
  }
  return out.str();
}

TEST(Params, MissingKeyIsNamed) {
  const std::string t = replaceLine(readFile(kHyq), "  w_posture:", "");
  expectError(t, "wbc.w_posture: missing key");
}

TEST(Params, NanIsNamed) {
  const std::string t = replaceLine(readFile(kHyq), "  clik_gain:", "  clik_gain: .nan");
  expectError(t, "gait.clik_gain");
}

TEST(Params, NegativeGainIsNamed) {
  const std::string t =
      replaceLine(readFile(kHyq), "kp_orientation:", "  kp_orientation: [1000, -1, 1000]");
  expectError(t, "wbc.kp_orientation[1]");
}

TEST(Params, WrongLengthAndTypeAreNamed) {
  expectError(replaceLine(readFile(kHyq), "q_nominal:", "  q_nominal: [0.1, 0.2]"),
              "posture.q_nominal: expected a list of 12 numbers");
  expectError(replaceLine(readFile(kHyq), "  stack:", "  stack: S2"), "wbc.stack");
  expectError(replaceLine(readFile(kHyq), "  f_max_z:", "  f_max_z: lots"), "wbc.f_max_z");
}

TEST(Params, QddLimitKeysAreChecked) {
  // The joint-limit-aware eq. 12 bounds: a horizon too short to mean anything (2 / T^2
  // blows up) and a negative margin are named.
  expectError(replaceLine(readFile(kHyq), "  qdd_limit_horizon:", "  qdd_limit_horizon: 0.0001"),
              "wbc.qdd_limit_horizon");
  expectError(replaceLine(readFile(kHyq), "  qdd_limit_margin:", "  qdd_limit_margin: -0.1"),
              "wbc.qdd_limit_margin");
  expectError(replaceLine(readFile(kHyq), "  qdd_limit_margin:", ""), "wbc.qdd_limit_margin");
}

TEST(Params, KneeStraightMarginIsChecked) {
  // The straight-knee guard (gait/joint_range.hpp): missing, negative and past 1 rad (the
  // loader's bound: a knee kept further than that from straight has little range left) are
  // named.
  for (const char* bad : {"", "  knee_straight_margin: -0.1", "  knee_straight_margin: 1.5"})
    expectError(replaceLine(readFile(kHyq), "  knee_straight_margin:", bad),
                "stability.knee_straight_margin");
}

TEST(Params, RoughTrotTimingKeysAreChecked) {
  // The rough-terrain trot timing's duty (a trot past 0.7 would be taken for a crawl) and
  // tracking gain: out of range and missing keys are named.
  expectError(replaceLine(readFile(kHyq), "  rough_trot_duty:", "  rough_trot_duty: 0.8"),
              "gait.rough_trot_duty");
  expectError(replaceLine(readFile(kHyq), "  rough_trot_duty:", ""), "gait.rough_trot_duty");
  expectError(
      replaceLine(readFile(kHyq), "  rough_stance_tracking_xy:", "  rough_stance_tracking_xy: -1"),
      "gait.rough_stance_tracking_xy");
  expectError(replaceLine(readFile(kHyq), "  rough_stance_tracking_xy:", ""),
              "gait.rough_stance_tracking_xy");
}

TEST(Params, TorqueLimitFractionIsChecked) {
  // The QP's torque rows: a fraction above 1 (beyond the drives), one so small the robot
  // cannot stand, and a missing key are named.
  expectError(
      replaceLine(readFile(kHyq), "  torque_limit_fraction:", "  torque_limit_fraction: 1.5"),
      "wbc.torque_limit_fraction");
  expectError(
      replaceLine(readFile(kHyq), "  torque_limit_fraction:", "  torque_limit_fraction: 0.01"),
      "wbc.torque_limit_fraction");
  expectError(replaceLine(readFile(kHyq), "  torque_limit_fraction:", ""),
              "wbc.torque_limit_fraction");
}

TEST(Params, ContactAccelWindowIsChecked) {
  // Eq. 18's inertial term: a whole number of ticks within MeasuredAcceleration's ring
  // (1..8, 0 = off); a fraction, a window past the ring and a missing key are named.
  expectError(replaceLine(readFile(kHyq), "  contact_accel_window:", "  contact_accel_window: 1.5"),
              "gait.contact_accel_window");
  expectError(replaceLine(readFile(kHyq), "  contact_accel_window:", "  contact_accel_window: 9"),
              "gait.contact_accel_window");
  expectError(replaceLine(readFile(kHyq), "  contact_accel_window:", ""),
              "gait.contact_accel_window");
  ControllerParams p;
  ASSERT_TRUE(loadParams(kHyq, p).ok);
  EXPECT_EQ(p.contact_accel_window,
            2);  // HyQ: tests/suite/README.md "Eq. 18 with its inertial term"
}

TEST(Params, MalformedYaml) { expectError("wbc: [1, 2", "malformed YAML"); }

}  // namespace
}  // namespace wbc::app
