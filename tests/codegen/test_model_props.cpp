// Properties of the generated models that need no external oracle:
//  - Jdot*v equals a finite difference of J along the motion;
//  - B_J_leg equals a finite difference of B_p_foot; the per-leg helper
//    legKinematics() agrees with kinematics();
//  - M is symmetric positive definite, h = g at zero velocity, frames agree;
//  - the generated functions allocate nothing (malloc and operator new are
//    interposed in this binary by tests/common/alloc_guard and counted).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cstdlib>
#include <new>

#include "alloc_guard.hpp"
#include "oracle_util.hpp"

namespace wbc::test {
namespace {

class ModelProps : public ::testing::TestWithParam<TestRobot> {};

/// The state advanced by dt along v with v_dot = 0 (base rotates about the
/// fixed W axis W_omega_B, joints at constant rate).
ModelInput advance(const ModelInput& in, double dt) {
  ModelInput o = in;
  const double w = in.W_omega_B.norm();
  const Eigen::AngleAxisd rot(w * dt,
                              w > 0 ? Eigen::Vector3d(in.W_omega_B / w) : Eigen::Vector3d::UnitZ());
  o.W_q_B = (Quat(rot) * in.W_q_B).normalized();
  o.q = in.q + dt * in.qd;
  return o;
}

Mat3x18 footJ(const RobotModel& m, const ModelInput& in, int f) {
  ModelKinematics k;
  ModelDynamics d;
  m.dynamics(in, k, d);
  return d.W_J_foot[f];
}

TEST_P(ModelProps, JdotTimesVMatchesFiniteDifferenceOfJ) {
  const RobotModel& m = *GetParam().model;
  std::mt19937_64 rng(11);
  double worst = 0;
  for (int s = 0; s < 200; ++s) {
    const ModelInput in = randomState(*m.constants, rng);
    ModelKinematics k;
    ModelDynamics d;
    m.dynamics(in, k, d);
    const Vec18 v = velocityOf(in);
    // Richardson-extrapolated central difference: error O(dt^4).
    for (int f = 0; f < kNFeet; ++f) {
      auto cdf = [&](double dt) {
        return Eigen::Matrix<double, 3, 18>(
            (footJ(m, advance(in, dt), f) - footJ(m, advance(in, -dt), f)) / (2 * dt));
      };
      const double h = 1e-4;
      const Mat3x18 Jdot = (4.0 * cdf(h / 2) - cdf(h)) / 3.0;
      const Eigen::Vector3d ref = Jdot * v;
      worst = std::max(worst, (d.W_Jdv_foot[f] - ref).norm() / std::max(ref.norm(), 1.0));
    }
  }
  std::printf("[ %s ] Jdot*v vs finite difference of J: max rel err %.2e\n", GetParam().name,
              worst);
  EXPECT_LT(worst, 1e-8);
}

TEST_P(ModelProps, LegJacobianAndHelperAgreeWithFiniteDifferences) {
  const TestRobot& r = GetParam();
  const RobotModel& m = *r.model;
  std::mt19937_64 rng(12);
  double worst_fd = 0;
  for (int s = 0; s < 200; ++s) {
    const ModelInput in = randomState(*m.constants, rng);
    ModelKinematics k;
    m.kinematics(in, k);
    for (int f = 0; f < kNFeet; ++f) {
      const Vec3 q_leg = in.q.segment<3>(3 * f);
      Vec3 p;
      Mat3 J;
      r.leg(f, q_leg, p, J);
      EXPECT_LT((p - k.B_p_foot[f]).norm(), 1e-15);
      EXPECT_LT((J - k.B_J_leg[f]).norm(), 1e-15);
      EXPECT_LT((k.W_p_foot[f] - k.W_R_B * k.B_p_foot[f]).norm(), 1e-14);
      EXPECT_LT((k.W_p_hip[f] - k.W_R_B * k.B_p_hip[f]).norm(), 1e-14);
      for (int j = 0; j < 3; ++j) {
        const double h = 1e-6;
        Vec3 qp = q_leg, qm = q_leg, pp, pm;
        qp[j] += h;
        qm[j] -= h;
        r.leg(f, qp, pp, J);
        r.leg(f, qm, pm, J);
        worst_fd = std::max(worst_fd, (k.B_J_leg[f].col(j) - (pp - pm) / (2 * h)).norm());
      }
    }
  }
  EXPECT_LT(worst_fd, 1e-8);
}

TEST_P(ModelProps, MassMatrixSymmetricPositiveDefiniteAndGravity) {
  const RobotModel& m = *GetParam().model;
  std::mt19937_64 rng(13);
  for (int s = 0; s < 200; ++s) {
    ModelInput in = randomState(*m.constants, rng);
    ModelKinematics k;
    ModelDynamics d;
    m.dynamics(in, k, d);
    EXPECT_EQ(d.M, d.M.transpose());
    EXPECT_EQ(Eigen::LLT<MatV>(d.M).info(), Eigen::Success);
    EXPECT_NEAR(d.M(0, 0), m.constants->total_mass, 1e-12);
    EXPECT_NEAR(d.g[2], m.constants->total_mass * m.constants->gravity, 1e-9);
    // Angular Jacobian of the base is (0, I, 0) by the velocity convention.
    EXPECT_EQ(Mat3(d.W_J_base_ang.block<3, 3>(0, 3)), Mat3::Identity());
    // At zero velocity h is gravity alone.
    in.qd.setZero();
    in.W_omega_B.setZero();
    ModelDynamics d0;
    m.dynamics(in, k, d0);
    EXPECT_LT((d0.h - d0.g).norm(), 1e-12 * d0.g.norm());
    EXPECT_LT((d0.g - d.g).norm(), 1e-12 * d0.g.norm());
    // Jdot*v vanishes at zero velocity, up to the rounding of the RNEA's -g
    // base-acceleration offset that the generated code removes (~1e-15 m/s^2).
    for (int f = 0; f < kNFeet; ++f) EXPECT_LT(d0.W_Jdv_foot[f].norm(), 1e-13);
  }
}

TEST_P(ModelProps, GeneratedCodeAllocatesNothing) {
  const TestRobot& r = GetParam();
  const RobotModel& m = *r.model;
  std::mt19937_64 rng(14);
  const ModelInput in = randomState(*m.constants, rng);
  ModelKinematics k;
  ModelDynamics d;
  Vec3 p;
  Mat3 J;
  // Sanity of the interposer itself: an allocation while armed is counted.
  long seen = 0;
  {
    wbc::test::CountAllocations counting;
    void* volatile probe = std::malloc(16);
    seen = wbc::test::allocations();
    std::free(probe);
  }
  ASSERT_EQ(seen, 1) << "allocation interposer not active";

  {
    wbc::test::CountAllocations counting;
    for (int s = 0; s < 100; ++s) {
      m.kinematics(in, k);
      m.dynamics(in, k, d);
      r.leg(s % 4, in.q.head<3>(), p, J);
    }
    seen = wbc::test::allocations();
  }
  EXPECT_EQ(seen, 0);
}

INSTANTIATE_TEST_SUITE_P(Robots, ModelProps, ::testing::ValuesIn(testRobots()),
                         [](const ::testing::TestParamInfo<TestRobot>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
}  // namespace wbc::test
