#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "legtune/core/error.hpp"
#include "legtune/core/phase.hpp"
#include "legtune/data/resample.hpp"

// Phases as a text file prints them: the grid k/150 written with 6, 9 and 17 significant digits.

namespace legtune::data {
namespace {

std::vector<double> printed_grid(int digits) {
  std::vector<double> out;
  char buffer[64];
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, phase_at(k));
    out.push_back(std::strtod(buffer, nullptr));
  }
  return out;
}

Eigen::MatrixXd ramp() {
  Eigen::MatrixXd y(static_cast<Eigen::Index>(kPhasePoints), 1);
  for (Eigen::Index k = 0; k < y.rows(); ++k) y(k, 0) = 0.01 * static_cast<double>(k * k);
  return y;
}

TEST(PhasePrecision, GridPrintedAt6And9And17DigitsIsTheGrid) {
  for (int digits : {6, 9, 17}) {
    const std::vector<double> phase = printed_grid(digits);
    if (digits < 17) {
      EXPECT_NE(phase.back(), phase_at(kPhasePoints - 1)) << digits << ": not a vacuous check";
    }
    EXPECT_TRUE(is_phase_grid(phase)) << digits;
    for (ResampleScheme scheme :
         {ResampleScheme::kPeriodicCubicSpline, ResampleScheme::kNotAKnotCubicSpline}) {
      // Passed through bit for bit (not re-interpolated), and a sit-stand stride is accepted.
      const Eigen::MatrixXd out = resample_to_phase_grid(phase, ramp(), scheme);
      EXPECT_EQ(out, ramp()) << digits;
    }
  }
}

TEST(PhasePrecision, PhasesFurtherThanTheToleranceAreNotTheGrid) {
  std::vector<double> phase = printed_grid(17);
  phase[75] += 5.0 * kPhaseGridTolerance;
  EXPECT_FALSE(is_phase_grid(phase));
  // A sit-stand stride ending clearly before 149/150 is still refused, with the bound named.
  std::vector<double> short_end = printed_grid(17);
  short_end.back() = phase_at(kPhasePoints - 1) - 10.0 * kPhaseGridTolerance;
  try {
    (void)resample_to_phase_grid(short_end, ramp(), ResampleScheme::kNotAKnotCubicSpline);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("149/150"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace legtune::data
