#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "legtune/data/dataset.hpp"
#include "legtune/fit/stance_settings.hpp"
#include "legtune/fit/training_set.hpp"
#include "legtune/qp/qp.hpp"

// Stance impedance fit of one joint at one task: τ̂ = −K(x)θ + P(x) − B(x)θ̇ with K, P,
// B polynomials of order `order` in the shifted-Legendre basis on the stance fraction
// x = s / toe_off ∈ [0, 1], least squares over the training samples of stance, subject to
// K ≥ K_min(x), B_min ≤ B ≤ B_max, θ_min·K ≤ P ≤ θ_max·K.
//
// The data enter only through per-phase sums over strides (StanceStatistics), kept per subject's
// trajectory (StanceTrajectory: one subject's strides at the task), so a tuning session keeps one
// StanceFitCache per task and joint: a reference-torque offset ψ(s) (push-off tuning) re-sums
// three statistics; a bound change (stance flexion resistance) changes the constraint right-hand
// side; both re-solve the QP warm-started from the last active set.
//
// Trajectory exclusion (Reznick et al.: "more extreme modifications led to the exclusion of
// trajectories from the training set"): when the task's fit misses the acceptance limit, the kept
// trajectory the current fit meets worst (largest normalized error of the model along that
// subject's mean trajectory against its mean torque) is left out — its sums subtracted — and the
// task refit warm-started; this repeats until the fit is accepted or one trajectory is left. Only
// a task whose last trajectory fails is excluded as a whole (and bridged by its neighbours).

