// tests/sim — the stand-in controller (firmware/stand) on its own, with the
// generated models and the robots' params.yaml: static equilibrium of the weight
// compensation, ramp, input checks.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "app/params_yaml.hpp"
#include "controller/controller.hpp"
#include "registry.hpp"
#include "stand/stand_controller.hpp"

namespace wbc::stand {
namespace {

/// The stand-up PD of the robot's params.yaml (the controller's own mapping).
bool robotStandParams(const char* robot, StandParams& out) {
  ControllerParams cp;
  const app::ParamsLoadResult r =
      app::loadParams(std::string(WBC_SOURCE_DIR) + "/robots/" + robot + "/params.yaml", cp);
  EXPECT_TRUE(r.ok) << r.error;
  out = standUpParams(cp);
  return r.ok;
}

class StandTest : public ::testing::TestWithParam<const char*> {};

TEST_P(StandTest, NominalPostureIsInsideTheJointLimits) {
  const RobotModel* m = findRobotModel(GetParam());
  ASSERT_NE(m, nullptr);
  StandParams p;
  ASSERT_TRUE(robotStandParams(GetParam(), p));
  for (int i = 0; i < kNj; ++i) {
    EXPECT_GT(p.q_nominal[i], m->constants->q_min[static_cast<std::size_t>(i)]) << i;
    EXPECT_LT(p.q_nominal[i], m->constants->q_max[static_cast<std::size_t>(i)]) << i;
  }
}

/// The feed-forward torques and planned foot forces satisfy the floating-base
/// statics g = S^T tau + sum J_i^T F_i in all 18 rows (base rows: the forces
/// carry the weight; joint rows: the torques), and the forces are physical.
TEST_P(StandTest, WeightCompensationIsAStaticEquilibrium) {
  const RobotModel* m = findRobotModel(GetParam());
  StandParams p;
  ASSERT_TRUE(robotStandParams(GetParam(), p));
  StandController c;
  ASSERT_TRUE(c.configure(*m, p));
  c.reset(p.q_nominal, 0);
  StandInput in;
  in.t = 10;  // ramp complete
  in.q = p.q_nominal;
  in.W_q_B = Quat(Eigen::AngleAxis<Scalar>(0.05, Vec3(0.3, 1, 0.2).normalized()));
  StandOutput out;
  c.update(in, out);
  ASSERT_TRUE(out.ok);
  EXPECT_DOUBLE_EQ(out.progress, 1.0);

  ModelInput mi;
  mi.W_q_B = in.W_q_B;
  mi.q = in.q;
  ModelKinematics kin;
  ModelDynamics dyn;
  m->dynamics(mi, kin, dyn);
  VecV rhs = VecV::Zero();
  rhs.tail<kNj>() = out.tau_ff;
  Scalar fz = 0;
  for (int i = 0; i < kNFeet; ++i) {
    const Vec3& f = out.W_f_foot[static_cast<std::size_t>(i)];
    rhs += dyn.W_J_foot[static_cast<std::size_t>(i)].transpose() * f;
    fz += f.z();
    EXPECT_GT(f.z(), 0.1 * m->constants->total_mass * m->constants->gravity / 4) << "foot " << i;
    EXPECT_LT(f.head<2>().norm(), 0.3 * f.z()) << "inside a mu = 0.3 cone, foot " << i;
  }
  EXPECT_LT((dyn.g - rhs).norm(), 1e-6 * dyn.g.norm());
  EXPECT_NEAR(fz, m->constants->total_mass * m->constants->gravity, 1e-6 * fz);
}

TEST_P(StandTest, RampsFromTheStartPostureToNominal) {
  const RobotModel* m = findRobotModel(GetParam());
  StandParams p;
  ASSERT_TRUE(robotStandParams(GetParam(), p));
  p.ramp_duration = 2.0;
  StandController c;
  ASSERT_TRUE(c.configure(*m, p));
  const VecJ q0 = p.q_nominal + VecJ::Constant(0.3);
  c.reset(q0, 1.0);
  StandInput in;
  in.q = q0;
  StandOutput out;
  in.t = 1.0;
  c.update(in, out);
  EXPECT_LT((out.q_ref - q0).norm(), 1e-12);
  EXPECT_LT(out.qd_ref.norm(), 1e-12);
  EXPECT_LT(out.tau_ff.norm(), 1e-12);  // weight compensation ramps in, too
  in.t = 2.0;
  c.update(in, out);
  EXPECT_NEAR(out.progress, 0.5, 1e-12);
  EXPECT_LT((out.q_ref - (q0 + p.q_nominal) / 2).norm(), 1e-12);
  EXPECT_GT(out.qd_ref.norm(), 0.0);
  in.t = 3.5;
  c.update(in, out);
  EXPECT_LT((out.q_ref - p.q_nominal).norm(), 1e-12);
  EXPECT_LT(out.qd_ref.norm(), 1e-12);
  EXPECT_EQ(out.kp, p.kp);
  EXPECT_EQ(out.kd, p.kd);
}

TEST_P(StandTest, NonFiniteInputGivesNotOkAndZeroOutput) {
  const RobotModel* m = findRobotModel(GetParam());
  StandParams p;
  ASSERT_TRUE(robotStandParams(GetParam(), p));
  StandController c;
  ASSERT_TRUE(c.configure(*m, p));
  c.reset(p.q_nominal, 0);
  StandInput in;
  in.t = 5;
  in.q = p.q_nominal;
  in.q[4] = std::numeric_limits<Scalar>::quiet_NaN();
  StandOutput out;
  c.update(in, out);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.tau_ff.norm(), 0.0);
  EXPECT_EQ(out.kp.norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Robots, StandTest, ::testing::Values("hyq", "anymal"));

TEST(StandParams, InvalidParametersAreRejected) {
  const RobotModel* m = findRobotModel("hyq");
  StandParams p;
  ASSERT_TRUE(robotStandParams("hyq", p));
  StandController c;
  StandParams bad = p;
  bad.kp[3] = -1;
  EXPECT_FALSE(c.configure(*m, bad));
  bad = p;
  bad.kd[0] = std::numeric_limits<Scalar>::infinity();
  EXPECT_FALSE(c.configure(*m, bad));
  bad = p;
  bad.ramp_duration = 0;
  EXPECT_FALSE(c.configure(*m, bad));
  EXPECT_TRUE(c.configure(*m, p));
}

}  // namespace
}  // namespace wbc::stand
