// Benchmark: the model bundle the controller needs every tick
//   4 foot positions, 4 foot Jacobians (3x18, W), 4 Jdot*v, M (18x18), h (18)
// computed by the generated code, by MuJoCo 2.2.2 and by DART 6.12 on the
// same URDF and the same states, in the same run (see README.md, Performance).
//
// MuJoCo: mj_kinematics + mj_comPos + mj_crb + mj_fullM (dense M, as ours) +
// mj_comVel + mj_rne(flg_acc = 0) + mj_jac at each foot. MuJoCo 2.2.2 has no
// Jdot*v call; the bundle measured for it omits Jdot*v (in MuJoCo's favour).
// DART: setPositions/Velocities + getMassMatrix + getCoriolisAndGravityForces
// + per foot world position, full linear Jacobian and classical acceleration
// at zero generalized acceleration (= Jdot*v).
// Ours: dynamics(), which also fills g, hip positions, W_R_B and leg Jacobians.
#include <benchmark/benchmark.h>

#include "dart_oracle.hpp"
#include "mujoco_oracle.hpp"

namespace wbc::test {
namespace {

constexpr int kNumStates = 64;  // cycled, so that nothing is constant-folded

std::vector<ModelInput> states(const TestRobot& r) {
  std::mt19937_64 rng(99);
  std::vector<ModelInput> s;
  for (int i = 0; i < kNumStates; ++i) s.push_back(randomState(*r.model->constants, rng));
  return s;
}

void BM_Generated(benchmark::State& st, TestRobot r) {
  const std::vector<ModelInput> s = states(r);
  ModelKinematics kin;
  ModelDynamics dyn;
  size_t i = 0;
  for (auto _ : st) {
    const ModelInput& in = s[i++ % kNumStates];
    r.model->dynamics(in, kin, dyn);
    benchmark::DoNotOptimize(&kin);
    benchmark::DoNotOptimize(&dyn);
    benchmark::ClobberMemory();
  }
}

void BM_MuJoCo(benchmark::State& st, TestRobot r) {
  const std::vector<ModelInput> s = states(r);
  MjRobot mj;
  loadMujoco(r, mj);
  std::vector<double> M(kNv * kNv), h(kNv), jac(3 * kNv * kNFeet);
  size_t i = 0;
  for (auto _ : st) {
    const ModelInput& in = s[i++ % kNumStates];
    mjData* d = mj.d;
    d->qpos[3] = in.W_q_B.w();
    d->qpos[4] = in.W_q_B.x();
    d->qpos[5] = in.W_q_B.y();
    d->qpos[6] = in.W_q_B.z();
    for (int j = 0; j < kNj; ++j) {
      d->qpos[mj.qpos_of_joint[j]] = in.q[j];
      d->qvel[mj.dof_of_joint[j]] = in.qd[j];
    }
    // Angular velocity in MuJoCo's body-local convention (conversion is part
    // of using it with W-axis inputs).
    const Eigen::Vector3d w_local = in.W_q_B.toRotationMatrix().transpose() * in.W_omega_B;
    d->qvel[3] = w_local.x();
    d->qvel[4] = w_local.y();
    d->qvel[5] = w_local.z();
    mj_kinematics(mj.m, d);
    mj_comPos(mj.m, d);
    mj_crb(mj.m, d);
    mj_fullM(mj.m, M.data(), d->qM);
    mj_comVel(mj.m, d);
    mj_rne(mj.m, d, 0, h.data());
    for (int f = 0; f < kNFeet; ++f) {
      mj_jac(mj.m, d, jac.data() + 3 * kNv * f, nullptr, d->xpos + 3 * mj.foot_body[f],
             mj.foot_body[f]);
    }
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(h.data());
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}

void BM_DART(benchmark::State& st, TestRobot r) {
  const std::vector<ModelInput> s = states(r);
  DartRobot d = loadDart(r);
  size_t i = 0;
  for (auto _ : st) {
    const ModelInput& in = s[i++ % kNumStates];
    setDartState(d, in);
    const Eigen::MatrixXd& M = d.skel->getMassMatrix();
    const Eigen::VectorXd& h = d.skel->getCoriolisAndGravityForces();
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(h.data());
    for (int f = 0; f < kNFeet; ++f) {
      Eigen::Vector3d p = d.feet[f]->getWorldTransform().translation();
      auto J = d.skel->getLinearJacobian(d.feet[f], Eigen::Vector3d::Zero());
      Eigen::Vector3d a = d.feet[f]->getLinearAcceleration(Eigen::Vector3d::Zero());
      benchmark::DoNotOptimize(p.data());
      benchmark::DoNotOptimize(J.data());
      benchmark::DoNotOptimize(a.data());
    }
    benchmark::ClobberMemory();
  }
}

}  // namespace
}  // namespace wbc::test

int main(int argc, char** argv) {
  for (const wbc::test::TestRobot& r : wbc::test::testRobots()) {
    const std::string n = r.name;
    benchmark::RegisterBenchmark(("bundle/generated/" + n).c_str(), wbc::test::BM_Generated, r);
    benchmark::RegisterBenchmark(("bundle/mujoco/" + n).c_str(), wbc::test::BM_MuJoCo, r);
    benchmark::RegisterBenchmark(("bundle/dart/" + n).c_str(), wbc::test::BM_DART, r);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
