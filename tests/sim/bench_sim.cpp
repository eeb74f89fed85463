// tests/sim — speed of the simulator: simulated seconds per wall second for
// HyQ standing (world + SimHal + stand controller, 1 kHz control, 1 ms physics).
#include <benchmark/benchmark.h>

#include <sstream>

#include "runner.hpp"

namespace {

void BM_HyqStandRealtimeFactor(benchmark::State& state) {
  wbc::sim::RunConfig c;
  c.world.robot = "hyq";
  c.controller = "stand";
  c.duration = 5.0;
  c.progress = false;
  c.scenario.events.push_back({0.0, wbc::OperatorCommand{}});
  double sim = 0;
  for (auto _ : state) {
    std::ostringstream out, err;
    const wbc::sim::RunSummary s = wbc::sim::runSim(c, out, err);
    if (s.exit_code != 0) state.SkipWithError("run failed");
    sim += s.sim_time;
  }
  // Rate counter: simulated seconds per wall second (the real-time factor).
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HyqStandRealtimeFactor)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
