#include "legtune/tuning/adjustments.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "legtune/core/gait_model.hpp"
#include "legtune/core/phase.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/sit_stand_fit.hpp"
#include "support/population.hpp"

namespace legtune::tuning {

using data::Channel;
using data::Curve;
using data::Dataset;
using data::generate_synthetic_population;
using data::population_mean;

namespace {

constexpr int kN = static_cast<int>(kPhasePoints);

using test::population;

Curve level(Channel c) {
  return population_mean(population(), walking_task(1.0, 0.0), c);
}

TEST(CompactBump, PeakSupportAndSmoothness) {
  EXPECT_DOUBLE_EQ(compact_bump(0.0), 1.0);
  EXPECT_DOUBLE_EQ(compact_bump(1.0), 0.0);
  EXPECT_DOUBLE_EQ(compact_bump(-1.5), 0.0);
  // C³ at the edge: value and first three one-sided differences vanish like (1 − x)⁴.
  const double h = 1e-3;
  EXPECT_LT(compact_bump(1.0 - h), 20 * std::pow(h, 4));
}

TEST(SwingFlexion, PeakEqualsParameterOnTrajectoryPeakAndZeroInStance) {
  const Curve knee = level(Channel::kKneeAngle);
  const double toe_off = 0.61;
  const Curve psi = swing_flexion_offset(knee, toe_off, 20.0);
  Eigen::Index knee_peak = 0, psi_peak = 0;
  knee.tail(kN - 92).maxCoeff(&knee_peak);
  EXPECT_NEAR(rad_to_deg(psi.maxCoeff(&psi_peak)), 20.0, 1e-12);
  EXPECT_EQ(psi_peak, 92 + knee_peak);
  for (int k = 0; k < kN && phase_at(static_cast<std::size_t>(k)) <= toe_off; ++k) {
    EXPECT_EQ(psi[k], 0.0) << "stance sample " << k;
  }
  const Curve tuned = knee + psi;
  EXPECT_NEAR(rad_to_deg(tuned.maxCoeff() - knee.maxCoeff()), 20.0, 0.05);
  EXPECT_TRUE(swing_flexion_offset(knee, toe_off, 0.0).isZero());
  EXPECT_NEAR(rad_to_deg(swing_flexion_offset(knee, toe_off, -10.0).minCoeff()), -10.0, 1e-12);
}

TEST(SwingFlexion, SurvivesTheKinematicModelsFourierBasis) {
  // The kinematic model represents trajectories in the degree-10 Fourier basis: the bump's
  // truncation must leave stance within 0.5° and the peak within 1°.
  const Curve knee = level(Channel::kKneeAngle);
  const Curve psi = swing_flexion_offset(knee, 0.61, 30.0);
  Eigen::Matrix<double, kN, kFourierFunctions, Eigen::RowMajor> basis;
  for (int k = 0; k < kN; ++k)
    fourier_basis(phase_at(static_cast<std::size_t>(k)), basis.row(k).data());
  const Eigen::VectorXd coeffs = basis.colPivHouseholderQr().solve(psi);
  const Curve fitted = basis * coeffs;
  EXPECT_NEAR(rad_to_deg(fitted.maxCoeff()), 30.0, 1.0);
  for (int k = 0; k < 91; ++k) EXPECT_LT(std::abs(rad_to_deg(fitted[k])), 0.5) << k;
}

TEST(PushOff, ScalesThePeakAndLeavesEarlyStanceAlone) {
  const Curve tau = level(Channel::kAnkleMoment);
  const Curve gamma = push_off_scale(tau, 0.61, 50.0);
  Eigen::Index peak = 0;
  tau.minCoeff(&peak);
  EXPECT_NEAR(gamma[peak], 1.5, 1e-12);
  EXPECT_NEAR(gamma.minCoeff(), 1.0, 1e-12);
  for (int k = 0; k < 45; ++k) EXPECT_DOUBLE_EQ(gamma[k], 1.0);  // before 30 %: untouched
  const Curve psi = push_off_offset(tau, 0.61, 50.0);
  EXPECT_NEAR((tau + psi).minCoeff(), 1.5 * tau.minCoeff(), 1e-12);
  EXPECT_TRUE(push_off_offset(tau, 0.61, 0.0).isZero());
  // Monotonic in the parameter: more push-off, larger (more negative) peak torque.
  double last = 0.0;
  for (double pct = -50; pct <= 60; pct += 10) {
    const double peak_torque = (tau + push_off_offset(tau, 0.61, pct)).minCoeff();
    if (pct > -50) {
      EXPECT_LT(peak_torque, last);
    }
    last = peak_torque;
  }
}

// A reduction scales the push-off peak itself: the reduced torque's most negative value, found by
// brute force over the whole curve, is the peak times 1 + pct/100 at every setting down to the
// slider's −50 %, and the bump stays off loading response (the first 10 % of the cycle).
TEST(PushOff, AReductionLowersThePeakByTheRequestNotOnlyItsCentre) {
  const Curve tau = level(Channel::kAnkleMoment);
  for (double pct : {-10.0, -25.0, -40.0, -50.0}) {
    const Curve reduced = tau + push_off_offset(tau, 0.61, pct);
    // Within 0.1 % of the peak: the widest bump (back to heel strike) can leave the sampled
    // shoulder a hair below the scaled centre on a flat-topped peak.
    EXPECT_NEAR(reduced.minCoeff(), (1.0 + pct / 100.0) * tau.minCoeff(),
                1e-3 * std::abs(tau.minCoeff()))
        << pct;
    for (int k = 0; k < 15; ++k) EXPECT_NEAR(reduced[k], tau[k], 1e-3) << pct << " at " << k;
    // Widened, never narrowed: the bump reaches at least as far back as the increase's.
    EXPECT_GE(place_push_off_bump(tau, 0.61, pct).half_width,
              place_push_off_bump(tau, 0.61, -pct).half_width);
  }
  // An increase keeps the bump from the start of late stance.
  EXPECT_DOUBLE_EQ(place_push_off_bump(tau, 0.61, 50.0).half_width,
                   place_push_off_bump(tau, 0.61, 0.0).half_width);
}

TEST(SitStandScale, DirectionsMeetAtStandingWithoutAJump) {
  // Time fraction t = k/149 over each motion; sit-to-stand ends standing, stand-to-sit starts so.
  const double sts = 20, sit = -30;
  const fit::SitStandTorqueScale s = fit::blended_sit_stand_scale(sts, sit);
  EXPECT_DOUBLE_EQ(s.sit_to_stand[40], 1.2);
  EXPECT_DOUBLE_EQ(s.stand_to_sit[100], 0.7);
  EXPECT_NEAR(s.sit_to_stand[kN - 1], 0.95, 1e-12);  // both meet at standing: the mean
  EXPECT_NEAR(s.stand_to_sit[0], 0.95, 1e-12);
  EXPECT_DOUBLE_EQ(s.sit_to_stand[134], 1.2);  // t = 0.9: blending starts
  for (int k = 0; k + 1 < kN; ++k) {
    EXPECT_LT(std::abs(s.sit_to_stand[k + 1] - s.sit_to_stand[k]), 0.02);
    EXPECT_LT(std::abs(s.stand_to_sit[k + 1] - s.stand_to_sit[k]), 0.02);
  }
  const fit::SitStandTorqueScale same = fit::blended_sit_stand_scale(10, 10);
  EXPECT_TRUE(same.sit_to_stand.isApproxToConstant(1.1));
  EXPECT_TRUE(same.stand_to_sit.isApproxToConstant(1.1));
}

/// The bump must be back to zero by the end of the cycle: the knee's reference wraps from s = 1 to
/// the next stride's s = 0 at heel strike, where the bump is zero (stance). Brute force over
/// knee trajectories peaking late in swing and over toe-offs: the step across the wrap is no
/// larger than the largest step between neighbouring samples inside the cycle, and so is every
/// sample of the last tenth of a percent (no jump at heel strike).
TEST(SwingFlexion, TheBumpIsContinuousAcrossHeelStrike) {
  int cases = 0;
  for (double peak = 0.70; peak <= 0.985; peak += 0.015) {
    for (double toe_off = 0.55; toe_off <= 0.68; toe_off += 0.03) {
      Curve knee;
      for (int k = 0; k < kN; ++k) {
        const double s = phase_at(static_cast<std::size_t>(k));
        knee[k] = 0.6 * std::exp(-std::pow((s - peak) / 0.08, 2));  // one late swing peak
      }
      const Curve psi = swing_flexion_offset(knee, toe_off, 15.0);
      double interior = 0.0;
      for (int k = 1; k < kN; ++k) interior = std::max(interior, std::abs(psi[k] - psi[k - 1]));
      const double across = std::abs(psi[kN - 1] - psi[0]);
      EXPECT_LE(across, interior + 1e-12) << "peak " << peak << " toe-off " << toe_off;
      EXPECT_EQ(psi[0], 0.0);
      ++cases;
    }
  }
  EXPECT_GT(cases, 50);
}

}  // namespace
}  // namespace legtune::tuning
