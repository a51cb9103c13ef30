#pragma once
#include <array>
#include <optional>
#include <string>

#include "legtune/core/gait_model.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/qp/qp.hpp"
#include "legtune/fit/training_set.hpp"
#include "legtune/fit/stance_settings.hpp"

// Sit-stand impedance of one joint (Welker et al. 2023), one convex QP over both motion directions.
// Phase s ∈ [0, 1] from the global thigh angle (SitStandPhaseMap: seated → 0, standing → 1).
// τ̂ = −K(s)θ + P₁(s) + f(θ̇_knee)·P₂(s) − B(s)θ̇, with P₁ = K·e₁, P₂ = K·e₂, all shifted-Legendre
// polynomials of order `order` in s, and f(θ̇) = clamp(θ̇ / ω_sat, 0, 1): active while the knee
// flexes (θ̇ > 0), i.e. while sitting down, saturating at ω_sat. The ankle has no P₂ (f ≡ 0).
// Data enter through sufficient statistics per direction (SitStandSums), accumulated from the
// trials without copying them, so a per-direction torque scale (sit_to_stand_pct,
// stand_to_sit_pct) re-sums τ-terms only.

namespace legtune::fit {

/// Bounds of one joint's sit-stand impedance, enforced at every phase s ∈ [0, 1] (on the
/// constraint grid and, through Bernstein coefficients, between its points).
struct SitStandJointBounds {
  double stiffness_min_Nm_per_rad_kg = 0.05;
  double damping_min_Nms_per_rad_kg = 0.0;
  double damping_max_Nms_per_rad_kg = 0.5;
  /// θ_min·K ≤ P ≤ θ_max·K for every equilibrium the joint can command: e₁ (f = 0, rising or
  /// still) and, for the knee, e₁ + e₂ (f = 1, sitting down); θ_eq(s, θ̇) lies between the two, so
  /// it stays in [θ_min, θ_max] for every knee velocity.
  double equilibrium_min_rad = 0.0;
  double equilibrium_max_rad = 0.0;
};

/// Knee defaults.
/// - Minimum stiffness 0.35 N·m/(rad·kg). No measured sit-stand knee impedance was at hand, so
///   this is an approximate figure derived from published sit-to-stand moments: the smallest peak
///   knee extensor moment over Yoshioka et al.'s computed sit-to-stand movements is 0.51 N·m/kg
///   (Yoshioka, Nagano, Himeno & Fukashiro 2007, BioMedical Engineering OnLine 6:26), reached near
///   seat-off with the knee ~85° (~1.5 rad) from its extended equilibrium, a quasi-stiffness of
///   ~0.34 N·m/(rad·kg). A spring softer than that cannot give the weakest published rise its
///   peak moment from an equilibrium inside the knee's range, so the fit never goes below it (the
///   unbounded fit went down to ~0.17 while pulling toward −34…−76°).
/// - Damping 0…0.5 N·m·s/(rad·kg): passive, capped (a drive limit, engineering choice).
/// - Equilibrium −5°…120°: the knee's range, the same rows and values as the stance fit's
///   (default_knee_stance_bounds), so a pause mid-motion relaxes toward a reachable posture.
SitStandJointBounds default_knee_sit_stand_bounds();
/// Ankle defaults: minimum stiffness 0.05 N·m/(rad·kg) (keeps K > 0 so θ_eq = P / K is defined;
/// the ankle's fit stays near 0.6–1.2 on its own), damping 0…0.5, equilibrium −50°…+30° (the
/// stance fit's ankle range).
SitStandJointBounds default_ankle_sit_stand_bounds();

/// The rows of the sit-stand QP, per constraint grid point (warm starts index them): block `kind`
/// of m grid rows for each kind below, in this order (the ankle has no kSitEquilibrium* blocks),
/// then for each kind in the same order and each grid interval the order − 1 interior Bernstein
/// coefficients.
enum class SitStandConstraint {
  kStiffnessMin,
  kDampingMin,
  kDampingMax,
  kRiseEquilibriumMin,  ///< e₁ ≥ θ_min
  kRiseEquilibriumMax,  ///< e₁ ≤ θ_max
  kSitEquilibriumMin,   ///< e₁ + e₂ ≥ θ_min (knee only)
  kSitEquilibriumMax,   ///< e₁ + e₂ ≤ θ_max (knee only)
};

struct SitStandFitSettings {
  int order = 4;
  int constraint_grid_points = 30;
  /// f saturates at this knee velocity (rad/s): ~0.3 rad/s is ~15 % of the ~2 rad/s peak knee
  /// velocity of sitting down (Schenkman et al. 1990), so f ≈ 1 over most of the motion and 0
  /// while rising.
  double saturation_velocity_rad_s = 0.3;
  /// Tikhonov weight relative to the unit diagonal of the column-scaled normal matrix. Larger than
  /// the stance fit's on purpose: in a sit-stand motion the joint angle is nearly a function of
  /// the phase, so −K(s)θ and P₁(s) are nearly collinear and K is barely identifiable (condition
  /// number of the scaled normal matrix ~1e10 on the synthetic population). 1e-4 picks the
  /// small-coefficient split: ankle K stays at ~1–2 N·m/(rad·kg) instead of ~20 at standing, for
  /// ~0.1 % of VAF (docs/fitting.md, "Sit-stand").
  double tikhonov = 1e-4;
  /// Knee and ankle bounds (by prosthesis_index).
  std::array<SitStandJointBounds, 2> bounds = {default_knee_sit_stand_bounds(),
                                               default_ankle_sit_stand_bounds()};
  qp::QpSettings qp;
};

/// The equilibria's lower (extension) bound while K and B are held at the untuned fit
/// (SitStandFitCache::hold_impedance): −40°. The untuned rising equilibrium already lies on the
/// knee's −5° bound mid-rise, so with K held, more extensor torque can only come from an
/// equilibrium beyond full extension (docs/fitting.md, "Sit-stand tuning", has what each setting
/// needs). A knee that stops relaxes toward it and is held at its extension stop, pressed by
/// K·(−5° − θ_eq): the stable posture of a standing prosthetic knee. The upper bounds stay.
inline constexpr double kTunedEquilibriumMinRad = -40.0 * 3.14159265358979323846 / 180.0;

/// Multiplicative reference-torque scale per motion direction, per normalized-time sample of the
/// motion (1 = unchanged).
struct SitStandTorqueScale {
  data::Curve sit_to_stand = data::Curve::Ones();
  data::Curve stand_to_sit = data::Curve::Ones();
};

/// Scales from clinical percentages, blended so that the two directions meet without a jump: over
/// the last `blend` fraction of sit-to-stand the scale goes linearly from its own value to the mean
/// of the two, and over the first `blend` fraction of stand-to-sit from that mean to its own.
SitStandTorqueScale blended_sit_stand_scale(double sit_to_stand_pct, double stand_to_sit_pct,
                                            double blend = 0.10);

/// Explicit repetitions of one direction (tests and tools; the fit reads trials directly).
struct SitStandDirectionData {
  data::StrideBlock thigh, angle, velocity, knee_velocity, moment;  ///< one column per repetition
};

/// Sufficient statistics of one direction for one joint. A sample's regressor is g ⊗ φ(s) with
/// g = (−θ, 1, f(θ̇_knee), −θ̇) (the ankle has no f) and φ the shifted-Legendre basis of order n;
/// with φ_i(s) = Σ_p L_ip s^p, Σ g_a g_b φφᵀ = L·H_ab·Lᵀ where H_ab is the Hankel matrix of the
/// power sums Σ g_a g_b s^p, p ≤ 2n. So the normal matrix needs 2n + 1 sums per pair of g, and the
/// moment Σ τ·a per time sample (for the per-sample torque scale) n + 1 sums per g.
struct SitStandSums {
  int order = 4;
  bool velocity_dependent = true;
  Eigen::MatrixXd pair_moments;  ///< pairs (a ≤ b, row-major) × (2n + 1): Σ g_a g_b s^p
  /// 150 × (blocks · (n + 1)): at each time sample, Σ over repetitions of τ g_a s^p (column
  /// a·(n + 1) + p, contiguous for the per-repetition update).
  Eigen::MatrixXd tau_moments;
  data::Curve tau1 = data::Curve::Zero(), tau2 = data::Curve::Zero(), count = data::Curve::Zero();

