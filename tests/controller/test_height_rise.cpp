// Bounded height rise (issue 8 session 15, params.hpp height_rise_rate_max): eq. 32's height
// correction clik_gain * (h_d - h), the vertical rate of the stance references, is capped
// where it raises the base and left alone where it lowers it. WPG only (no simulator), the
// generated HyQ model and robots/{hyq,anymal}/params.yaml.
#include <gtest/gtest.h>

#include <type_traits>

#include "gait/walking_pattern_generator.hpp"
#include "wpg_rig.hpp"

namespace wbc {
namespace {

/// HyQ standing at q_nominal with its four feet down, the base measured `dh` [m] above the
/// height reference: each stance reference's velocity along z of W after one tick [m/s]
/// (the feet move down relative to the base to raise it).
std::array<double, kNFeet> stanceRateZ(const ControllerParams& p, double dh) {
  test::NominalWpg rig;
  std::array<double, kNFeet> vz{};
  if (!test::makeNominalWpg("hyq", p, rig)) return vz;
  WpgInput wi;
  wi.dt = 0.001;
  wi.gait = Gait::kStand;
  wi.height_des = rig.base.height - dh;
  WpgOutput out;
  rig.wpg.update(wi, rig.base, rig.kin, p.q_nominal, out);
  for (int i = 0; i < kNFeet; ++i) {
    EXPECT_EQ(out.state[i], LegState::kStance) << i;
    vz[i] = out.W_v_foot_des[i].z();
  }
  return vz;
}

TEST(HeightRise, CommittedOnForAnymalOnlyAndAboveItsClimbRate) {
  EXPECT_EQ(test::hyqParams().height_rise_rate_max, 0);
  const ControllerParams a = test::robotParams("anymal");
  // At least 0.09 m/s, the smallest bound that passed the suite's 20 deg up at 0.25 m/s
  // (climb rate v_d tan(20 deg) = 0.091 m/s; tests/suite/README.md "ANYmal's slope lean and
  // bounded height rise").
  EXPECT_GE(a.height_rise_rate_max, 0.09);
}

TEST(HeightRise, RaisingIsCappedLoweringIsNot) {
  ControllerParams off = test::hyqParams();
  off.height_rise_rate_max = 0;
  ControllerParams on = off;
  on.height_rise_rate_max = 0.1;
  const double k = off.clik_gain;
  ASSERT_GT(k * 0.05, 0.1);  // a 5 cm error asks for more than the cap
  constexpr double kTol = std::is_same_v<Scalar, float> ? 1e-6 : 1e-9;
  const auto low_off = stanceRateZ(off, -0.05), low_on = stanceRateZ(on, -0.05);
  const auto high_off = stanceRateZ(off, 0.05), high_on = stanceRateZ(on, 0.05);
  const auto near_on = stanceRateZ(on, -0.005);
  for (int i = 0; i < kNFeet; ++i) {
    // 5 cm too low: unbounded, eq. 32's P term (the feet move down at k * 5 cm); on, capped.
    EXPECT_NEAR(low_off[i], -k * 0.05, kTol) << i;
    EXPECT_NEAR(low_on[i], -0.1, kTol) << i;
    // 5 cm too high: the same unbounded lowering either way.
    EXPECT_NEAR(high_on[i], k * 0.05, kTol) << i;
    EXPECT_NEAR(high_off[i], k * 0.05, kTol) << i;
    // Inside the cap: untouched.
    EXPECT_NEAR(near_on[i], -k * 0.005, kTol) << i;
  }
}

}  // namespace
}  // namespace wbc
