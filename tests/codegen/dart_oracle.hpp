// tests/codegen — DART side of the oracle (shared by the test and the benchmark).
//
// DART loads the URDF (geometry stripped) with a FLOATING root joint. Its
// generalized velocity is the base body twist (B_omega, B_v) followed by the
// joints in its own order, so with T mapping ours to DART's,
//   v_dart = T v,  T = [[0, R^T, 0], [R^T, 0, 0], [0, 0, P]],
// J = J_dart T, M = T^T M_dart T, h = T^T h_dart (exact since the base linear
// velocity is zero: d/dt(T) v = 0).
#pragma once

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>
#include <filesystem>

#include "oracle_util.hpp"

namespace wbc::test {

struct DartRobot {
  dart::dynamics::SkeletonPtr skel;
  std::array<int, kNj> dof_of_joint{};  // our joint i -> DART dof index
  std::array<dart::dynamics::BodyNode*, kNFeet> feet{};
  int ndofs = 0;
};

inline DartRobot loadDart(const TestRobot& robot) {
  DartRobot d;
  // Default root joint: FLOATING. A link without <inertial> has zero mass in
  // URDF; DART's default would be 1 kg with unit inertia.
  dart::utils::DartLoader::Options opt;
  opt.mDefaultRootJointType = dart::utils::DartLoader::RootJointType::FLOATING;
  opt.mDefaultInertia =
      dart::dynamics::Inertia(0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
  dart::utils::DartLoader loader(opt);
  const std::string xml = stripGeometry(readFile(robot.urdf));
  const std::string base_uri =
      "file://" + std::filesystem::path(robot.urdf).parent_path().string() + "/";
  d.skel = loader.parseSkeletonString(xml, dart::common::Uri(base_uri));
  if (!d.skel) throw std::runtime_error(std::string("DART cannot load ") + robot.urdf);
  d.skel->setGravity(Eigen::Vector3d(0, 0, -robot.model->constants->gravity));
  d.ndofs = static_cast<int>(d.skel->getNumDofs());
  if (d.ndofs != kNv) throw std::runtime_error("DART model does not have 18 dofs");
  if (dynamic_cast<dart::dynamics::FreeJoint*>(d.skel->getRootJoint()) == nullptr) {
    throw std::runtime_error("DART root joint is not a FreeJoint");
  }
  const RobotConstants& c = *robot.model->constants;
  for (int i = 0; i < kNj; ++i) {
    auto* j = d.skel->getJoint(c.joint_names[i]);
    if (j == nullptr) throw std::runtime_error(std::string("DART: no joint ") + c.joint_names[i]);
    d.dof_of_joint[i] = static_cast<int>(j->getIndexInSkeleton(0));
  }
  for (int f = 0; f < kNFeet; ++f) {
    d.feet[f] = d.skel->getBodyNode(c.foot_names[f]);
    if (d.feet[f] == nullptr)
      throw std::runtime_error(std::string("DART: no body ") + c.foot_names[f]);
  }
  return d;
}

/// T with v_dart = T v (see file comment).
inline Mat18 oursToDart(const DartRobot& d, const Eigen::Matrix3d& R) {
  Mat18 T = Mat18::Zero();
  T.block<3, 3>(0, 3) = R.transpose();  // DART angular (body) <- our W angular
  T.block<3, 3>(3, 0) = R.transpose();  // DART linear (body) <- our W linear
  for (int i = 0; i < kNj; ++i) T(d.dof_of_joint[i], 6 + i) = 1.0;
  return T;
}

inline void setDartState(DartRobot& d, const ModelInput& in) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = in.W_q_B.toRotationMatrix();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(d.ndofs);
  q.head<6>() = dart::dynamics::FreeJoint::convertToPositions(X);
  const Mat18 T = oursToDart(d, X.linear());
  const Vec18 v = T * velocityOf(in);
  for (int i = 0; i < kNj; ++i) q(d.dof_of_joint[i]) = in.q[i];
  d.skel->setPositions(q);
  d.skel->setVelocities(v);
  d.skel->setAccelerations(Eigen::VectorXd::Zero(d.ndofs));
}

}  // namespace wbc::test