  SitStandSums() = default;
  SitStandSums(int order, bool velocity_dependent);
  int blocks() const { return velocity_dependent ? 4 : 3; }
  /// One repetition's phase powers s^p, p = 0..2n, a column each (fixed capacity: no heap).
  using PhasePowers = Eigen::Matrix<double, static_cast<int>(kPhasePoints), Eigen::Dynamic,
                                    Eigen::ColMajor, static_cast<int>(kPhasePoints),
                                    2 * kMaxPolynomialOrder + 1>;
  static PhasePowers phase_powers(const data::Curve& s, int order);
  /// Adds one repetition: its phase powers (phase_powers, shared by both joints), f(θ̇_knee), and
  /// this joint's angle, velocity and moment (150 samples each).
  void add_repetition(const PhasePowers& powers, const data::Curve& f,
                      const Eigen::Ref<const Eigen::VectorXd>& theta,
                      const Eigen::Ref<const Eigen::VectorXd>& velocity,
                      const Eigen::Ref<const Eigen::VectorXd>& moment);
  /// Adds repetitions given sample by sample (each array 150 × repetitions, column-major): phase
  /// s, f(θ̇_knee), angle, velocity, moment.
  void add(const Eigen::ArrayXd& s, const Eigen::ArrayXd& f, const Eigen::ArrayXd& theta,
           const Eigen::ArrayXd& velocity, const Eigen::ArrayXd& moment);
  /// Σ aaᵀ over the samples (blocks · (n + 1) square).
  Eigen::MatrixXd normal() const;
  /// Σ over repetitions of τ·a at each time sample (blocks · (n + 1)) × 150.
  Eigen::MatrixXd tau_rows() const;
};

/// Sums of explicit repetitions.
SitStandSums sit_stand_sums(Joint joint, const SitStandPhaseMap& map,
                            const SitStandDirectionData& data, const SitStandFitSettings& settings);
/// Sums of both joints (index prosthesis_index) and both directions (0 rise, 1 sit) of the
/// selected trials, read once: each repetition's knee velocity is computed once and drives both
/// joints' f. kPopulationMean: one repetition per direction, the mean over subjects of each one's
/// mean repetition (thigh, angles, velocities, moments), f taken from its knee velocity.
std::array<std::array<SitStandSums, 2>, 2> sit_stand_sums(const data::Dataset& data,
                                                          const SitStandPhaseMap& map,
                                                          const SitStandFitSettings& settings,
                                                          const TrainingSelection& selection);

/// The phase map from the data: seated = median over subjects and repetitions of the thigh angle
/// at the first sample of sit-to-stand and the last of stand-to-sit; standing = the median at the
/// last sample of sit-to-stand and the first of stand-to-sit.
SitStandPhaseMap sit_stand_phase_map(const data::Dataset& data,
                                     const TrainingSelection& selection = {});

struct SitStandFitResult {
  SitStandJointModel model;
  qp::QpStatus qp_status = qp::QpStatus::kNotRun;
  double vaf = 0.0;  ///< both directions
  double vaf_sit_to_stand = 0.0, vaf_stand_to_sit = 0.0;
  double rmse_Nm_kg = 0.0;
  int iterations = 0;
  double solve_time_s = 0.0;
  std::vector<int> active_set;
  std::string message;
  bool solved() const { return qp_status == qp::QpStatus::kSolved; }
};

class SitStandFitCache {
 public:
  SitStandFitCache(Joint joint, const SitStandPhaseMap& map, const SitStandDirectionData& rise,
                   const SitStandDirectionData& sit, const SitStandFitSettings& settings);
  /// From sums: directions[0] sit-to-stand, [1] stand-to-sit.
  SitStandFitCache(Joint joint, const std::array<SitStandSums, 2>& directions,
                   const SitStandFitSettings& settings);
  /// Replaces the reference-torque scale (cheap: re-sums the τ terms).
  void set_torque_scale(const SitStandTorqueScale& scale);
  /// Tuning: holds K(s) and B(s) at `impedance`'s coefficients (equality rows of the same QP) so
  /// that a torque scale is met through the equilibrium terms P₁, P₂ alone, and lets both
  /// equilibria (e₁, e₁ + e₂) go down to `equilibrium_min_rad` (beyond the knee's extension: see
  /// kTunedEquilibriumMinRad). std::nullopt fits K, P₁, P₂, B together under the settings'
  /// bounds again, the untuned fit.
  void hold_impedance(const std::optional<SitStandJointModel>& impedance,
                      double equilibrium_min_rad);
  const SitStandFitResult& solve(bool warm_start = true);
  const SitStandFitResult& result() const { return result_; }
  int unknowns() const { return static_cast<int>(normal_[0].rows()); }

