// Target: a one-parameter change regenerates the model in under 3 ms on one core. Timed: apply()
// of a TuningSession — adjusting the training set or constraints, re-solving the affected fits
// cold (one parameter set, one model), the calibration solves of push-off and stance flexion
// resistance, and assembling the GaitModel. The session (the data read once into fit caches) is
// built outside the timed loop: that is what the interface keeps while the clinician drags a
// slider.

#include <benchmark/benchmark.h>

#include "legtune/data/synthetic.hpp"
#include "legtune/tuning/session.hpp"

namespace {

using legtune::tuning::ClinicalParameters;

legtune::tuning::TuningSession& session() {
  static const legtune::data::Dataset data = legtune::data::generate_synthetic_population();
  static legtune::tuning::TuningSession s(data);
  return s;
}

template <double ClinicalParameters::*Member>
void one_parameter_change(benchmark::State& state, double low, double high) {
  auto& s = session();
  ClinicalParameters p;
  bool flip = false;
  for (auto _ : state) {
    p.*Member = flip ? high : low;
    flip = !flip;
    benchmark::DoNotOptimize(s.apply(p));
  }
  s.apply(ClinicalParameters{});
}

void BM_PushOffChange(benchmark::State& state) {
  one_parameter_change<&ClinicalParameters::push_off_pct>(state, 20.0, 40.0);
}
void BM_StanceFlexionResistanceChange(benchmark::State& state) {
  one_parameter_change<&ClinicalParameters::stance_flexion_resistance_pct>(state, 10.0, 30.0);
}
void BM_SwingKneeFlexionChange(benchmark::State& state) {
  one_parameter_change<&ClinicalParameters::swing_knee_flexion_deg>(state, 5.0, 15.0);
}
void BM_SitToStandChange(benchmark::State& state) {
  one_parameter_change<&ClinicalParameters::sit_to_stand_pct>(state, 10.0, 20.0);
}

}  // namespace

BENCHMARK(BM_PushOffChange)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StanceFlexionResistanceChange)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SwingKneeFlexionChange)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SitToStandChange)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
