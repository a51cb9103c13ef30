#pragma once
#include <array>
#include <string>
#include <vector>

#include "legtune/core/gait_model.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/fit/training_set.hpp"

// Swing kinematic model of one joint (Embry et al. 2018): θ_d(s, v, γ) = Σ_k b_k(s) c_k(v, γ), b_k
// the degree-10 Fourier basis (21 functions), c_k = Σ_ab W_kab B_a(v̂) B_b(γ̂).
//
// The least-squares regressor over (phase sample, task) is the Kronecker product Β ⊗ F of the task
// basis Β (tasks × Bernstein products) and the phase basis F (150 × 21). With a shared phase grid
// the solution separates: C = F⁺Y (Fourier coefficients of each task's training trajectory), then
// per Fourier coefficient k a small weighted LS over tasks, W_k = argmin Σ_t ω_t (β_tᵀw − C_kt)².
// Proof and the ridge variant in docs/fitting.md; the unit tests compare with the dense solution.

namespace legtune::fit {

struct SwingJointSettings {
  int speed_degree = 2;
  int incline_degree = 3;
};

/// How the tasks are weighted in the LS over tasks.
enum class SwingTaskWeighting {
  kTaskMean,  ///< each task's mean training trajectory, equal weights (default)
  kStrides,   ///< all strides: the mean trajectory weighted by the task's stride count (same LS)
};

struct SwingFitSettings {
  /// Knee: speed 2, incline 2; ankle: speed 2, incline 3 (docs/fitting.md: the leave-one-task-out
  /// errors of the candidates on the synthetic population; Embry et al. 2018 used low-order
  /// Bernstein polynomials in speed and incline). A speed degree of 2 uses all three speeds.
  std::array<SwingJointSettings, 2> joints = {SwingJointSettings{2, 2}, SwingJointSettings{2, 3}};
  /// Ridge weight λ on W (rad² per unit weight², on the sum of squared errors over phase samples).
  double ridge = 0.0;
  SwingTaskWeighting weighting = SwingTaskWeighting::kTaskMean;
};

struct SwingFitResult {
  SwingJointModel model;  ///< its speed/incline degrees are the ones used
  SwingJointSettings requested_degrees;
  /// Why the degrees used differ from the requested ones (empty if they do not): fewer distinct
  /// speeds or inclines than a degree needs.
  std::string degree_note;
  double vaf = 0.0;            ///< over all tasks' training trajectories
  double rmse_rad = 0.0;       ///< idem
  /// Leave-one-task-out: RMS over tasks of each held-out task's RMSE; NaN with one task (nothing
  /// to hold out), as are the max and the per-task values then.
  double loto_rmse_rad = 0.0;
  double loto_max_rmse_rad = 0.0;
  std::vector<double> loto_task_rmse_rad;  ///< per task, in the cache's task order
  double solve_time_s = 0.0;
};

class SwingFitCache {
 public:
  /// `trajectories[t]` is task t's training trajectory (rad), `stride_counts[t]` its strides.
  /// Without a ridge term each axis's degree is lowered to (distinct values there − 1), noted in
  /// the result. Throws Error if the tasks still leave a weight undetermined (an incomplete grid),
  /// or on mismatched sizes.
  SwingFitCache(Joint joint, std::vector<Task> tasks, std::vector<data::Curve> trajectories,
                std::vector<double> stride_counts, const SwingFitSettings& settings);

  /// Adds ψ(s) (rad) to task t's training trajectory, replacing any previous offset of that task
  /// (knee swing flexion tuning). Cheap: a Fourier projection of ψ.
  void set_trajectory_offset(std::size_t task, const data::Curve& offset_rad);
  void clear_offsets();
  const SwingFitResult& solve();

  const SwingFitResult& result() const { return result_; }
  const std::vector<Task>& tasks() const { return tasks_; }
  /// Task t's training trajectory including its offset.
  data::Curve trajectory(std::size_t task) const;
  /// The task basis row β(v, γ) (Bernstein products, length (dv + 1)(dg + 1)).
  Eigen::RowVectorXd task_basis(double speed_mps, double incline_deg) const;
  /// The phase basis F (150 × 21) and its pseudo-inverse.
  const Eigen::MatrixXd& phase_basis() const { return phase_basis_; }
  /// W as 21 × q (row k: the task weights of Fourier coefficient k), from `weights_per_task`.
  Eigen::MatrixXd solve_weights(const Eigen::VectorXd& task_weights) const;

 private:
  Joint joint_;
  SwingJointSettings degrees_;
  SwingFitSettings settings_;
  std::vector<Task> tasks_;
  std::vector<data::Curve> trajectories_, offsets_;
  Eigen::VectorXd stride_counts_;
  double speed_min_ = 0, speed_max_ = 0, incline_min_ = 0, incline_max_ = 0;
  Eigen::MatrixXd phase_basis_, projector_;   ///< F, F⁺ = (FᵀF)⁻¹Fᵀ
  Eigen::VectorXd phase_gram_;                ///< diag(FᵀF)
  Eigen::MatrixXd task_basis_;                ///< Β: tasks × q
  Eigen::MatrixXd fourier_, fourier_offset_;  ///< C, F⁺Ψ: 21 × tasks
  SwingFitResult result_;
};

/// The training trajectories of all walking tasks of a dataset for one joint.
SwingFitCache make_swing_cache(const data::Dataset& data, Joint joint,
                               const SwingFitSettings& settings,
                               const TrainingSelection& selection = {});

}  // namespace legtune::fit
