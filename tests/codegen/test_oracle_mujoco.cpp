// Oracle: the generated model against MuJoCo 2.2.2 loading the same URDF, on
// 1000 random states per robot. Loading and the velocity-convention mapping
// are in mujoco_oracle.hpp.
#include <gtest/gtest.h>

#include "mujoco_oracle.hpp"

namespace wbc::test {
namespace {

constexpr int kStates = 1000;
constexpr double kTolKin = 1e-10;  // positions, Jacobians
constexpr double kTolDyn = 1e-6;   // M, h (principal-axis import)

class MujocoOracle : public ::testing::TestWithParam<TestRobot> {};

TEST_P(MujocoOracle, RandomStatesAgree) {
  const TestRobot& robot = GetParam();
  MjRobot r;
  loadMujoco(robot, r);
  ASSERT_NEAR(r.m->opt.gravity[2], -robot.model->constants->gravity, 1e-12);
  std::mt19937_64 rng(7);
  double ep = 0, eJ = 0, eM = 0, eh = 0;
  for (int s = 0; s < kStates; ++s) {
    const ModelInput in = randomState(*robot.model->constants, rng);
    ModelKinematics kin;
    ModelDynamics dyn;
    robot.model->dynamics(in, kin, dyn);

    const Eigen::Matrix3d R = in.W_q_B.toRotationMatrix();
    const Mat18 T = oursToMujoco(r, R);
    mju_zero(r.d->qpos, r.m->nq);
    r.d->qpos[3] = in.W_q_B.w();
    r.d->qpos[4] = in.W_q_B.x();
    r.d->qpos[5] = in.W_q_B.y();
    r.d->qpos[6] = in.W_q_B.z();
    for (int i = 0; i < kNj; ++i) r.d->qpos[r.qpos_of_joint[i]] = in.q[i];
    Eigen::Map<Vec18>(r.d->qvel) = T * velocityOf(in);
    mj_kinematics(r.m, r.d);
    mj_comPos(r.m, r.d);
    mj_crb(r.m, r.d);
    mj_comVel(r.m, r.d);
    Vec18 h_mj;
    mj_rne(r.m, r.d, 0, h_mj.data());
    RowMat18 M_mj;
    mj_fullM(r.m, M_mj.data(), r.d->qM);

    for (int f = 0; f < kNFeet; ++f) {
      const Eigen::Map<const Eigen::Vector3d> p_ref(r.d->xpos + 3 * r.foot_body[f]);
      ep = std::max(ep, relErr(kin.W_p_foot[f], p_ref));
      RowMat3x18 jacp;
      mj_jac(r.m, r.d, jacp.data(), nullptr, r.d->xpos + 3 * r.foot_body[f], r.foot_body[f]);
      eJ = std::max(eJ, relErr(dyn.W_J_foot[f], Mat3x18(jacp * T)));
    }
    eM = std::max(eM, relErr(dyn.M, Mat18(T.transpose() * M_mj * T)));
    eh = std::max(eh, relErr(dyn.h, Vec18(T.transpose() * h_mj)));
  }
  std::printf(
      "[ %s vs MuJoCo %s, %d states ] max rel err: W_p_foot %.2e  W_J_foot %.2e  M %.2e  h %.2e\n",
      robot.name, mj_versionString(), kStates, ep, eJ, eM, eh);
  EXPECT_LT(ep, kTolKin);
  EXPECT_LT(eJ, kTolKin);
  EXPECT_LT(eM, kTolDyn);
  EXPECT_LT(eh, kTolDyn);
}

INSTANTIATE_TEST_SUITE_P(Robots, MujocoOracle, ::testing::ValuesIn(testRobots()),
                         [](const ::testing::TestParamInfo<TestRobot>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
}  // namespace wbc::test
