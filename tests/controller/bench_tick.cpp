// tests/controller — issue 5, item 7 (a benchmark, not a test): one full
// controller tick (estimation, model, gait, QP build, QP solve, torques) on
// sensor states recorded from a trot.
//
// Recording: the robot in wbc-sim (World + SimHal + wbc::Controller, driven by
// hand, sim_rig.hpp) stands up (1.75 s), stands to 2 s, then trots at 2 Hz with
// vx = 0.3 m/s; every SensorData, OperatorCommand and the resulting
// ActuatorCommand of kRecordTicks ticks is kept. Replay: a fresh, identically
// configured controller is fed the recording from tick 0 (stand-up included,
// untimed) up to kWarmTicks; the ticks from there on (active, trotting) are
// timed one by one with steady_clock, kPasses passes. The replay is checked
// to reproduce the recorded commands bit for bit (so it is the same trot).
//
// Counters: median_us, p99_us, p999_us, max_us, mean_us (wall time of tick();
// on a loaded machine the maximum and the mean include preemptions), the QP's
// active-set iterations per tick (qp_iter_med, qp_iter_max: the deterministic
// measure of the worst-case work), and the
// controller's own per-stage split from telemetry().times (median and mean
// per stage, in us), the fraction of timed ticks that were active + trotting,
// and replay_exact (1 if the replay reproduced the recorded commands).
//
// The *_no_qdd_limits variants replay the same recording with the joint-position-aware
// qdd bounds (addition to eq. 12, wbc.qdd_limit_*) off: the before/after of that change in
// one run (replay_exact 1 there too means the bounds never changed a flat-trot command).
// The *_no_torque_rows variants do the same with the QP's torque rows
// (wbc.torque_limit_fraction, addition to eq. 4/10-12) off.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim_rig.hpp"

