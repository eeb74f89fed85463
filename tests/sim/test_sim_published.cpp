// tests/sim — the published descriptions (../shared/models, issue 8) in wbc-sim:
// the world built from the unmodified URDF places the feet where the generated
// model does (joint matching rule, foot names, base frame), and the controller
// stands and trots them. Built only with WBC_PUBLISHED_MODELS (tests/sim/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "app/params_yaml.hpp"
#include "registry.hpp"
#include "robot_params.hpp"
#include "runner.hpp"
#include "world.hpp"

namespace wbc::sim {
namespace {

class PublishedWorld : public ::testing::TestWithParam<const char*> {};

/// A posture away from zero and from the nominal one, inside the limits, with every
/// joint at a different angle: a swapped joint, a wrong sign or a wrong foot body moves
/// a foot by centimetres.
std::array<double, kSimJoints> testPosture(const RobotConstants& rc) {
  std::array<double, kSimJoints> q{};
  for (int i = 0; i < kSimJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double lo = std::fmax(static_cast<double>(rc.q_min[k]), -2.0);
    const double hi = std::fmin(static_cast<double>(rc.q_max[k]), 2.0);
    q[k] = lo + (0.3 + 0.03 * i) * (hi - lo);
  }
  return q;
}

TEST_P(PublishedWorld, FeetWhereTheGeneratedModelPutsThem) {
  const RobotModel* model = findRobotModel(GetParam());
  ASSERT_NE(model, nullptr);
  WorldConfig cfg;
  cfg.robot = GetParam();
  for (int k = 0; k < kSimFeet; ++k)
    cfg.foot_bodies[static_cast<std::size_t>(k)] =
        model->constants->foot_names[static_cast<std::size_t>(k)];
  cfg.q_init = testPosture(*model->constants);
  cfg.has_q_init = true;
  std::string e;
  auto w = World::create(cfg, e);
  ASSERT_TRUE(w) << e;
  EXPECT_EQ(w->model()->nu, kSimJoints);
  EXPECT_EQ(w->model()->nv, 18);
  // balanceinertia changes inertias only, never masses. Tolerance: the world goes
  // through MuJoCo's saved MJCF text, which rounds the published many-digit values
  // (measured: 3.5e-6 kg on pub_anymal_b's 30.48 kg).
  EXPECT_NEAR(w->model()->body_subtreemass[1], model->constants->total_mass, 1e-5);
  for (int i = 0; i < kSimJoints; ++i)
    EXPECT_DOUBLE_EQ(w->effortLimit(i), model->constants->tau_max[static_cast<std::size_t>(i)]);

  const GroundTruth gt = w->groundTruth();
  ModelInput in;
  in.W_q_B = Quat(gt.W_q_base[0], gt.W_q_base[1], gt.W_q_base[2], gt.W_q_base[3]);
  for (int i = 0; i < kSimJoints; ++i) in.q[i] = w->jointPos(i);
  ModelKinematics kin;
  model->kinematics(in, kin);
  for (int k = 0; k < kSimFeet; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    for (int a = 0; a < 3; ++a) {
      const auto aa = static_cast<std::size_t>(a);
      EXPECT_NEAR(gt.W_p_foot[kk][aa] - gt.W_p_base[aa], kin.W_p_foot[kk][a], 1e-6)
          << GetParam() << " foot " << k << " axis " << a;
    }
  }
}

TEST_P(PublishedWorld, StandsThenTrotsAtQuarterMetrePerSecond) {
  RunConfig c;
  c.world.robot = GetParam();
  c.controller = "wbc";
  c.duration = 12;
  c.progress = false;
  c.stats_start = 1;
  std::string error;
  ASSERT_TRUE(parseScenario("at 0 gait=stand\nat 3 gait=trot vx=0.25\n", "test", c.scenario, error))
      << error;
  std::ostringstream out, err;
  const RunSummary s = runSim(c, out, err);
  ASSERT_EQ(s.exit_code, 0) << out.str() << err.str();
  EXPECT_FALSE(s.fell);
  // Measured (wbc-sim --gait trot --vx 0.25 --duration 15 on flat ground): pub_hyq 0.255,
  // pub_anymal_b 0.210 m/s mean; 9 s of trot (less the speed ramp) cover ~2 m.
  EXPECT_GT(s.displacement_x, 1.5) << out.str();
  EXPECT_LT(std::fabs(s.displacement_y), 0.3) << out.str();
  EXPECT_LT(s.tilt_max, 0.1) << out.str();
  ControllerParams p;
  ASSERT_TRUE(loadRobotParams(GetParam(), "", p, error)) << error;
  EXPECT_NEAR(s.height_mean, static_cast<double>(p.nominal_height), 0.05) << out.str();
}

INSTANTIATE_TEST_SUITE_P(Robots, PublishedWorld, ::testing::Values("pub_hyq", "pub_anymal_b"));

}  // namespace
}  // namespace wbc::sim