 private:
  void rebuild_linear();
  int constraint_kinds() const { return velocity_dependent_ ? 7 : 5; }
  void build_constraints(const SitStandJointBounds& bounds, int equalities);

  Joint joint_;
  SitStandFitSettings settings_;
  bool velocity_dependent_;
  std::array<Eigen::MatrixXd, 2> normal_;     ///< Σ aaᵀ per direction (0 rise, 1 sit)
  std::array<Eigen::MatrixXd, 2> tau_rows_;   ///< per direction: unknowns × 150, Σ_rep τ·a
  std::array<data::Curve, 2> tau1_, tau2_, count_;  ///< Σ τ, Σ τ², samples per time sample
  SitStandTorqueScale scale_;
  Eigen::VectorXd moment_total_;
  std::array<Eigen::VectorXd, 2> moment_;
  Eigen::VectorXd scaling_;
  qp::QpSolver solver_;
  qp::QpProblem problem_;
  qp::QpResult qp_result_;
  SitStandFitResult result_;
};

/// Both joints' caches from one pass over the selected trials (index prosthesis_index).
std::array<SitStandFitCache, 2> make_sit_stand_caches(const data::Dataset& data,
                                                      const SitStandPhaseMap& map,
                                                      const SitStandFitSettings& settings,
                                                      const TrainingSelection& selection = {});
/// Training data of both directions for one joint, and the phase map.
SitStandFitCache make_sit_stand_cache(const data::Dataset& data, Joint joint,
                                      const SitStandPhaseMap& map,
                                      const SitStandFitSettings& settings,
                                      const TrainingSelection& selection = {});

}  // namespace legtune::fit
