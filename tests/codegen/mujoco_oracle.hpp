// tests/codegen — MuJoCo side of the oracle (shared by the test and the benchmark).
//
// MuJoCo's URDF importer makes a body's joint free only if the URDF says so:
// the test writes a temporary copy with a link named `world` (MuJoCo's world
// body) and a `floating` joint from it to the root link, plus a <mujoco>
// compiler block (keep fixed links as bodies so the feet exist; rebalance
// placeholder inertias that break the triangle inequality, which MuJoCo
// otherwise rejects: they are 1e-6 kg m^2 and change M by ~1e-8 relative).
//
// MuJoCo's free-joint velocity is (world linear velocity of the body origin,
// body-LOCAL angular velocity), so v_mj = T v with T = diag(I, R^T, P):
// J = J_mj T, M = T^T M_mj T, h = T^T h_mj (exact: d/dt(R^T) W_omega = 0).
// MuJoCo stores inertias as principal moments plus a rotation; that costs
// precision on non-diagonal inertias, so M and h are held to 1e-6 relative.
#pragma once

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <filesystem>

#include "oracle_util.hpp"

namespace wbc::test {

struct MjRobot {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::array<int, kNj> qpos_of_joint{}, dof_of_joint{};
  std::array<int, kNFeet> foot_body{};
  int base_body = -1;
  ~MjRobot() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

/// The URDF made loadable by MuJoCo with a free base (see file comment).
inline std::string mujocoUrdf(const TestRobot& robot) {
  std::string xml = stripGeometry(readFile(robot.urdf));
  const size_t end = xml.rfind("</robot>");
  if (end == std::string::npos) throw std::runtime_error("no </robot> in URDF");
  const std::string extra =
      std::string(
          "  <mujoco><compiler discardvisual=\"true\" fusestatic=\"false\" "
          "balanceinertia=\"true\" angle=\"radian\"/></mujoco>\n") +
      "  <link name=\"world\"/>\n  <joint name=\"wbc_free_base\" type=\"floating\">\n" +
      "    <parent link=\"world\"/>\n    <child link=\"" + robot.root_link + "\"/>\n  </joint>\n";
  xml.insert(end, extra);
  return xml;
}

inline void loadMujoco(const TestRobot& robot, MjRobot& r) {
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("wbc_mj_" + std::string(robot.name) + "_" + std::to_string(::getpid()) + ".urdf"))
          .string();
  {
    std::ofstream f(path);
    f << mujocoUrdf(robot);
  }
  char err[1000] = "";
  r.m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  std::filesystem::remove(path);
  if (!r.m) throw std::runtime_error(std::string("MuJoCo cannot load ") + robot.urdf + ": " + err);
  r.d = mj_makeData(r.m);
  if (r.m->nv != kNv) throw std::runtime_error("MuJoCo model does not have 18 dofs");
  const RobotConstants& c = *robot.model->constants;
  for (int i = 0; i < kNj; ++i) {
    const int j = mj_name2id(r.m, mjOBJ_JOINT, c.joint_names[i]);
    if (j < 0) throw std::runtime_error(std::string("MuJoCo: no joint ") + c.joint_names[i]);
    r.qpos_of_joint[i] = r.m->jnt_qposadr[j];
    r.dof_of_joint[i] = r.m->jnt_dofadr[j];
  }
  for (int f = 0; f < kNFeet; ++f) {
    r.foot_body[f] = mj_name2id(r.m, mjOBJ_BODY, c.foot_names[f]);
    if (r.foot_body[f] < 0)
      throw std::runtime_error(std::string("MuJoCo: no body ") + c.foot_names[f]);
  }
  r.base_body = mj_name2id(r.m, mjOBJ_BODY, robot.root_link);
  const int free_joint = r.m->body_jntadr[r.base_body];
  if (free_joint < 0 || r.m->jnt_type[free_joint] != mjJNT_FREE ||
      r.m->jnt_dofadr[free_joint] != 0) {
    throw std::runtime_error("MuJoCo: root link has no free joint at dof 0");
  }
}

inline Mat18 oursToMujoco(const MjRobot& r, const Eigen::Matrix3d& R) {
  Mat18 T = Mat18::Zero();
  T.block<3, 3>(0, 0).setIdentity();
  T.block<3, 3>(3, 3) = R.transpose();
  for (int i = 0; i < kNj; ++i) T(r.dof_of_joint[i], 6 + i) = 1.0;
  return T;
}

using RowMat3x18 = Eigen::Matrix<double, 3, 18, Eigen::RowMajor>;
using RowMat18 = Eigen::Matrix<double, 18, 18, Eigen::RowMajor>;

}  // namespace wbc::test
