#pragma once
#include <array>

#include "legtune/core/task.hpp"
#include "legtune/core/units.hpp"
#include "legtune/qp/qp.hpp"

// The settings of the stance impedance fit, and the per-joint constraint values that clinical
// tuning scales ("published values"). Every default names its unit and where it comes from.
// Constraints are enforced at every point of the stance fraction x = s / toe_off ∈ [0, 1]: on a
// uniform grid of `constraint_grid_points`, and for K and B also between grid points (see
// docs/fitting.md, "Constraints between grid points").

namespace legtune::fit {

/// Bounds of one joint's stance impedance. The minimum stiffness is a vector over the constraint
/// grid: `stiffness_min_heel_strike` at x = 0, `stiffness_min` at every other grid point, linear in
/// between (the same piecewise-linear table the evaluator projects onto).
struct StanceJointBounds {
  double stiffness_min_heel_strike_Nm_per_rad_kg = 0.0;
  double stiffness_min_Nm_per_rad_kg = 0.0;
  double damping_min_Nms_per_rad_kg = 0.0;
  double damping_max_Nms_per_rad_kg = 0.0;
  double equilibrium_min_rad = 0.0;  ///< θ_min in θ_min·K ≤ P
  double equilibrium_max_rad = 0.0;  ///< θ_max in P ≤ θ_max·K
  /// Where the heel-strike minimum acts (stance fractions): at full value over
  /// [0, heel_strike_window_flat], then a raised-cosine taper to stiffness_min at
  /// heel_strike_window_end. Both 0: at x = 0 only (linear to the next grid point).
  double heel_strike_window_flat = 0.0;
  double heel_strike_window_end = 0.0;
  /// A ceiling on K over the same window (0: none): K(x) ≤ this / taper(x) wherever the window's
  /// raised-cosine taper is above kStiffnessCeilingReleaseTaper, so it holds in full over loading
  /// response and lets go over mid-stance. A floor cannot soften a knee whose fit sits above it:
  /// a negative stance flexion resistance sets this ceiling and keeps the floor below it.
  double stiffness_max_heel_strike_Nm_per_rad_kg = 0.0;
  bool operator==(const StanceJointBounds&) const = default;
};

/// Below this taper the stiffness ceiling has let go (it would be 4× its heel-strike value).
inline constexpr double kStiffnessCeilingReleaseTaper = 0.25;

/// The heel-strike window's weight at stance fraction x: 1 over [0, flat], a raised cosine down
/// to 0 at `end`, 0 after (with both 0: 1 at x = 0 only).
double heel_strike_taper(const StanceJointBounds& b, double x);

/// Knee defaults.
/// - Heel-strike minimum stiffness 3.5 N·m/(rad·kg): the knee's weight-acceptance quasi-stiffness
///   is of this order in able-bodied walking (Shamaei, Sawicki & Dollar 2013, PLoS ONE 8:e81841,
///   ~3–6 N·m/(rad·kg) at self-selected speed). The pooled fits on the synthetic population reach
///   K(0) ≈ 3.1–3.3 at level ground when this bound is lower (3.0 binds at only 7 of 15 tasks, and
///   not at level ground), so 3.5 makes the bound active at heel strike where the clinician tunes:
///   the clinical "stance flexion resistance" scales exactly this value, and where it binds K(0)
///   follows it one to one.
/// - Minimum stiffness over the rest of stance 0.5 N·m/(rad·kg): keeps K > 0 so that θ_eq = P / K
/// is
///   defined, well below the 1.5–3 the knee shows in stance.
/// - Damping 0.005–0.20 N·m·s/(rad·kg): non-negative (a passive joint), a small floor so the
///   controller always damps; the cap is ~5× the stance damping reported for human joints (ankle
///   ~0.03, Rouse et al. 2014, IEEE TNSRE 22:870) to keep the term from fitting noise.
/// - Equilibrium angle −5°…120°: the knee's range of motion (slight hyperextension to deep flexion;
///   AAOS normal range 0–135°), so P / K is always a reachable posture.
/// - The heel-strike minimum acts over weight acceptance: in full over loading response (Perry's
///   gait phases: 0–10 % of the gait cycle, i.e. x ≤ 0.17 of a ~60 % stance), tapered (raised
///   cosine) to the stance minimum by the end of mid-stance (10–30 % of the cycle, x = 0.5), so
///   "stance flexion resistance" stiffens the knee while it takes the body's weight, not only at
///   the instant of heel strike.
inline StanceJointBounds default_knee_stance_bounds() {
  return {3.5, 0.5, 0.005, 0.20, deg_to_rad(-5.0), deg_to_rad(120.0), 0.17, 0.5};
}

/// Ankle defaults.
/// - Heel-strike and stance minimum stiffness 1.0 N·m/(rad·kg): below the 1.5–6.5 N·m/(rad·kg) the
///   human ankle shows over stance (Rouse et al. 2014); a floor, not a target, so the ankle fit is
///   normally unconstrained and push-off tuning acts through the torque only.
/// - Damping 0.005–0.20 N·m·s/(rad·kg): as for the knee (Rouse et al. 2014: ~0.03).
/// - Equilibrium angle −50°…+30°: the ankle's range (AAOS: 50° plantarflexion, 20° dorsiflexion,
///   plus margin for a prosthesis), so P / K stays a reachable posture.
inline StanceJointBounds default_ankle_stance_bounds() {
  return {1.0, 1.0, 0.005, 0.20, deg_to_rad(-50.0), deg_to_rad(30.0)};
}

inline StanceJointBounds default_stance_bounds(Joint joint) {
  return joint == Joint::kAnkle ? default_ankle_stance_bounds() : default_knee_stance_bounds();
}

struct StanceFitSettings {
  /// Polynomial order of K, P and B in the stance fraction (4: the paper's fits).
  int order = 4;
  /// Points of the uniform constraint grid on x ∈ [0, 1] (30 → 150 inequality rows).
  int constraint_grid_points = 30;
  /// Tikhonov weight on the column-scaled coefficients, relative to the unit diagonal of the
  /// scaled normal matrix (dimensionless). Tiny: it only keeps a rank-deficient training set
  /// well posed and moves well-posed fits by far less than 1e-6.
  double tikhonov = 1e-12;
  /// Acceptance: a task whose normalized error (RMSE / reference peak-to-peak) exceeds this is
  /// excluded from the continuous model (%; Reznick et al. accepted < 15 % knee, < 5 % ankle).
  double acceptance_knee_pct = 15.0;
  double acceptance_ankle_pct = 5.0;
  /// Certify K ≥ K_min and B_min ≤ B ≤ B_max between grid points too: the interior Bernstein
  /// coefficients of K − K_min etc. on every grid interval are constrained ≥ 0, which by the
  /// convex-hull property makes the bound hold at every x (3·(order − 1) rows per interval). Off:
  /// the bounds hold on the grid only.
  bool bound_between_grid_points = true;
  /// Leave out the worst-met subject trajectories of a task whose fit misses the acceptance limit
  /// and refit with the rest (stance_fit.hpp); off: the whole task is excluded at once.
  bool exclude_trajectories = true;
  /// At most this fraction of a task's trajectories (subjects) may be left out (0.30: three of
  /// ten). A task that still misses its limit is excluded and bridged by its neighbours, and named
  /// as such: a fit that keeps two of ten subjects no longer describes the population it stands
  /// for.
  double max_excluded_fraction = 0.30;
  /// Cap on the damping torque along the training set's mean velocity, |B(x)·θ̄̇(x)| ≤ this
  /// (N·m/kg; ≤ 0: off), as a phase-dependent lower damping cap per task. Without it the knee's
  /// late-stance fit put K on its floor and B on its cap so that spring and damper nearly cancel
  /// along the data (θ_eq ≈ 120°): held still while loaded, the knee would be pushed with
  /// ≈ 0.85 N·m/kg of flexion. The torque with the joint held still at the mean angle (θ̇ = 0)
  /// then differs from the mean torque by at most this plus the fit's own error.
  double max_damping_torque_Nm_kg = 0.10;
  /// Band on the torque with the joint held still at the training set's mean angle (θ̇ = 0):
  /// |−K(x)·θ̄(x) + P(x) − τ̄(x)| ≤ this at every stance sample, τ̄ the mean reference torque with
  /// the tuning offset (N·m/kg; ≤ 0: off). The damping cap alone bounds held-still against
  /// moving; the fit's own error adds to it where a strongly tuned reference is hard to follow
  /// (measured before the band: 0.35 at the case study's ankle, 0.30 at +48 % stance flexion
  /// resistance). A leg stopped while loaded then pushes at most this far from the data's torque.
  double max_static_torque_error_Nm_kg = 0.30;
  /// On: a reference-torque offset ψ(s) (push-off tuning) is fitted along the training set's mean
  /// trajectory and added to the pooled fit of the reference (its linear term becomes h + GΔ).
  /// Off (default): ψ is added to every stride and fitted pooled. On realizes a level request
  /// with less calibration but shapes ψ with K·θ̄ and B·θ̄̇, which individual strides do not
  /// follow: the ankle's per-sample VAF fell from 0.97 to 0.24 at +50 % (docs/fitting.md).
  bool offset_on_mean_trajectory = false;
  std::array<StanceJointBounds, 2> bounds = {default_knee_stance_bounds(),
                                             default_ankle_stance_bounds()};
  qp::QpSettings qp;

  double acceptance_pct(Joint joint) const {
    return joint == Joint::kAnkle ? acceptance_ankle_pct : acceptance_knee_pct;
  }
};

}  // namespace legtune::fit
