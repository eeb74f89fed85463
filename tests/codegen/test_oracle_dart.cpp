// Oracle: the generated model against DART 6.12 (independent implementation of
// the same rigid-body algorithms), on 1000 random states per robot. The
// velocity-convention mapping is in dart_oracle.hpp.
#include <gtest/gtest.h>

#include "dart_oracle.hpp"

namespace wbc::test {
namespace {

constexpr int kStates = 1000;
constexpr double kTol = 1e-10;  // relative to the quantity's norm

struct MaxErr {
  double p = 0, J = 0, M = 0, h = 0, g = 0, Jdv = 0, Jang = 0;
};

class DartOracle : public ::testing::TestWithParam<TestRobot> {};

TEST_P(DartOracle, RandomStatesAgreeTo1e10) {
  const TestRobot& robot = GetParam();
  DartRobot d = loadDart(robot);
  std::mt19937_64 rng(20200917);
  MaxErr e;
  for (int s = 0; s < kStates; ++s) {
    const ModelInput in = randomState(*robot.model->constants, rng);
    ModelKinematics kin;
    ModelDynamics dyn;
    robot.model->dynamics(in, kin, dyn);
    setDartState(d, in);
    const Eigen::Matrix3d R = in.W_q_B.toRotationMatrix();
    const Mat18 T = oursToDart(d, R);

    for (int f = 0; f < kNFeet; ++f) {
      const Eigen::Vector3d p_ref = d.feet[f]->getWorldTransform().translation();
      e.p = std::max(e.p, relErr(kin.W_p_foot[f], p_ref));
      const Mat3x18 J_ref = d.skel->getLinearJacobian(d.feet[f], Eigen::Vector3d::Zero()) * T;
      e.J = std::max(e.J, relErr(dyn.W_J_foot[f], J_ref));
      // Classical acceleration of the foot point at zero generalized
      // acceleration (DART's v_dot = d/dt(T v) = 0 here): Jdot * v.
      const Eigen::Vector3d a_ref = d.feet[f]->getLinearAcceleration(Eigen::Vector3d::Zero());
      e.Jdv = std::max(e.Jdv, (dyn.W_Jdv_foot[f] - a_ref).norm() / std::max(a_ref.norm(), 1.0));
    }
    const Mat3x18 Jang_ref = d.skel->getAngularJacobian(d.skel->getRootBodyNode()) * T;
    e.Jang = std::max(e.Jang, relErr(dyn.W_J_base_ang, Jang_ref));
    const Mat18 M_ref = T.transpose() * d.skel->getMassMatrix() * T;
    e.M = std::max(e.M, relErr(dyn.M, M_ref));
    const Vec18 h_ref = T.transpose() * d.skel->getCoriolisAndGravityForces();
    e.h = std::max(e.h, relErr(dyn.h, h_ref));
    const Vec18 g_ref = T.transpose() * d.skel->getGravityForces();
    e.g = std::max(e.g, relErr(dyn.g, g_ref));
    if (s == 0) {
      // Kinematics-only entry point gives the same numbers as dynamics().
      ModelKinematics k2;
      robot.model->kinematics(in, k2);
      for (int f = 0; f < kNFeet; ++f) {
        EXPECT_EQ(k2.W_p_foot[f], kin.W_p_foot[f]);
        EXPECT_EQ(k2.B_J_leg[f], kin.B_J_leg[f]);
      }
    }
  }
  std::printf(
      "[ %s vs DART, %d states ] max rel err: W_p_foot %.2e  W_J_foot %.2e  J_base_ang %.2e  "
      "Jdot*v %.2e  M %.2e  h %.2e  g %.2e\n",
      robot.name, kStates, e.p, e.J, e.Jang, e.Jdv, e.M, e.h, e.g);
  EXPECT_LT(e.p, kTol);
  EXPECT_LT(e.J, kTol);
  EXPECT_LT(e.Jang, kTol);
  EXPECT_LT(e.Jdv, kTol);
  EXPECT_LT(e.M, kTol);
  EXPECT_LT(e.h, kTol);
  EXPECT_LT(e.g, kTol);
}

INSTANTIATE_TEST_SUITE_P(Robots, DartOracle, ::testing::ValuesIn(testRobots()),
                         [](const ::testing::TestParamInfo<TestRobot>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
}  // namespace wbc::test
