// tests/qp — S1 instances from the generated HyQ model (wbc_model_hyq, robots/hyq) at
// perturbed nominal states along the same 1 kHz trot / stand schedules. The cost and
// constraints are assembled exactly as in s1_generator.cpp (assembleS1).
#include <cmath>

#include "qp_test_util.hpp"
#include "wbc_model_hyq.hpp"

namespace wbc::qp::test {

io::DenseQp s1QpHyq(std::mt19937_64& rng, const S1State& s, S1Tasks* tasks) {
  std::normal_distribution<double> N01(0, 1);
  const double t = s.t;
  ModelInput in;
  // Nominal "X" posture (front knees back, hind knees forward), swinging legs and a
  // small body sway; rates consistent in magnitude with a 2 Hz trot.
  in.W_q_B = Quat(
      Eigen::AngleAxis<Scalar>(Scalar(0.05 * std::sin(2 * M_PI * 0.7 * t)), Vec3::UnitX()) *
      Eigen::AngleAxis<Scalar>(Scalar(0.04 * std::sin(2 * M_PI * 0.5 * t + 0.3)), Vec3::UnitY()));
  for (int leg = 0; leg < 4; ++leg) {
    const double front = leg < 2 ? 1.0 : -1.0;
    const double ph = 2 * M_PI * 2.0 * t + (leg == 0 || leg == 3 ? 0 : M_PI);
    const bool swing = !s.stance[leg];
    in.q(3 * leg + 0) = Scalar(0.05 * std::sin(ph));
    in.q(3 * leg + 1) = Scalar(front * (0.75 + (swing ? 0.25 : 0.05) * std::sin(ph)));
    in.q(3 * leg + 2) = Scalar(-front * (1.5 + (swing ? 0.3 : 0.05) * std::cos(ph)));
    in.qd(3 * leg + 0) = Scalar(0.05 * 2 * M_PI * 2.0 * std::cos(ph));
    in.qd(3 * leg + 1) = Scalar(front * (swing ? 0.25 : 0.05) * 2 * M_PI * 2.0 * std::cos(ph));
    in.qd(3 * leg + 2) = Scalar(front * (swing ? 0.3 : 0.05) * 2 * M_PI * 2.0 * std::sin(ph));
  }
  in.W_omega_B = Vec3(Scalar(0.05 * 2 * M_PI * 0.7 * std::cos(2 * M_PI * 0.7 * t)),
                      Scalar(0.04 * 2 * M_PI * 0.5 * std::cos(2 * M_PI * 0.5 * t + 0.3)), 0);
  ModelKinematics kin;
  ModelDynamics dyn;
  gen::hyq::dynamics(in, kin, dyn);
  const Eigen::Matrix<double, 18, 18> M = dyn.M.cast<double>();
  const Eigen::Matrix<double, 18, 1> h = dyn.h.cast<double>();
  std::array<Eigen::Matrix<double, 3, 18>, 4> Jc;
  std::array<Eigen::Vector3d, 4> Jdv;
  for (int leg = 0; leg < 4; ++leg) {
    Jc[leg] = dyn.W_J_foot[leg].cast<double>();
    Jdv[leg] =
        dyn.W_Jdv_foot[leg].cast<double>() + 0.01 * Eigen::Vector3d(N01(rng), N01(rng), N01(rng));
  }
  const Eigen::Matrix<double, 3, 18> Ja = dyn.W_J_base_ang.cast<double>();
  return assembleS1(M, h, Jc, Ja, Jdv, s, rng, tasks);
}

std::vector<io::DenseQp> s1SequenceHyq(bool trot, int ticks, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<io::DenseQp> seq;
  seq.reserve(ticks);
  for (int k = 0; k < ticks; ++k) {
    seq.push_back(s1QpHyq(rng, s1Schedule(trot, k)));
    seq.back().name = std::string(trot ? "hyq_trot" : "hyq_stand") + "_" + std::to_string(k);
  }
  return seq;
}

}  // namespace wbc::qp::test
