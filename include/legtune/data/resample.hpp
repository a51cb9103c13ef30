#pragma once
#include <Eigen/Core>
#include <span>

#include "legtune/core/task.hpp"

// Resampling of a stride recorded at arbitrary phases onto the shared 150-point grid k / 150.
// Both schemes are interpolating C² cubic splines through every sample (error O(h⁴) for smooth
// curves, no kinks for the joint velocities differentiated from them later):
//  - walking strides are periodic (heel strike to the next heel strike), so the spline is periodic:
//    the segment between the last sample and the first one + 1 bridges heel strike as smoothly as
//    any other, and the samples need not reach either end of [0, 1);
//  - a sit-stand motion is not periodic (seated ≠ standing), so its spline uses not-a-knot end
//    conditions and is never extrapolated: the samples must cover [0, 149/150].
// A stride sampled exactly at the grid phases passes through unchanged, bit for bit.

namespace legtune::data {

enum class ResampleScheme {
  kPeriodicCubicSpline,  ///< walking
  kNotAKnotCubicSpline,  ///< sit-to-stand, stand-to-sit
};

ResampleScheme resample_scheme_for(Activity activity);

/// A phase within this distance of a grid phase k / 150 is that grid phase (text files print
/// phases to a few digits: 0.993333 or 0.993333333 for 149/150). 1e-6 is ~1/6700 of the grid
/// spacing 1/150, far below any real sampling offset, and above the rounding of six significant
/// digits (≤ 5e-7 for a phase < 1).
inline constexpr double kPhaseGridTolerance = 1e-6;

/// True if there are 150 phases, each within kPhaseGridTolerance of phase_at(k).
bool is_phase_grid(std::span<const double> phase);

/// Resamples the columns of `values` (row i sampled at phase[i]) onto the 150 grid phases.
/// Requires ≥ 4 samples at strictly increasing phase in [0, 1); for kNotAKnotCubicSpline the first
/// phase must be 0 and the last ≥ 149/150 (both within kPhaseGridTolerance). Phases within
/// kPhaseGridTolerance of the grid everywhere are the grid: the values pass through unchanged.
/// Throws Error otherwise.
Eigen::MatrixXd resample_to_phase_grid(std::span<const double> phase,
                                       const Eigen::Ref<const Eigen::MatrixXd>& values,
                                       ResampleScheme scheme);

}  // namespace legtune::data
