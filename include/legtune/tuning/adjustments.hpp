#pragma once
#include "legtune/core/task.hpp"
#include "legtune/data/dataset.hpp"

// Training-set adjustments: how clinical parameters become changes of the training data (the
// paper's tuning methods). Pure functions of curves; shapes and their reasons are in
// docs/tuning.md.
//
// Both bumps use the compact, C³ profile w(x) = (1 − x²)⁴ for |x| < 1 (0 outside): it is exactly
// zero outside its support (so stance stays untouched by a swing change), its peak is exactly 1 at
// x = 0, and with the supports used here its truncation to the degree-10 Fourier basis of the
// kinematic model leaks under 1 % of its height outside the support.

namespace legtune::tuning {

/// The bump profile (1 − x²)⁴ on |x| < 1.
double compact_bump(double x);

/// Where the swing bump sits: the trajectory's peak swing flexion after toe-off, and a half-width
/// that keeps the whole support inside swing (min of the distances to toe-off and to the next heel
/// strike).
struct SwingBumpPlacement {
  double peak_phase = 0.72;
  double half_width = 0.1;
};
SwingBumpPlacement place_swing_bump(const data::Curve& knee_angle_rad, double toe_off_phase);

/// ψ_Flx (rad): a bump of height `flexion_deg` centred on the trajectory's peak swing flexion, zero
/// in stance. Added to the knee training trajectory of a walking task.
data::Curve swing_flexion_offset(const data::Curve& knee_angle_rad, double toe_off_phase,
                                 double flexion_deg);

/// Where the push-off bump sits: the level-ground ankle torque's push-off peak (its most negative
/// value in stance), with a half-width reaching back to the start of late stance. A reduction
/// (push_off_pct < 0) widens it, at most back to heel strike, until the reduced torque's most
/// negative value is the peak scaled by 1 + push_off_pct/100 (a narrow bump would leave the
/// shoulders of the push-off hump as the new, barely reduced, peak).
struct PushOffBumpPlacement {
  double peak_phase = 0.5;
  double half_width = 0.2;
};
PushOffBumpPlacement place_push_off_bump(const data::Curve& level_ankle_torque,
                                         double toe_off_phase, double push_off_pct);

/// γ_Pot: 1 away from push-off, 1 + push_off_pct/100 at the push-off peak.
data::Curve push_off_scale(const data::Curve& level_ankle_torque, double toe_off_phase,
                           double push_off_pct);

/// ψ_Pot = τ_ref,χB·γ_Pot − τ_ref,χB (N·m/kg): the level-ground change added to the reference
/// ankle torque of every walking task (the individual contribution carried to slopes).
data::Curve push_off_offset(const data::Curve& level_ankle_torque, double toe_off_phase,
                            double push_off_pct);

// The sit-stand torque scales and their blending live with the sit-stand fit that consumes them:
// fit::blended_sit_stand_scale (fit/sit_stand_fit.hpp).

}  // namespace legtune::tuning
