#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "legtune/core/task.hpp"
#include "legtune/data/dataset.hpp"

// The stride a bench drives the virtual leg with: one task's mean trajectories over a stride
// (heel strike to heel strike), as smooth periodic functions of phase so the thigh's prescribed
// motion has a velocity and an acceleration at every physics step.

namespace legtune::sim {

/// A periodic function of phase s ∈ [0, 1): the truncated Fourier series of 150 samples (the
/// harmonics up to kHarmonics, which the recorded gait curves' content lies well within). The
/// series is tabulated once on kTablePoints phases (value, d/ds, d²/ds²) and read by cubic Hermite
/// interpolation: the benches read several curves at every physics step and control tick.
class PeriodicCurve {
 public:
  static constexpr int kHarmonics = 30;
  static constexpr int kTablePoints = 512;
  PeriodicCurve() = default;
  /// From samples at s = i / n (n ≥ 8).
  explicit PeriodicCurve(const Eigen::Ref<const Eigen::VectorXd>& samples);
  /// Value, d/ds and d²/ds² at s (any real s: the curve is periodic). Divide by the stride period,
  /// once or twice, for time derivatives.
  struct Point {
    double value, rate, acceleration;
  };
  Point at(double s) const;
  double value(double s) const { return at(s).value; }
  /// The Fourier series itself (what the table holds), for checks.
  Point series(double s) const;

 private:
  double mean_ = 0.0;
  Eigen::VectorXd a_, b_;  // cosine and sine coefficients of harmonics 1..H
  std::vector<Point> table_;
  std::vector<double> jerk_;  // d³/ds³, for the Hermite interpolation of the acceleration
};

struct TaskStride {
  Task task;
  double period_s = 1.1;
  double toe_off_phase = 0.6;
  PeriodicCurve thigh, knee, ankle;            ///< rad (global thigh flexion +, knee, ankle)
  PeriodicCurve knee_moment, ankle_moment;     ///< internal joint moments, N·m/kg
  PeriodicCurve vertical_grf;                  ///< body weights
  std::optional<PeriodicCurve> hip_height;     ///< m above the ground, when given
  std::string thigh_source = "data set mean";  ///< or the file the thigh came from
};

/// One task's population mean stride from the data set: angles and thigh (fit::mean_kinematics,
/// what the fits train on), joint moments and vertical ground reaction (population means), the
/// toe-off where the mean ground reaction falls below 5 % body weight, the mean stride period.
/// Throws legtune::Error if the task is not in the data or a channel is missing.
TaskStride mean_task_stride(const data::Dataset& data, const Task& task);

/// A recorded thigh: `time_s,thigh_angle_deg[,hip_height_m][,heel_strike]` (header first, then
/// numbers; thigh flexion +). With a `heel_strike` column (1 at each heel strike) the complete
/// strides between heel strikes are averaged on the phase grid; without one the file is one
/// stride starting at heel strike. Replaces the stride's thigh (and hip height), and its period.
/// Throws legtune::Error naming the file, line and column of anything malformed.
void apply_thigh_file(TaskStride& stride, const std::filesystem::path& path);

}  // namespace legtune::sim