namespace legtune::fit {

/// Sums over the training strides at each phase sample k (only k < stance_points are used).
struct StanceStatistics {
  double toe_off_phase = 0.6;  ///< mean toe-off of the training strides (phase)
  int stance_points = 0;       ///< samples with phase_at(k) < toe_off_phase
  data::Curve count = data::Curve::Zero();
  data::Curve theta = data::Curve::Zero(), theta_dot = data::Curve::Zero();
  data::Curve theta2 = data::Curve::Zero(), theta_theta_dot = data::Curve::Zero(),
              theta_dot2 = data::Curve::Zero();
  data::Curve tau = data::Curve::Zero(), tau_theta = data::Curve::Zero(),
              tau_theta_dot = data::Curve::Zero();
  data::Curve tau2 = data::Curve::Zero();
  /// Adds (sign +1) or removes (−1) the sums of other strides; toe-off fields are left alone.
  void accumulate(const StanceStatistics& other, double sign = 1.0);
};

/// One subject's strides at one task: the unit the fit judges and may leave out.
struct StanceTrajectory {
  std::string subject_id;
  StanceStatistics sums;     ///< over this subject's strides, all 150 phase samples
  double toe_off_sum = 0.0;  ///< Σ toe-off phase over its strides
  double strides = 0.0;
};

/// The sums of one trial for one joint, straight from its stride blocks: each stride's velocity is
/// computed once (data::stride_velocity) and no block is copied. θ is summed at every phase
/// sample (the swing fit's trajectory), the other sums on the first `product_rows` samples (the
/// stance samples; zero after). Throws Error if a channel is missing.
StanceTrajectory stance_trajectory(const data::Dataset& data, const data::Trial& trial, Joint joint,
                                   int product_rows = static_cast<int>(kPhasePoints));
/// The trajectories a selection trains on at a task, one per selected subject with the task.
std::vector<StanceTrajectory> stance_trajectories(const data::Dataset& data, const Task& task,
                                                  Joint joint, const TrainingSelection& selection);

/// Statistics of explicit strides (angle rad, velocity rad/s, moment N·m/kg), stance ending at
/// `toe_off_phase`. Throws Error on mismatched shapes or a toe-off outside (0, 1).
StanceStatistics stance_statistics(const data::StrideBlock& angle,
                                   const data::StrideBlock& velocity,
                                   const data::StrideBlock& moment, double toe_off_phase);
/// Statistics of a training set; toe-off = the mean toe-off phase of its strides.
StanceStatistics stance_statistics(const TrainingStrides& strides);

/// The training set of the kept trajectories (`kept` empty: all): their pooled sums, or with
/// `mean_of_subjects` the one mean trajectory over the subjects' means (count 1). Toe-off fields
/// are left at their defaults.
StanceStatistics combine_trajectories(const std::vector<StanceTrajectory>& trajectories,
                                      const std::vector<char>& kept, bool mean_of_subjects);

/// The reference torque plus an additive per-phase offset ψ (N·m/kg): the statistics of τ + ψ.
StanceStatistics with_torque_offset(const StanceStatistics& stats, const data::Curve& offset_Nm_kg);

enum class StanceFitStatus { kNotRun, kAccepted, kRejectedAccuracy, kQpFailed };
std::string_view to_string(StanceFitStatus status);

/// Shifted-Legendre coefficients in x (order + 1 each): K N·m/(rad·kg), P N·m/kg, B N·m·s/(rad·kg).
struct StanceCoefficients {
  Eigen::VectorXd stiffness, equilibrium_torque, damping;
};

/// A trajectory left out of a task's training set, and the fit that could not meet it.
struct ExcludedTrajectory {
  std::string subject_id;
  double normalized_error_pct = 0.0;  ///< of the model along this trajectory, when it was left out
  double task_normalized_error_pct = 0.0;  ///< the task's error with it, which missed the limit
};

struct StanceFitResult {
  StanceFitStatus status = StanceFitStatus::kNotRun;
  qp::QpStatus qp_status = qp::QpStatus::kNotRun;
  StanceCoefficients coefficients;
  // Two gauges (docs/fitting.md, "Accuracy"): over every training sample (stride-to-stride scatter
  // that no deterministic controller can follow is part of this error), and against the
  // reference, i.e. the training set's mean torque trajectory at the task, which the model
  // reproduces along the mean angle and velocity trajectories (what the controller commands on the
  // nominal gait). Acceptance uses the reference gauge.
  double vaf = 0.0;                ///< 1 − SSE / SST over the training samples
  double sample_rmse_Nm_kg = 0.0;  ///< over the training samples
  double reference_vaf = 0.0;      ///< VAF of the reference (mean) torque trajectory
  double rmse_Nm_kg = 0.0;         ///< against the reference torque trajectory over stance
  double reference_peak_to_peak_Nm_kg = 0.0;  ///< of the reference torque over stance
  double normalized_error_pct = 0.0;          ///< 100 · rmse_Nm_kg / peak-to-peak
  int iterations = 0;                         ///< QP iterations
  double solve_time_s = 0.0;                  ///< the whole solve() (QP and metrics)
  std::vector<int> active_set;                ///< of the last QP (indices into its inequality rows)
  qp::KktResiduals kkt;
  std::string reason;  ///< why it was not accepted (empty if accepted)
  /// Trajectories left out, in the order they were (worst first); the fit above is without them.
  std::vector<ExcludedTrajectory> excluded_trajectories;
  int trajectories_total = 0, trajectories_kept = 0;
  bool accepted() const { return status == StanceFitStatus::kAccepted; }
};

/// The constraint vectors on the uniform grid x_i = i / (points − 1): what the fit enforces and
/// what the evaluator stores for its final projection.
struct StanceConstraintTables {
  std::vector<double> stiffness_min, damping_min, damping_max;
};
StanceConstraintTables stance_constraint_tables(const StanceJointBounds& bounds, int grid_points);

/// Condition numbers of the (pooled) stance regressor, cond(A) = √cond(AᵀA), in three bases.
struct StanceConditioning {
  double monomial = 0.0;         ///< 1, x, …, x^order on the stance fraction
  double legendre = 0.0;         ///< shifted Legendre on the stance fraction
  double legendre_scaled = 0.0;  ///< after unit column scaling (what the QP sees)
};

/// The inequality rows of the stance QP, by kind. Row layout (what a warm start's active set
/// indexes; it depends on the settings only, never on the bounds' values or the data):
///   rows kind·m + i, i < m = constraint_grid_points: the kind's bound at grid point x_i = i/(m−1),
///     for kind = StiffnessMin, DampingMin, DampingMax, EquilibriumMin, EquilibriumMax (0…4);
///   then, with bound_between_grid_points, 5m + (kind·(m − 1) + i)·(order − 1) + (j − 1): the
///     interior Bernstein coefficient j (1…order−1) on interval i of K − K_min (kind 0),
///     B − B_min (1), B_max − B (2).
enum class StanceConstraint {
  kStiffnessMin,    ///< K(x) ≥ K_min(x)
  kDampingMin,      ///< B(x) ≥ B_min
  kDampingMax,      ///< B_max − B(x) ≥ 0
  kEquilibriumMin,  ///< P(x) − θ_min·K(x) ≥ 0
  kEquilibriumMax,  ///< θ_max·K(x) − P(x) ≥ 0
};
inline constexpr int kStanceConstraintKinds = 5;

/// The inequality rows of the stance QP before column scaling, and their right-hand side (row·c ≥
/// rhs). They depend on the settings and a joint's bounds only, never on the data, so every task's
/// cache of a joint shares one (built once, read-only).
struct StanceConstraintRows {
  int order = 0, grid_points = 0;
  bool between_grid_points = false;
  StanceJointBounds bounds;
  Eigen::MatrixXd matrix;
  Eigen::VectorXd rhs;
  /// Whether these are the rows of these settings and bounds.
  bool built_for(const StanceFitSettings& settings, const StanceJointBounds& bounds) const;
};
/// 5 per grid point, plus 3·(order − 1) per grid interval when bound_between_grid_points.
int stance_constraint_row_count(const StanceFitSettings& settings);
std::shared_ptr<const StanceConstraintRows> stance_constraint_rows(
    const StanceFitSettings& settings, const StanceJointBounds& bounds);

class StanceFitCache {
 public:
  /// One group of strides that is never split. Bounds default to settings.bounds for the joint.
  /// Throws Error on invalid settings.
  StanceFitCache(Joint joint, StanceStatistics stats, const StanceFitSettings& settings);
  /// Per-subject trajectories. `mean_of_subjects`: the training set is the one mean trajectory
  /// over the kept subjects' means (TrainingSource::kPopulationMean), otherwise their pooled
  /// strides. The toe-off phase is that of all trajectories and stays fixed when some are left out.
  /// `rows`: the constraint rows to share (built here if empty or not built for these settings
  /// and the joint's bounds).
  StanceFitCache(Joint joint, std::vector<StanceTrajectory> trajectories,
                 const StanceFitSettings& settings, bool mean_of_subjects = false,
                 std::shared_ptr<const StanceConstraintRows> rows = {});

