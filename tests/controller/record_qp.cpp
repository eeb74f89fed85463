// tests/controller — host program: records S1 QP instances from a simulated HyQ trot
// (the controller's own problems) into tests/data/qp, with the expected status and the
// objective of an independent solver (ALGLIB), for the solver tests and wbc-qp.
// Usage: record_qp OUTDIR
#include <cstdio>
#include <string>

#include "qp/io/qp_io.hpp"
#include "qp_test_util.hpp"
#include "sim_rig.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: record_qp OUTDIR\n");
    return 2;
  }
  const std::string out = argv[1];
  wbc::sim::WorldConfig cfg;
  std::string err;
  if (!wbc::test::nominalWorldConfig("hyq", cfg, err)) {
    std::fprintf(stderr, "record_qp: %s\n", err.c_str());
    return 2;
  }
  wbc::test::SimRig rig;
  if (!rig.init(cfg, err)) {
    std::fprintf(stderr, "record_qp: %s\n", err.c_str());
    return 2;
  }
  wbc::sim::Scenario sc;
  wbc::sim::CommandEvent e0;
  e0.cmd.gait = wbc::Gait::kStand;
  sc.events.push_back(e0);
  wbc::sim::CommandEvent e1;
  e1.t = 2;
  e1.cmd.gait = wbc::Gait::kTrot;
  e1.cmd.vx = 0.3;
  sc.events.push_back(e1);
  int saved = 0;
  int prev_stance = 4;
  for (int k = 0; k < 6000 && saved < 4; ++k) {
    rig.step(sc);
    const auto& tel = rig.controller().telemetry();
    if (tel.mode != wbc::Mode::kActive || k < 4000) continue;
    const int n_stance = tel.stance[0] + tel.stance[1] + tel.stance[2] + tel.stance[3];
    // A two-feet trot stance, a four-feet instant, and the tick after each switch.
    const bool take = (n_stance != prev_stance) || (saved == 0 && n_stance == 2);
    prev_stance = n_stance;
    if (!take) continue;
    wbc::qp::io::DenseQp qp = wbc::qp::io::fromProblem(rig.controller().stack().s1Problem(), 30);
    const auto ref = wbc::qp::test::solveAlglib(qp, "ipm", 1e-12);
    if (!ref.ok) continue;
    qp.name = "hyq_trot_recorded_" + std::to_string(k) + "_stance" + std::to_string(n_stance);
    qp.expect_status = "optimal";
    qp.expect_objective = ref.objective;
    const std::string path = out + "/" + qp.name + ".qp";
    if (!wbc::qp::io::saveQp(path, qp, err)) {
      std::fprintf(stderr, "record_qp: %s\n", err.c_str());
      return 3;
    }
    std::printf("wrote %s (objective %.10g)\n", path.c_str(), ref.objective);
    ++saved;
  }
  return saved > 0 ? 0 : 1;
}
