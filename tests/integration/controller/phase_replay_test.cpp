#include <gtest/gtest.h>

#include <memory>

#include "legtune/assess/controller_replay.hpp"
#include "legtune/data/synthetic.hpp"
#include "support/population.hpp"
#include "support/test_models.hpp"

namespace legtune::assess {

using data::Channel;
using data::Dataset;
using data::generate_synthetic_population;
using data::Trial;

namespace {

using test::population;

TEST(ControllerReplay, ResamplesStridesInTime) {
  const Dataset& d = population();
  const Trial* trial = d.find(0, walking_task(1.0, 0.0));
  ASSERT_NE(trial, nullptr);
  const std::vector<ReplayTick> ticks = resample_trial(*trial, d.subjects()[0].mass_kg);
  double total = 0.0;
  for (Eigen::Index j = 0; j < trial->stride_duration_s.size(); ++j)
    total += trial->stride_duration_s[j];
  EXPECT_NEAR(static_cast<double>(ticks.size()) / 200.0, total, 0.01);
  EXPECT_EQ(ticks.front().true_phase, 0.0);
  EXPECT_NEAR(ticks.front().thigh_angle_deg, rad_to_deg(trial->channel(Channel::kThighAngle)(0, 0)),
              1e-12);
  // Loaded in stance, unloaded in swing.
  for (const ReplayTick& t : ticks) {
    if (!t.true_stance) {
      EXPECT_LT(t.load_N, 1e-9 + 0.5 * 9.81 * d.subjects()[0].mass_kg);
    }
  }
}

// Requirement: phase estimate RMSE under 5 % of the cycle in steady walking on the synthetic
// population (every subject, every walking task, after 3 warm-up strides per trial).
TEST(ControllerReplay, PhaseEstimateRmseBelowFivePercentOnSyntheticPopulation) {
  auto model =
      std::make_unique<control::ControllerModel>(test::make_controller_model());
  auto controller = std::make_unique<control::Controller>(*model);
  const ReplayReport r = replay_dataset(*controller, population(), std::nullopt);
  EXPECT_EQ(r.trials, 150u);
  std::printf(
      "phase RMSE %.2f %% (worst trial %.2f %%), heel strike %.1f ms, toe-off %.1f ms, "
      "missed %zu/%zu, safety events %zu\n",
      r.phase_rmse_pct, r.worst_trial_phase_rmse_pct, r.heel_strike.mean_abs_ms,
      r.toe_off.mean_abs_ms, r.heel_strike.missed, r.toe_off.missed, r.safety_events);
  EXPECT_LT(r.phase_rmse_pct, 5.0);
  EXPECT_LT(r.worst_trial_phase_rmse_pct, 7.5);
  EXPECT_EQ(r.safety_events, 0u);  // clean recordings must not trip the stuck-sensor checks
  EXPECT_EQ(r.heel_strike.missed, 0u);
  EXPECT_EQ(r.toe_off.missed, 0u);
  EXPECT_LT(r.heel_strike.mean_abs_ms, 30.0);
  EXPECT_LT(r.toe_off.mean_abs_ms, 30.0);
  EXPECT_EQ(r.torque.size(), 30u);  // 15 tasks × 2 joints
}

}  // namespace
}  // namespace legtune::assess