  /// Replaces the offset added to the reference torque (zero by default). Cheap: no data access.
  void set_torque_offset(const data::Curve& offset_Nm_kg);
  /// Replaces the bounds (constraint rows and right-hand side; `rows` as in the constructor).
  /// Throws Error if inconsistent.
  void set_bounds(const StanceJointBounds& bounds,
                  std::shared_ptr<const StanceConstraintRows> rows = {});
  /// Solves; `warm_start` seeds the QP with the previous fit's active set.
  const StanceFitResult& solve(bool warm_start = true);

  const StanceFitResult& result() const { return result_; }
  Joint joint() const { return joint_; }
  double toe_off_phase() const { return stats_.toe_off_phase; }
  const StanceJointBounds& bounds() const { return bounds_; }
  const StanceFitSettings& settings() const { return settings_; }
  /// The statistics of every trajectory, without any offset.
  const StanceStatistics& statistics() const { return full_stats_; }
  const std::vector<StanceTrajectory>& trajectories() const { return trajectories_; }
  /// The QP of the last solve, in the column-scaled variables y (coefficients = scaling ∘ y).
  const qp::QpProblem& last_problem() const { return problem_; }
  const Eigen::VectorXd& scaling() const { return scaling_; }
  /// The QP result of the last solve (multipliers, in the scaled variables).
  const qp::QpResult& last_qp_result() const { return qp_result_; }
  /// Inequality rows of the QP: 5 per grid point, plus 3·(order − 1) per grid interval when the
  /// bounds are certified between grid points (the rows shared by every task of the joint).
  int constraint_rows() const;
  /// The task's own rows after those: 2 per stance sample for the held-still torque band
  /// (max_static_torque_error_Nm_kg), 0 when it is off.
  int static_torque_rows() const;
  /// The stance samples where the bounds' stiffness ceiling holds (one row each, after the
  /// band's); empty without a ceiling.
  std::vector<int> stiffness_ceiling_samples() const;
  StanceConditioning conditioning() const;
  /// The damping maximum the QP enforces on the constraint grid: the joint's B_max, lowered so
  /// that |B·θ̄̇| ≤ max_damping_torque_Nm_kg along the mean velocity (N·m·s/(rad·kg)).
  std::vector<double> damping_cap_table() const;

