// Controller::step() cost per tick, both joints (target: < 1 µs per tick on one core here).
// The model is a full 3 × 5 task grid, order-4 stance polynomials, a 21 × 3 × 4 swing surface.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "../tests/support/test_models.hpp"
#include "../tests/unit/control/simple_walker.hpp"
#include "legtune/control/controller.hpp"

namespace {

using namespace legtune::control;

std::vector<ControllerInputs> walking_inputs(int ticks) {
  legtune::test::SimpleWalker walker;
  std::vector<ControllerInputs> inputs;
  for (int k = 0; k < ticks; ++k) {
    ControllerInputs in = walker.at(k * walker.dt_s);
    in.speed_mps = 0.9 + 0.2 * (k % 1000) / 1000.0;  // off-node tasks: bilinear interpolation
    in.incline_deg = -3.0 + 6.0 * (k % 700) / 700.0;
    inputs.push_back(in);
  }
  return inputs;
}

void BM_ControllerStepWalking(benchmark::State& state) {
  const auto model = std::make_unique<ControllerModel>(legtune::test::make_controller_model());
  auto controller = std::make_unique<Controller>(*model);
  const std::vector<ControllerInputs> inputs = walking_inputs(22000);  // 20 strides at 200 Hz
  ControllerOutputs out;
  for (std::size_t k = 0; k < 2000; ++k) controller->step(inputs[k], out);  // past start-up
  std::size_t k = 2000;
  for (auto _ : state) {
    controller->step(inputs[k], out);
    benchmark::DoNotOptimize(out);
    if (++k == inputs.size()) k = 2000;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ControllerStepWalking);

void BM_ControllerStepSafeMode(benchmark::State& state) {
  const auto model = std::make_unique<ControllerModel>(legtune::test::make_controller_model());
  auto controller = std::make_unique<Controller>(*model);
  ControllerInputs in = walking_inputs(1)[0];
  in.knee_angle_rad = std::numeric_limits<double>::quiet_NaN();
  ControllerOutputs out;
  for (auto _ : state) {
    controller->step(in, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ControllerStepSafeMode);

}  // namespace

BENCHMARK_MAIN();
