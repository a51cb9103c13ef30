// Fit benchmarks. Targets: one stance QP < 50 µs median; the whole model (15 tasks × 2
// joints stance, both swing models, both sit-stand fits, continuity) < 10 ms on one core.
//   build/test/bench/bench_fit --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// What is timed: BM_SolveAll* time GaitModelFitter::solve_all (every fit plus the continuity step,
// which solve_all runs once) on caches built once before the loop (the per-phase statistics,
// normal matrices, R factors, constraint rows and swing/sit-stand sums: exactly what a tuning
// session keeps), without / with a warm start. BM_BuildCaches times building those caches from a
// dataset already in memory; BM_FitFromData times both, caches and a solve without warm start:
// the whole model from data (reading/generating the data is outside every timing).
#include <benchmark/benchmark.h>

#include <cmath>

#include "legtune/data/synthetic.hpp"
#include "legtune/fit/model_fit.hpp"

namespace {

using namespace legtune;
using namespace legtune::fit;

const data::Dataset& data() {
  static const data::Dataset d = data::generate_synthetic_population();
  return d;
}

/// Level walking at 1.0 m/s (task 7); `joint` selects knee or ankle.
StanceFitCache stance_cache(Joint joint) {
  StanceFitCache c(
      joint, stance_statistics(training_strides(data(), walking_task(1.0, 0.0), joint, {})), {});
  c.solve(false);
  return c;
}

// The QP alone, exactly as the stance fit poses it (15 unknowns, 411 rows: 150 grid rows plus the
// Bernstein rows between grid points), cold.
void BM_StanceQpCold(benchmark::State& state) {
  const StanceFitCache c = stance_cache(state.range(0) ? Joint::kAnkle : Joint::kKnee);
  qp::QpSolver solver;
  qp::QpResult r;
  for (auto _ : state) {
    solver.solve(c.last_problem(), r);
    benchmark::DoNotOptimize(r.x.data());
  }
  state.counters["iterations"] = r.iterations;
  state.counters["rows"] = static_cast<double>(c.last_problem().inequality_rhs.size());
  state.SetLabel(state.range(0) ? "ankle 1.0 m/s 0 deg" : "knee 1.0 m/s 0 deg");
}
BENCHMARK(BM_StanceQpCold)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A whole stance fit (QP + metrics) after a push-off-like torque offset, warm-started.
void BM_StanceRefitAfterTorqueOffset(benchmark::State& state) {
  StanceFitCache c = stance_cache(Joint::kAnkle);
  data::Curve psi[2];
  for (int k = 0; k < psi[0].size(); ++k) {
    const double s = phase_at(static_cast<std::size_t>(k));
    psi[0][k] = -0.2 * std::exp(-std::pow((s - 0.5) / 0.05, 2));
    psi[1][k] = -0.25 * std::exp(-std::pow((s - 0.5) / 0.05, 2));
  }
  int i = 0;
  for (auto _ : state) {
    c.set_torque_offset(psi[i ^= 1]);
    benchmark::DoNotOptimize(c.solve(true).coefficients.stiffness.data());
  }
}
BENCHMARK(BM_StanceRefitAfterTorqueOffset)->Unit(benchmark::kMicrosecond);

void BM_SolveAllNoWarmStart(benchmark::State& state) {
  GaitModelFitter f(data());
  for (auto _ : state) {
    f.solve_all(false);
    benchmark::DoNotOptimize(&f);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SolveAllNoWarmStart)->Unit(benchmark::kMillisecond);

void BM_SolveAllWarm(benchmark::State& state) {
  GaitModelFitter f(data());
  f.solve_all(false);
  for (auto _ : state) {
    f.solve_all(true);
    benchmark::DoNotOptimize(&f);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SolveAllWarm)->Unit(benchmark::kMillisecond);

void BM_FitFromData(benchmark::State& state) {
  for (auto _ : state) {
    GaitModelFitter f(data());
    f.solve_all(false);
    benchmark::DoNotOptimize(&f);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FitFromData)->Unit(benchmark::kMillisecond);

void BM_BuildCaches(benchmark::State& state) {
  for (auto _ : state) {
    GaitModelFitter f(data());
    benchmark::DoNotOptimize(&f);
  }
}
BENCHMARK(BM_BuildCaches)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