 private:
  void rebuild_hessian();
  void rebuild_linear();
  Eigen::VectorXd moment_of(const StanceStatistics& stats) const;  ///< Σ a·τ over stance
  /// Δ: the unconstrained fit of the torque offset ψ along the kept strides' mean trajectory.
  Eigen::VectorXd offset_fit_on_mean_trajectory() const;
  void rebuild_constraints(std::shared_ptr<const StanceConstraintRows> rows);
  /// Lowers the damping-maximum rows' right-hand side to the cap of max_damping_torque_Nm_kg.
  void cap_damping_torque();
  /// Appends the held-still torque band's rows along the mean trajectory of every trajectory;
  /// their right-hand side follows the torque offset.
  void add_static_torque_band();
  void set_static_torque_band_rhs();
  /// Appends K(x) ≤ ceiling / taper(x) at stiffness_ceiling_samples().
  void add_stiffness_ceiling();
  /// Appends `rows` zero inequality rows (right-hand side 0); returns the first one's index.
  int append_inequality_rows(int rows);
  void measure_velocity_peaks();
  void solve_kept(bool warm_start);
  void compute_metrics();
  void keep_all();
  void leave_out(std::size_t trajectory);
  StanceStatistics combined() const;
  /// Normalized error (%) of the current fit along each kept trajectory's mean; −1 if left out.
  std::vector<double> trajectory_errors() const;

  Joint joint_;
  StanceFitSettings settings_;
  StanceJointBounds bounds_;
  std::vector<StanceTrajectory> trajectories_;
  std::vector<char> kept_;
  bool mean_of_subjects_ = false;
  data::Curve offset_ = data::Curve::Zero();
  std::vector<double> velocity_peak_;  ///< per grid point: max |θ̄̇| over its two intervals, rad/s
  StanceStatistics full_stats_;        ///< every trajectory
  StanceStatistics stats_, offset_stats_;  ///< the kept ones, without and with the offset
  Eigen::MatrixXd basis_;                  ///< stance_points × (order + 1), at x_k
  Eigen::MatrixXd normal_;                 ///< Σ over samples of aaᵀ (unscaled, unnormalized)
  Eigen::VectorXd moment_;                 ///< Σ over samples of a·τ
  double sample_count_ = 0.0;
  Eigen::VectorXd scaling_;  ///< D: coefficients = D·y
  qp::QpSolver solver_;
  qp::QpProblem problem_;
  qp::QpResult qp_result_;
  StanceFitResult result_;
};

/// Convenience: build the cache from a dataset task and solve it.
StanceFitResult fit_stance(const data::Dataset& data, const Task& task, Joint joint,
                           const StanceFitSettings& settings = {},
                           const TrainingSelection& selection = {});

}  // namespace legtune::fit
