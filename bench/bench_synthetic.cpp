// Generating the whole embedded synthetic population (10 subjects × 15 walking tasks ×
// ~30 strides, plus 2 × 15 sit-stand repetitions each) takes well under a second.

#include <benchmark/benchmark.h>

#include "legtune/data/synthetic.hpp"

namespace {

void BM_GenerateSyntheticPopulation(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(legtune::data::generate_synthetic_population());
  }
}

}  // namespace

BENCHMARK(BM_GenerateSyntheticPopulation)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
