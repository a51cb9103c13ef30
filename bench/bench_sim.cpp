// The virtual leg (src/sim): every trained task × both benches × baseline and tuned packages, the
// figure that lets it run on every Generate (target: < 100 ms on one core).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "../tests/unit/sim/sim_packages.hpp"
#include "legtune/data/load.hpp"
#include "legtune/sim/simulation.hpp"

namespace {

using namespace legtune;

struct Fixture {
  std::vector<sim::TaskStride> strides;
  std::unique_ptr<sim::VirtualLeg> baseline, tuned;
  Fixture() {
    const data::Dataset data = data::load_dataset("synthetic");
    tuning::TuningSession session(data);
    const std::filesystem::path dir = test::fresh_sim_dir("bench");
    const auto base = test::export_sim_package(session.model(), dir, "baseline");
    tuning::ClinicalParameters p;
    p.swing_knee_flexion_deg = 10.0;
    p.stance_flexion_resistance_pct = 50.0;
    session.apply(p);
    const auto tuned_dir = test::export_sim_package(session.model(), dir, "tuned");
    const sim::LegPlant plant = sim::LegPlant::open_source_leg();
    baseline = std::make_unique<sim::VirtualLeg>(plant, base);
    tuned = std::make_unique<sim::VirtualLeg>(plant, tuned_dir);
    for (const Task& t : data.walking_tasks()) strides.push_back(sim::mean_task_stride(data, t));
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_AllTasksBothBenchesBaselineAndTuned(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    const sim::SimulationReport a = sim::simulate(*f.baseline, f.strides, sim::Bench::kBoth);
    const sim::SimulationReport b = sim::simulate(*f.tuned, f.strides, sim::Bench::kBoth);
    benchmark::DoNotOptimize(a.tasks.data());
    benchmark::DoNotOptimize(b.tasks.data());
  }
  state.counters["tasks"] = static_cast<double>(f.strides.size());
}
BENCHMARK(BM_AllTasksBothBenchesBaselineAndTuned)->Unit(benchmark::kMillisecond);

void BM_SwingBenchOneTask(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(f.baseline->swing(f.strides[7]));
}
BENCHMARK(BM_SwingBenchOneTask)->Unit(benchmark::kMillisecond);

void BM_StanceBenchOneTask(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(f.baseline->stance(f.strides[7]));
}
BENCHMARK(BM_StanceBenchOneTask)->Unit(benchmark::kMillisecond);

/// The strides are data: built once per data set (the server keeps them with its baseline).
void BM_TaskStridesFromData(benchmark::State& state) {
  const data::Dataset data = data::load_dataset("synthetic");
  for (auto _ : state) {
    for (const Task& t : data.walking_tasks())
      benchmark::DoNotOptimize(sim::mean_task_stride(data, t));
  }
}
BENCHMARK(BM_TaskStridesFromData)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
