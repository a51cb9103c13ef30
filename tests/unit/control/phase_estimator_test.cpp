#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "legtune/control/phase_estimator.hpp"
#include "legtune/core/units.hpp"

namespace legtune::control {
namespace {

/// A thigh trajectory with a flat late stance (not a sinusoid), flexed at heel strike.
double thigh(double s) {
  return 0.1 + 0.3 * std::cos(2 * kPi * s) + 0.08 * std::sin(4 * kPi * s);
}

double wrapped(double e) {
  return e - std::round(e);
}

struct WalkResult {
  double rmse = 0.0;
  bool monotonic = true, in_range = true, fallback_at_end = true;
};

WalkResult walk(PhaseEstimator& e, const DeviceSettings& d, int strides, double period,
                double amplitude = 1.0) {
  const double dt = 0.005;
  double sq = 0.0, last = -1.0;
  int n = 0;
  WalkResult r;
  for (int j = 0; j < strides; ++j) {
    const int ticks = static_cast<int>(period / dt);
    for (int k = 0; k < ticks; ++k) {
      const double s = static_cast<double>(k) / ticks;
      const PhaseEstimate p = e.update(amplitude * thigh(s), dt, k == 0, d);
      if (k > 0 && p.phase < last) r.monotonic = false;
      if (!(p.phase >= 0.0 && p.phase < 1.0)) r.in_range = false;
      last = p.phase;
      r.fallback_at_end = p.fallback;
      if (j >= 3) {
        sq += wrapped(p.phase - s) * wrapped(p.phase - s);
        ++n;
      }
    }
  }
  r.rmse = n ? std::sqrt(sq / n) : 0.0;
  return r;
}

TEST(PhaseEstimator, PortraitPhaseIsMonotonicWrappedAndAccurateInSteadyWalking) {
  PhaseEstimator e;
  DeviceSettings d;
  const WalkResult r = walk(e, d, 12, 1.1);
  EXPECT_TRUE(r.monotonic);
  EXPECT_TRUE(r.in_range);
  EXPECT_FALSE(r.fallback_at_end);
  EXPECT_TRUE(e.portrait_trusted());
  EXPECT_LT(r.rmse, 0.02);
  EXPECT_NEAR(e.stride_period_s(d), 1.1, 0.01);
}

TEST(PhaseEstimator, AdaptsToANewCadenceWithinAFewStrides) {
  PhaseEstimator e;
  DeviceSettings d;
  walk(e, d, 8, 1.1);
  const WalkResult faster = walk(e, d, 8, 0.9);
  EXPECT_LT(faster.rmse, 0.03);
  EXPECT_NEAR(e.stride_period_s(d), 0.9, 0.01);
}

TEST(PhaseEstimator, HeelStrikeReanchorsToZero) {
  PhaseEstimator e;
  DeviceSettings d;
  walk(e, d, 6, 1.1);
  // Mid-stride heel strike (a short step): the phase restarts at 0 at once.
  for (int k = 0; k < 50; ++k) e.update(thigh(k / 220.0), 0.005, false, d);
  EXPECT_EQ(e.update(thigh(0.0), 0.005, true, d).phase, 0.0);
}

TEST(PhaseEstimator, FallsBackToTimeWhenTheThighBarelyMoves) {
  PhaseEstimator e;
  DeviceSettings d;
  walk(e, d, 6, 1.1);
  ASSERT_TRUE(e.portrait_trusted());
  const WalkResult shuffle = walk(e, d, 4, 1.2, 0.2);  // 0.2 × the range: below min_thigh_range_rad
  EXPECT_TRUE(shuffle.fallback_at_end);
  EXPECT_FALSE(e.portrait_trusted());
  EXPECT_TRUE(shuffle.monotonic);
  // Time-based from the last period: (t − t_hs) / T_last.
  e.update(0.1, 0.005, true, d);
  EXPECT_NEAR(e.stride_period_s(d), 1.2, 0.01);
  const PhaseEstimate p = e.update(0.1, 0.3, false, d);
  EXPECT_NEAR(p.phase, 0.3 / e.stride_period_s(d), 1e-12);
  EXPECT_TRUE(p.fallback);
}

TEST(PhaseEstimator, HoldsBelowOneWithoutHeelStrike) {
  PhaseEstimator e;
  DeviceSettings d;
  walk(e, d, 6, 1.1);
  double last = 0.0, before = 0.0;
  for (int k = 0; k < 1000; ++k) {
    before = last;
    last = e.update(thigh(k * 0.005 / 1.1), 0.005, false, d).phase;
    EXPECT_GE(last, before);
  }
  EXPECT_GT(last, 0.99);  // held at the end of the stride: terminal swing
  EXPECT_LE(last, kMaxPhaseBeforeHeelStrike);
  EXPECT_EQ(last, before);
}

// Brute force over every tick of steady walking: the true phase advances by dt/T per tick, so
// the portrait phase (through the learned progress-to-time map) must advance at every tick, by a
// step near dt/T: never held, never jumping. A map that is not monotone between its bins (the
// interpolation weights swapped) holds the phase for most of each bin and then jumps by ten
// ticks' worth (measured: held at 1,002 of 1,320 ticks, steps up to 10 dt/T), while its RMSE
// stays 1.3 %, within the accuracy test's 2 %. Measured here: steps of 0.89-1.37 dt/T at 200 Hz,
// 0.61-1.46 dt/T at 50 Hz; bounds 0.5 and 2.
TEST(PhaseEstimator, PortraitPhaseAdvancesAtEveryTickByAboutTheTimeStep) {
  const double period = 1.1;
  for (const double dt : {0.005, 0.02}) {
    PhaseEstimator e;
    const DeviceSettings d;
    const int ticks = static_cast<int>(std::lround(period / dt));
    double last = 0.0, smallest = 1.0, largest = 0.0;
    for (int j = 0; j < 10; ++j) {
      for (int k = 0; k < ticks; ++k) {
        const PhaseEstimate p = e.update(thigh(static_cast<double>(k) / ticks), dt, k == 0, d);
        if (j >= 4 && k > 0) {
          ASSERT_FALSE(p.fallback) << j << " " << k;
          smallest = std::min(smallest, (p.phase - last) / (dt / period));
          largest = std::max(largest, (p.phase - last) / (dt / period));
        }
        last = p.phase;
      }
    }
    EXPECT_GT(smallest, 0.5) << dt;
    EXPECT_LT(largest, 2.0) << dt;
  }
}

// A stride whose thigh portrait did not go round the origin (the leg loaded again before any
// swing: the thigh only extends, to mid-range or fully, with a range above min_thigh_range_rad and
// a plausible period) teaches no orbit: the next stride is time-based, exactly (t − t_hs) / T with
// T that stride's period (hand-computed here: k ticks of dt over its 220 ticks), and the portrait
// is trusted again from the stride after (a full stride that did go round). The portrait covered
// 0.30 and 0.59 of a turn in these strides (below the 0.75 a stride must reach).
TEST(PhaseEstimator, AStrideThatDidNotGoRoundTheOriginIsNotTrusted) {
  const double dt = 0.005, period = 1.1;
  const int ticks = 220;
  const DeviceSettings d;
  for (const double reach : {0.5, 1.0}) {  // of the extension from heel strike: mid or full
    PhaseEstimator e;
    walk(e, d, 6, period);
    ASSERT_TRUE(e.portrait_trusted());
    for (int k = 0; k < ticks; ++k)
      e.update(0.1 + 0.3 * std::cos(reach * kPi * k / ticks), dt, k == 0, d);
    for (int k = 0; k < ticks; ++k) {
      const PhaseEstimate p = e.update(thigh(static_cast<double>(k) / ticks), dt, k == 0, d);
      EXPECT_TRUE(p.fallback) << reach << " " << k;
      EXPECT_NEAR(p.phase, std::min(k * dt / period, kMaxPhaseBeforeHeelStrike), 1e-9) << k;
    }
    for (int k = 0; k < ticks; ++k)
      EXPECT_FALSE(e.update(thigh(static_cast<double>(k) / ticks), dt, k == 0, d).fallback)
          << reach << " " << k;
  }
}

}  // namespace
}  // namespace legtune::control
