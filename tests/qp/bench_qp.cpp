// tests/qp — Google Benchmark of the QP solver on S1-shaped instances (paper eq. 15),
// side by side with ALGLIB's DENSE-IPM in the same run.
//
// Each benchmark walks a smoothly varying 1000-tick (1 kHz) sequence in order: trot
// (diagonal pairs, 2 Hz, 20 ms four-feet phases at every switch) or four-feet stand.
// "warm" keeps the workspace along the sequence (as the controller does); "cold" resets
// it before every solve. Counters: median / p99 over all solves, worst = median over
// passes of each 1000-instance pass's maximum, worst_any = the single largest,
// worst_instance = max over instances of the fastest of its passes (the instance's own
// cost without preemption by other processes on the shared machine), max_iter, non_optimal.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "qp/qp_shapes.hpp"
#include "qp_test_util.hpp"

namespace {

using namespace wbc::qp;
using Clock = std::chrono::steady_clock;

struct Sequence {
  std::vector<io::DenseQp> dense;
  std::vector<S1Problem> problems;
  std::vector<double> objective;  // ours, warm, for the ALGLIB comparison
};

// model: 0 = self-contained HyQ-like generator, 1 = generated HyQ model (if built).
const Sequence& sequence(bool trot, int model = 0) {
  static Sequence seq[2][2];
  Sequence& s = seq[model][trot ? 1 : 0];
  if (s.dense.empty()) {
#ifdef WBC_QP_HAVE_HYQ
    s.dense = model == 1 ? test::s1SequenceHyq(trot, 1000, 1) : test::s1Sequence(trot, 1000, 1);
#else
    s.dense = test::s1Sequence(trot, 1000, 1);
#endif
    s.problems.resize(s.dense.size());
    static S1Workspace ws;
    static S1Result res;
    for (size_t k = 0; k < s.dense.size(); ++k) {
      io::toProblem(s.dense[k], s.problems[k]);
      solve(s.problems[k], Settings{}, ws, res);
      s.objective.push_back(res.objective);
    }
  }
  return s;
}

void report(benchmark::State& st, std::vector<double>& t_us, int max_iter, int non_optimal,
            size_t pass) {
  if (t_us.empty()) return;
  std::vector<double> worst_per_pass;
  for (size_t b = 0; b + pass <= t_us.size(); b += pass)
    worst_per_pass.push_back(*std::max_element(t_us.begin() + b, t_us.begin() + b + pass));
  std::vector<double> s = t_us;
  std::sort(s.begin(), s.end());
  std::sort(worst_per_pass.begin(), worst_per_pass.end());
  st.counters["median_us"] = s[s.size() / 2];
  st.counters["p99_us"] = s[s.size() * 99 / 100];
  st.counters["worst_us"] =
      worst_per_pass.empty() ? s.back() : worst_per_pass[worst_per_pass.size() / 2];
  st.counters["worst_any_us"] = s.back();
  // Per instance: fastest of its passes; then the slowest instance. Removes preemption by
  // other processes (the dev machine is shared) but keeps every instance's own cost.
  if (t_us.size() >= 2 * pass) {
    double worst_instance = 0;
    for (size_t i = 0; i < pass; ++i) {
      double best = t_us[i];
      for (size_t b = i; b < t_us.size(); b += pass) best = std::min(best, t_us[b]);
      worst_instance = std::max(worst_instance, best);
    }
    st.counters["worst_instance_us"] = worst_instance;
  }
  st.counters["max_iter"] = max_iter;
  st.counters["non_optimal"] = non_optimal;
}

void BM_Wbcqp(benchmark::State& st, bool trot, bool warm, int model = 0) {
  const Sequence& seq = sequence(trot, model);
  static S1Workspace ws;
  static S1Result res;
  resetWorkspace(ws);
  Settings set;
  set.warm_start = warm;
  std::vector<double> t_us;
  t_us.reserve(static_cast<size_t>(st.max_iterations));
  int max_iter = 0, non_optimal = 0;
  size_t k = 0;
  for (auto _ : st) {
    if (!warm) resetWorkspace(ws);
    const auto t0 = Clock::now();
    solve(seq.problems[k], set, ws, res);
    const auto t1 = Clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    st.SetIterationTime(us * 1e-6);
    t_us.push_back(us);
    max_iter = std::max(max_iter, res.iterations);
    non_optimal += res.status != Status::kOptimal;
    if (++k == seq.problems.size()) k = 0;
  }
  report(st, t_us, max_iter, non_optimal, seq.problems.size());
}

// Only f changes (same H, same fixed set): the factorisation is reused.
void BM_WbcqpFOnly(benchmark::State& st, bool reuse) {
  const Sequence& seq = sequence(false);
  static S1Problem p;
  p = seq.problems[0];
  const S1Problem::VecN f0 = p.f;
  static S1Workspace ws;
  static S1Result res;
  resetWorkspace(ws);
  Settings set;
  set.reuse_factorization = reuse;
  std::vector<double> t_us;
  int max_iter = 0, non_optimal = 0, k = 0;
  for (auto _ : st) {
    for (int i = 0; i < 18; ++i) p.f(i) = f0(i) * (1.0 + 0.05 * std::sin(0.01 * k + i));
    const auto t0 = Clock::now();
    solve(p, set, ws, res);
    const auto t1 = Clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    st.SetIterationTime(us * 1e-6);
    t_us.push_back(us);
    max_iter = std::max(max_iter, res.iterations);
    non_optimal += res.status != Status::kOptimal;
    ++k;
  }
  report(st, t_us, max_iter, non_optimal, 1000);
}

void BM_Alglib(benchmark::State& st, bool trot, int model = 0) {
  const Sequence& seq = sequence(trot, model);
  std::vector<double> t_us;
  int failed = 0;
  double worst_rel = 0;
  size_t k = 0;
  for (auto _ : st) {
    const auto t0 = Clock::now();
    const test::AlglibResult r = test::solveAlglib(seq.dense[k], "ipm", 1e-9);
    const auto t1 = Clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    st.SetIterationTime(us * 1e-6);
    t_us.push_back(us);
    failed += !r.ok;
    worst_rel = std::max(worst_rel, std::fabs(r.objective - seq.objective[k]) /
                                        std::max(1.0, std::fabs(seq.objective[k])));
    if (++k == seq.dense.size()) k = 0;
  }
  report(st, t_us, 0, failed, seq.dense.size());
  st.counters["rel_obj_diff_max"] = worst_rel;
}

}  // namespace

BENCHMARK_CAPTURE(BM_Wbcqp, trot_warm, true, true)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Wbcqp, trot_cold, true, false)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Wbcqp, stand_warm, false, true)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Wbcqp, stand_cold, false, false)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WbcqpFOnly, refactor, false)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WbcqpFOnly, reuse_factorization, true)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Alglib, trot_dense_ipm, true)
    ->UseManualTime()
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Alglib, stand_dense_ipm, false)
    ->UseManualTime()
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);

#ifdef WBC_QP_HAVE_HYQ
BENCHMARK_CAPTURE(BM_Wbcqp, hyq_trot_warm, true, true, 1)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Wbcqp, hyq_trot_cold, true, false, 1)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Wbcqp, hyq_stand_warm, false, true, 1)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Wbcqp, hyq_stand_cold, false, false, 1)
    ->UseManualTime()
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Alglib, hyq_trot_dense_ipm, true, 1)
    ->UseManualTime()
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Alglib, hyq_stand_dense_ipm, false, 1)
    ->UseManualTime()
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);
#endif

BENCHMARK_MAIN();
