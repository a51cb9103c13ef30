#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "legtune/control/phase_estimator.hpp"
#include "legtune/core/units.hpp"

// The phase estimator on gait that is not a metronome: stride durations varied ±15 % at random,
// a step in speed (cadence, thigh amplitude and offset change together), a thigh offset as on a
// slope, and the recording starting mid-stride so the first heel strike falls on a random tick.
// The reference is the true phase, time-linear within each stride; the competitor is a
// heel-strike timer, (t − t_hs) / T_last, written here independently of the estimator's fallback.

namespace legtune::control {
namespace {

constexpr double kDt = 0.005;  // 200 Hz, the leg's loop

/// Thigh angle (rad, flexion +) at stride phase s: flexed at heel strike, extending through
/// stance, a flat late stance (the second harmonic), flexing in swing.
double thigh_shape(double s) {
  return 0.3 * std::cos(2 * kPi * s) + 0.08 * std::sin(4 * kPi * s);
}

/// One stride's parameters; amplitude and offset move linearly to the next stride's values
/// within the stride, so the thigh never jumps.
struct Stride {
  double duration_s, amplitude, offset_rad;
};

struct Scores {
  double estimator_rmse = 0.0, timer_rmse = 0.0;
  bool monotonic_within_strides = true, in_range = true, zero_at_heel_strike = true;
  int scored_ticks = 0;
};

double wrapped(double e) {
  return e - std::round(e);
}

/// Walks `strides` tick by tick from `start_phase` of the first stride; scores strides
/// [first_scored, last_scored) (indices into `strides`).
Scores walk(const std::vector<Stride>& strides, double start_phase, std::size_t first_scored,
            std::size_t last_scored) {
  PhaseEstimator estimator;
  const DeviceSettings settings;
  // Stride boundaries in time; the walk starts at start_phase of stride 0.
  std::vector<double> begin(strides.size() + 1, 0.0);
  for (std::size_t j = 0; j < strides.size(); ++j) begin[j + 1] = begin[j] + strides[j].duration_s;
  double t = start_phase * strides[0].duration_s;
  std::size_t j = 0;
  double timer_hs = -1.0, timer_period = settings.default_stride_period_s;
  double last_phase = 0.0, sq_est = 0.0, sq_timer = 0.0;
  Scores r;
  bool first = true;
  while (j < strides.size()) {
    t += kDt;
    bool heel_strike = false;
    if (t >= begin[j + 1]) {
      ++j;
      if (j == strides.size()) break;
      heel_strike = true;
    }
    const Stride& now = strides[j];
    const Stride& next = j + 1 < strides.size() ? strides[j + 1] : now;
    const double s = (t - begin[j]) / now.duration_s;
    const double amplitude = now.amplitude + (next.amplitude - now.amplitude) * s;
    const double offset = now.offset_rad + (next.offset_rad - now.offset_rad) * s;
    const double thigh = offset + amplitude * thigh_shape(s);

    const PhaseEstimate e = estimator.update(thigh, first ? 0.0 : kDt, heel_strike, settings);
    first = false;
    // The heel-strike timer.
    if (heel_strike) {
      if (timer_hs >= 0.0) timer_period = t - timer_hs;
      timer_hs = t;
    }
    const double timer = timer_hs < 0.0 ? 0.0 : std::min((t - timer_hs) / timer_period, 0.999);

    if (!(e.phase >= 0.0 && e.phase < 1.0)) r.in_range = false;
    if (heel_strike && e.phase != 0.0) r.zero_at_heel_strike = false;
    if (!heel_strike && e.phase < last_phase) r.monotonic_within_strides = false;
    last_phase = e.phase;
    if (j >= first_scored && j < last_scored) {
      sq_est += wrapped(e.phase - s) * wrapped(e.phase - s);
      sq_timer += wrapped(timer - s) * wrapped(timer - s);
      ++r.scored_ticks;
    }
  }
  r.estimator_rmse = std::sqrt(sq_est / r.scored_ticks);
  r.timer_rmse = std::sqrt(sq_timer / r.scored_ticks);
  return r;
}

/// Strides around `period_s` varied ±`spread` (uniform), amplitude factor and offset fixed.
std::vector<Stride> varied_strides(std::mt19937& rng, int count, double period_s, double spread,
                                   double amplitude = 1.0, double offset = 0.1) {
  std::uniform_real_distribution<double> u(1.0 - spread, 1.0 + spread);
  std::vector<Stride> out;
  for (int k = 0; k < count; ++k) out.push_back({period_s * u(rng), amplitude, offset});
  return out;
}

// Measured (this test's printout, 10 seeds, 36 scored strides each): estimator RMSE 1.11–1.46 %
// of the cycle, heel-strike timer 5.39–7.37 %, the smallest gap 4.3 points. Bounds: the
// estimator below 2 % (its worst seed plus a third) and at least 3 points better than the timer
// on every seed (the margin the portrait must win by, below the smallest measured gap).
TEST(PhaseEstimatorGait, StrideDurationsVariedFifteenPercentBeatAHeelStrikeTimer) {
  double worst_estimator = 0.0, best_timer = 1.0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    const std::vector<Stride> strides = varied_strides(rng, 40, 1.1, 0.15);
    const double start = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const Scores r = walk(strides, start, 4, 40);
    std::printf("seed %u: start phase %.3f, estimator %.2f %%, timer %.2f %%\n", seed, start,
                100 * r.estimator_rmse, 100 * r.timer_rmse);
    EXPECT_TRUE(r.in_range) << seed;
    EXPECT_TRUE(r.monotonic_within_strides) << seed;
    EXPECT_TRUE(r.zero_at_heel_strike) << seed;
    EXPECT_LT(r.estimator_rmse, 0.02) << seed;
    EXPECT_LT(r.estimator_rmse, r.timer_rmse - 0.03) << seed;
    worst_estimator = std::max(worst_estimator, r.estimator_rmse);
    best_timer = std::min(best_timer, r.timer_rmse);
  }
  std::printf("worst estimator %.2f %%, best timer %.2f %%\n", 100 * worst_estimator,
              100 * best_timer);
  EXPECT_LT(worst_estimator, best_timer);
}

// A step from slow walking to fast (shorter strides, a larger thigh excursion) with ±5 % stride
// scatter: three strides after the step the portrait has re-learned its shifts and scale.
// Measured (5 seeds): 1.19–1.45 % before the step, 0.74–1.00 % from three strides after it;
// bounds 2 % and 1.5 % (the worst seed plus a third).
TEST(PhaseEstimatorGait, RecoversWithinThreeStridesOfASpeedStep) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(100 + seed);
    std::vector<Stride> strides = varied_strides(rng, 15, 1.25, 0.05, 0.85, 0.08);
    const std::vector<Stride> fast = varied_strides(rng, 15, 0.95, 0.05, 1.2, 0.14);
    strides.insert(strides.end(), fast.begin(), fast.end());
    const double start = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const Scores before = walk(strides, start, 4, 15);
    const Scores after = walk(strides, start, 18, 30);
    std::printf("seed %u: before the step %.2f %%, from 3 strides after %.2f %% (timer %.2f %%)\n",
                seed, 100 * before.estimator_rmse, 100 * after.estimator_rmse,
                100 * after.timer_rmse);
    EXPECT_LT(before.estimator_rmse, 0.02) << seed;
    EXPECT_LT(after.estimator_rmse, 0.015) << seed;
    EXPECT_TRUE(after.monotonic_within_strides && after.in_range && after.zero_at_heel_strike);
  }
}

// A large thigh offset (steep uphill walking flexes the thigh all stride long) at a constant
// cadence: the mean-centred integral keeps the orbit round; a raw integral would drift by the
// offset times the time since heel strike. Measured 0.20–0.24 %; bound 0.4 % (the worst plus
// two thirds; without the portrait scale z it is 0.6 %).
TEST(PhaseEstimatorGait, ThighOffsetDoesNotBiasThePhase) {
  for (double offset : {-0.1, 0.1, 0.35}) {
    std::mt19937 rng(7);
    const std::vector<Stride> strides = varied_strides(rng, 20, 1.1, 0.0, 1.0, offset);
    const Scores r = walk(strides, 0.37, 4, 20);
    std::printf("thigh offset %.2f rad: estimator %.2f %%\n", offset, 100 * r.estimator_rmse);
    EXPECT_LT(r.estimator_rmse, 0.004) << offset;
  }
}

}  // namespace
}  // namespace legtune::control
