#pragma once
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "legtune/core/phase.hpp"
#include "legtune/core/task.hpp"
#include "legtune/data/channel.hpp"

// The gait data model. A Trial holds every stride of one subject at one task, each channel as one
// contiguous column-major block of 150 phase samples × strides. A Dataset owns subjects, the
// sorted list of tasks and the trials, with a dense (subject, task) → trial index so that lookups
// never scan. Values are SI (see channel.hpp); loaders convert once at the boundary.

namespace legtune::data {

/// One phase trajectory over the 150-point grid (fixed size: no heap).
using Curve = Eigen::Matrix<double, static_cast<int>(kPhasePoints), 1>;
/// Strides side by side: column j is stride j, row k is phase k / 150.
using StrideBlock = Eigen::Matrix<double, static_cast<int>(kPhasePoints), Eigen::Dynamic>;

struct Subject {
  std::string id;  ///< "AB01"
  double mass_kg = 0.0;
};

struct Trial {
  std::size_t subject = 0;  ///< index into Dataset::subjects
  Task task;
  /// Indexed by index_of(Channel); a missing channel has zero columns.
  std::array<StrideBlock, kChannelCount> channels;
  Eigen::VectorXd stride_duration_s;  ///< one per stride (for sit-stand: the motion's duration)
  Eigen::VectorXd toe_off_phase;      ///< one per stride; NaN for sit-stand

  std::size_t stride_count() const { return static_cast<std::size_t>(stride_duration_s.size()); }
  bool has(Channel c) const { return channels[index_of(c)].cols() > 0; }
  /// The channel's block; throws Error naming the channel and task if it is missing.
  const StrideBlock& channel(Channel c) const;
};

class Dataset {
 public:
  /// Validates (shapes, finite values, no duplicate (subject, task), subject indices in range)
  /// and builds the index. `source` names where the data came from, for every report.
  Dataset(std::vector<Subject> subjects, std::vector<Trial> trials, std::string source,
          bool synthetic);

  const std::vector<Subject>& subjects() const { return subjects_; }
  /// Sorted: walking tasks by (speed, incline), then sit-to-stand, stand-to-sit.
  const std::vector<Task>& tasks() const { return tasks_; }
  const std::vector<Trial>& trials() const { return trials_; }
  const std::string& source() const { return source_; }
  bool synthetic() const { return synthetic_; }
  /// Remarks from the loader (e.g. which stride-duration estimate was used).
  const std::vector<std::string>& notes() const { return notes_; }
  void add_note(std::string note) { notes_.push_back(std::move(note)); }

  std::optional<std::size_t> subject_index(std::string_view id) const;
  std::optional<std::size_t> task_index(const Task& task) const;
  /// nullptr if the subject has no trial at the task. O(log tasks), no scan of trials.
  const Trial* find(std::size_t subject, const Task& task) const;
  const Trial* find(std::size_t subject, std::size_t task_index) const;
  /// Walking tasks only, in tasks() order.
  std::vector<Task> walking_tasks() const;
  /// Channels that no trial of the dataset has.
  std::vector<Channel> missing_channels() const;
  /// Channels missing from at least one trial (but present in some).
  std::vector<Channel> partially_missing_channels() const;

 private:
  std::vector<Subject> subjects_;
  std::vector<Task> tasks_;
  std::vector<Trial> trials_;
  std::vector<int> index_;  ///< subject * tasks_.size() + task → trial, −1 if none
  std::string source_;
  bool synthetic_ = false;
  std::vector<std::string> notes_;
};

// ---- Queries -----------------------------------------------------------------------------------

/// Half-open stride range [begin, end).
struct StrideRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
};

/// The deterministic split of n strides in stored order: the first ⌊n/2⌋ form the baseline half,
/// the rest the validation half.
struct StrideSplit {
  StrideRange baseline;
  StrideRange validation;
};
StrideSplit split_halves(std::size_t stride_count);

/// Mean over the strides in `range` of one channel (all strides by default).
Curve mean_of_strides(const StrideBlock& block, StrideRange range);
Curve mean_of_strides(const StrideBlock& block);

/// A subject's trajectory at a task: the mean of its strides. Throws Error if the subject lacks
/// the task or the channel.
Curve subject_mean(const Dataset& data, std::size_t subject, const Task& task, Channel channel);

/// Leave-one-out mean at a task: the mean, over the subjects other than `excluded_subject` that
/// have the task, of each one's mean over all its strides there. Throws Error if no other subject
/// has the task.
Curve leave_one_out_mean(const Dataset& data, const Task& task, Channel channel,
                         std::size_t excluded_subject);

/// Population mean: the mean over subjects that have the task of each one's stride mean.
Curve population_mean(const Dataset& data, const Task& task, Channel channel);

/// Joint angular velocity (rad/s) of an angle channel, stride by stride. Walking strides are
/// periodic: second-order central differences with wrap-around, d/ds ≈ (θ[k+1] − θ[k−1]) / (2/150),
/// divided by the stride duration. Sit-stand motions are not periodic: central differences inside,
/// second-order one-sided differences at the two ends.
StrideBlock joint_velocity(const Trial& trial, Channel angle);
/// The same velocity for one stride (column `stride`), written into `out` (150 samples long).
/// Only the first `rows` samples are written (the stance fit needs its stance samples only); the
/// others are left as they were.
void stride_velocity(const Trial& trial, Channel angle, Eigen::Index stride,
                     Eigen::Ref<Eigen::VectorXd> out, int rows = static_cast<int>(kPhasePoints));

/// Toe-off phase of one stride from its vertical force: the first sample after the loading
/// response (s ≥ 0.2) where the force falls below `threshold_bw`. nullopt if it never does.
std::optional<double> detect_toe_off(const Eigen::Ref<const Eigen::VectorXd>& vertical_grf_bw,
                                     double threshold_bw = 0.05);

/// Toe-off estimate when no force was recorded: ~62 % at 0.8 m/s falling ~1 % of the cycle per
/// 0.2 m/s (Winter 1991; Andriacchi et al. 1977), documented in docs/synthetic-population.md.
double estimated_toe_off_phase(double speed_mps);

/// Stride duration estimate when none was recorded: T = 1.10 s · v^−0.6 (v in m/s), i.e. ~1.25 s
/// at 0.8, 1.10 s at 1.0 and 0.99 s at 1.2 m/s, matching typical treadmill cadences of adults.
double estimated_stride_duration_s(double speed_mps);

}  // namespace legtune::data
