// The whole IKC validation study: 10 subjects × 15 walking tasks × 3 joints, kinetic and
// kinematic, with summaries and statistics (t-tests, type II ANOVA, Tukey–Kramer), on the
// synthetic population generated once outside the timed loop. Target: under 0.5 s on one core.
#include <benchmark/benchmark.h>

#include "legtune/analysis/ikc_report.hpp"
#include "legtune/data/synthetic.hpp"

namespace {

const legtune::data::Dataset& population() {
  static const legtune::data::Dataset data = legtune::data::generate_synthetic_population();
  return data;
}

void BM_IkcWholeStudy(benchmark::State& state) {
  const legtune::data::Dataset& data = population();
  for (auto _ : state) {
    for (legtune::analysis::IkcKind kind : {legtune::analysis::IkcKind::kKinetic, legtune::analysis::IkcKind::kKinematic}) {
      legtune::analysis::IkcSettings settings;
      settings.kind = kind;
      legtune::analysis::IkcReport report = legtune::analysis::analyse_ikc(data, settings);
      benchmark::DoNotOptimize(report);
    }
  }
}
BENCHMARK(BM_IkcWholeStudy)->Unit(benchmark::kMillisecond);

// The parts, to see where the time goes.
void BM_IkcMeansAndRmses(benchmark::State& state) {
  const legtune::data::Dataset& data = population();
  for (auto _ : state) {
    legtune::analysis::IkcStudy study = legtune::analysis::run_ikc_study(data);
    benchmark::DoNotOptimize(study);
  }
}
BENCHMARK(BM_IkcMeansAndRmses)->Unit(benchmark::kMillisecond);

void BM_IkcStatistics(benchmark::State& state) {
  const legtune::analysis::IkcStudy study = legtune::analysis::run_ikc_study(population());
  for (auto _ : state) {
    legtune::analysis::IkcStatistics stats = legtune::analysis::ikc_statistics(study);
    benchmark::DoNotOptimize(stats);
  }
}
BENCHMARK(BM_IkcStatistics)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
