// firmware/app/timing — wbc-qp-sequence: the S1 QPs of a recorded sensor log, re-solved by
// the solver alone (issue 7: how a solver change moves iterations and instructions on the
// controller's own problem sequence, warm starts included).
//
// Room: host/dev tool (allocates freely; never on the robot's tick path). It replays LOG
// through a Controller exactly as wbc-timing does, keeps a copy of every S1 problem the
// tick built, then solves that sequence again with a fresh workspace (warm-started from
// solve to solve, as in the controller) and prints: solves, optimal count, total QP
// iterations, the sum of the objectives (to compare two solver versions on identical
// problems), the heaviest ticks by iterations, and every non-optimal solve.
// --callgrind-tick K collects only the solve of tick K (run under valgrind
// --tool=callgrind --instr-atstart=no --collect-atstart=no): the solver's instructions,
// without the rest of the tick that scripts/tick_instructions.sh counts.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/params_yaml.hpp"
#include "app/sensor_log.hpp"
#include "app/timing/callgrind.hpp"
#include "controller/controller.hpp"
#include "qp/qp_shapes.hpp"
#include "registry.hpp"

namespace {

using namespace wbc;

int usage(const char* msg) {
  std::fprintf(stderr,
               "wbc-qp-sequence: %s\n"
               "usage: wbc-qp-sequence LOG [--params FILE] [--budget STEPS] [--cold] [--top N]\n"
               "                       [--callgrind-tick K]\n"
               "  LOG      a sensor log of wbc-sim --record-sensors (S1 controller)\n"
               "  --params the params file (default: the path in the log header)\n"
               "  --budget qp::Settings::step_budget for the re-solve (default 0 = unbounded)\n"
               "  --cold   no warm start between solves\n"
               "exit: 0 every solve optimal or budget_reached, 1 some other status, 2 bad input\n",
               msg);
  return 2;
}

bool parseInt(const char* s, long& out) {
  char* end = nullptr;
  out = std::strtol(s, &end, 10);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  std::string log_path, params_path;
  long budget = 0, top = 12, callgrind_tick = -1;
  bool cold = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--params" && has_value) {
      params_path = argv[++i];
    } else if (a == "--budget" && has_value) {
      if (!parseInt(argv[++i], budget) || budget < 0)
        return usage("--budget needs an integer >= 0");
    } else if (a == "--top" && has_value) {
      if (!parseInt(argv[++i], top) || top < 0) return usage("--top needs an integer >= 0");
    } else if (a == "--callgrind-tick" && has_value) {
      if (!parseInt(argv[++i], callgrind_tick) || callgrind_tick < 0)
        return usage("--callgrind-tick needs a tick index >= 0");
    } else if (a == "--cold") {
      cold = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown or incomplete option '" + a + "'").c_str());
    } else if (log_path.empty()) {
      log_path = a;
    } else {
      return usage("more than one LOG");
    }
  }
  if (log_path.empty()) return usage("no LOG given");
  app::SensorLog log;
  std::string err;
  if (!app::readSensorLog(log_path, log, err)) {
    std::fprintf(stderr, "wbc-qp-sequence: %s\n", err.c_str());
    return 2;
  }
  if (log.header.use_s3) {
    std::fprintf(stderr, "wbc-qp-sequence: '%s' was recorded with S3; only S1 is re-solved\n",
                 log_path.c_str());
    return 2;
  }
  if (params_path.empty()) params_path = log.header.params_file;
  ControllerParams params{};
  const app::ParamsLoadResult pr = app::loadParams(params_path, params);
  if (!pr.ok) {
    std::fprintf(stderr, "wbc-qp-sequence: %s\n", pr.error.c_str());
    return 2;
  }
  const RobotModel* model = findRobotModel(log.header.robot.c_str());
  if (model == nullptr || model->constants == nullptr) {
    std::fprintf(stderr, "wbc-qp-sequence: robot '%s' of '%s' is not compiled into this build\n",
                 log.header.robot.c_str(), log_path.c_str());
    return 2;
  }
  auto ctrl = std::make_unique<Controller>();
  if (!ctrl->configure(*model, params, static_cast<Scalar>(log.header.dt_s))) {
    std::fprintf(stderr, "wbc-qp-sequence: Controller::configure rejected '%s'\n",
                 params_path.c_str());
    return 2;
  }
  // 1. Replay: every S1 problem the tick solved (eq. 4 eliminated, base_elimination.hpp;
  // copied after the tick).
  std::vector<long> ticks;
  std::vector<qp::S1rProblem> problems;
  hal::ActuatorCommand out;
  for (std::size_t k = 0; k < log.records.size(); ++k) {
    const auto& r = log.records[k];
    ctrl->tick(r.sensors, r.command, out);
    if (ctrl->telemetry().qp.levels != 1) continue;  // no whole-body solve this tick
    ticks.push_back(static_cast<long>(k));
    problems.push_back(ctrl->stack().s1SolvedProblem());
  }
  // 2. The sequence again, the solver alone.
  auto ws = std::make_unique<qp::S1rWorkspace>();
  auto res = std::make_unique<qp::S1rResult>();
  qp::Settings settings;
  settings.step_budget = static_cast<int>(budget);
  settings.warm_start = !cold;
  std::vector<std::pair<int, long>> by_iterations;
  long total_iterations = 0, n_optimal = 0, n_budget = 0, n_other = 0;
  double objective_sum = 0;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const bool collect = ticks[i] == callgrind_tick;
    if (collect) timing::callgrindBegin();
    const qp::Status st = qp::solve(problems[i], settings, *ws, *res);
    if (collect) timing::callgrindEnd();
    if (collect)
      std::printf("tick %ld: %s, %d iterations, %d active\n", ticks[i], qp::statusName(st),
                  res->iterations, res->n_active);
    by_iterations.emplace_back(res->iterations, ticks[i]);
    total_iterations += res->iterations;
    objective_sum += res->objective;
    if (st == qp::Status::kOptimal) {
      ++n_optimal;
    } else if (st == qp::Status::kBudgetReached) {
      ++n_budget;
    } else {
      ++n_other;
      std::printf("tick %ld: %s after %d iterations (%s; primal %.3g dual %.3g)\n", ticks[i],
                  qp::statusName(st), res->iterations, res->message, res->primal_residual,
                  res->dual_residual);
    }
  }
  std::sort(by_iterations.rbegin(), by_iterations.rend());
  std::printf(
      "%s: %zu S1 solves (budget %ld, %s): %ld optimal, %ld budget_reached, %ld other; "
      "%ld iterations; objective sum %.10e\n",
      log_path.c_str(), problems.size(), budget, cold ? "cold" : "warm-started", n_optimal,
      n_budget, n_other, total_iterations, objective_sum);
  std::printf("heaviest ticks (tick:iterations):");
  for (long i = 0; i < top && i < static_cast<long>(by_iterations.size()); ++i)
    std::printf(" %ld:%d", by_iterations[static_cast<std::size_t>(i)].second,
                by_iterations[static_cast<std::size_t>(i)].first);
  std::printf("\n");
  return n_other == 0 ? 0 : 1;
}