namespace wbc::test {
namespace {

constexpr int kRecordTicks = 8000;  ///< 8 s: stand-up, stand, 6 s of trot
constexpr int kWarmTicks = 4000;    ///< replayed untimed first (trot established by then)
constexpr int kPasses = 3;          ///< timed passes over ticks [kWarmTicks, kRecordTicks)

struct Recording {
  std::string error;
  std::vector<hal::SensorData> sensors;
  std::vector<OperatorCommand> commands;
  std::vector<hal::ActuatorCommand> actuation;
  ControllerParams params{};
  const RobotModel* model = nullptr;
};

const Recording& recording(const std::string& robot) {
  static std::map<std::string, std::unique_ptr<Recording>> cache;
  auto& slot = cache[robot];
  if (slot) return *slot;
  slot = std::make_unique<Recording>();
  Recording& r = *slot;
  sim::WorldConfig wc;
  SimRig rig;
  if (!nominalWorldConfig(robot, wc, r.error) || !rig.init(wc, r.error)) return r;
  const sim::Scenario sc = trotScenario(2.0, 0.3, 0.0, 0.0);
  r.sensors.reserve(kRecordTicks);
  r.commands.reserve(kRecordTicks);
  r.actuation.reserve(kRecordTicks);
  for (int k = 0; k < kRecordTicks; ++k) {
    rig.prepare(sc);
    rig.tick();
    r.sensors.push_back(rig.sensors());
    r.commands.push_back(rig.command());
    r.actuation.push_back(rig.actuation());
    rig.advance();
  }
  if (rig.controller().mode() != Mode::kActive) r.error = "the recorded run left active mode";
  r.params = rig.params();
  r.model = &rig.model();
  return r;
}

bool sameCommand(const hal::ActuatorCommand& a, const hal::ActuatorCommand& b) {
  auto eq = [](const VecJ& x, const VecJ& y) {
    return std::memcmp(x.data(), y.data(), sizeof(Scalar) * kNj) == 0;
  };
  return a.mode == b.mode && eq(a.tau_ff, b.tau_ff) && eq(a.q_ref, b.q_ref) &&
         eq(a.qd_ref, b.qd_ref) && eq(a.kp, b.kp) && eq(a.kd, b.kd);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

void BM_ControllerTick(benchmark::State& state, const char* robot, bool qdd_limits,
                       bool torque_rows, bool step_budget = true, int accel_window = -1) {
  const Recording& rec = recording(robot);
  if (!rec.error.empty()) {
    state.SkipWithError(rec.error.c_str());
    return;
  }
  constexpr int kTimed = kRecordTicks - kWarmTicks;
  std::vector<double> wall, qp_iters;
  wall.reserve(static_cast<std::size_t>(kTimed * kPasses));
  qp_iters.reserve(wall.capacity());
  constexpr int kStages = 7;
  const std::array<const char*, kStages> names = {"estimation", "model",   "gait", "qp_build",
                                                  "qp_solve",   "torques", "total"};
  std::array<std::vector<double>, kStages> stage;
  for (auto& v : stage) v.reserve(wall.capacity());
  long trotting = 0, mismatches = 0;

  auto ctrl = std::make_unique<Controller>();
  hal::ActuatorCommand out;
  int k = kRecordTicks;  // forces a (re)start on the first iteration
  for (auto _ : state) {
    if (k == kRecordTicks) {  // fresh controller, untimed replay up to the trot
      ctrl = std::make_unique<Controller>();
      ControllerParams params = rec.params;
      if (!qdd_limits) params.qdd_limit_horizon = 0;
      if (!torque_rows) params.torque_limit_fraction = 0;
      if (!step_budget) params.qp_step_budget = 0;  // unbounded QP (before issue 7's budget)
      // Eq. 18 without / with its inertial term (>= 0 overrides contact_accel_window).
      if (accel_window >= 0) params.contact_accel_window = accel_window;
      if (!ctrl->configure(*rec.model, params, Scalar(0.001))) {
        state.SkipWithError("configure failed");
        return;
      }
      for (k = 0; k < kWarmTicks; ++k) {
        ctrl->tick(rec.sensors[static_cast<std::size_t>(k)],
                   rec.commands[static_cast<std::size_t>(k)], out);
        if (!sameCommand(out, rec.actuation[static_cast<std::size_t>(k)])) ++mismatches;
      }
    }
    const auto i = static_cast<std::size_t>(k);
    const auto t0 = std::chrono::steady_clock::now();
    ctrl->tick(rec.sensors[i], rec.commands[i], out);
    const auto t1 = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    benchmark::DoNotOptimize(out);
    wall.push_back(s * 1e6);
    const ControllerTelemetry& tel = ctrl->telemetry();
    const StageTimes& st = tel.times;
    const std::array<std::int64_t, kStages> ns = {st.estimation, st.model,   st.gait, st.qp_build,
                                                  st.qp_solve,   st.torques, st.total};
    for (int j = 0; j < kStages; ++j)
      stage[static_cast<std::size_t>(j)].push_back(
          static_cast<double>(ns[static_cast<std::size_t>(j)]) * 1e-3);
    qp_iters.push_back(tel.qp.iterations[0] + tel.qp.iterations[1] + tel.qp.iterations[2]);
    if (tel.mode == Mode::kActive && tel.gait == Gait::kTrot) ++trotting;
    if (!sameCommand(out, rec.actuation[i])) ++mismatches;
    ++k;
  }
  state.counters["median_us"] = median(wall);
  state.counters["p99_us"] = quantile(wall, 0.99);
  state.counters["max_us"] = wall.empty() ? 0 : *std::max_element(wall.begin(), wall.end());
  state.counters["mean_us"] = mean(wall);
  state.counters["p999_us"] = quantile(wall, 0.999);
  state.counters["qp_iter_med"] = median(qp_iters);
  state.counters["qp_iter_max"] =
      qp_iters.empty() ? 0 : *std::max_element(qp_iters.begin(), qp_iters.end());
  for (int j = 0; j < kStages; ++j) {
    const auto& v = stage[static_cast<std::size_t>(j)];
    state.counters[std::string(names[static_cast<std::size_t>(j)]) + "_med_us"] = median(v);
    state.counters[std::string(names[static_cast<std::size_t>(j)]) + "_mean_us"] = mean(v);
  }
  state.counters["trot_fraction"] =
      wall.empty() ? 0 : static_cast<double>(trotting) / static_cast<double>(wall.size());
  state.counters["replay_exact"] = mismatches == 0 ? 1 : 0;
}

/// Every variant: wall time of the tick set by the benchmark, one iteration per replayed tick.
void tickSettings(benchmark::internal::Benchmark* b) {
  b->UseManualTime()
      ->Unit(benchmark::kMicrosecond)
      ->Iterations((kRecordTicks - kWarmTicks) * kPasses);
}

BENCHMARK_CAPTURE(BM_ControllerTick, hyq, "hyq", true, true)->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, hyq_no_qdd_limits, "hyq", false, true)->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, hyq_paper_eq18, "hyq", true, true, true, 0)
    ->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, hyq_no_torque_rows, "hyq", true, false)->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, hyq_unbounded_qp, "hyq", true, true, false)
    ->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, anymal, "anymal", true, true)->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, anymal_no_qdd_limits, "anymal", false, true)
    ->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, anymal_no_torque_rows, "anymal", true, false)
    ->Apply(tickSettings);
BENCHMARK_CAPTURE(BM_ControllerTick, anymal_unbounded_qp, "anymal", true, true, false)
    ->Apply(tickSettings);

}  // namespace
}  // namespace wbc::test

BENCHMARK_MAIN();
