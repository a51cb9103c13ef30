#pragma once
#include <array>
#include <string>
#include <vector>

#include "legtune/data/dataset.hpp"

// Which strides of a dataset a fit learns from, and the strides themselves for one task and joint.
// Default: every stride of every subject at the task, pooled (stride-to-stride and subject-to-
// subject variation is what makes K and B identifiable).

namespace legtune::fit {

enum class TrainingSource {
  kPooledStrides,   ///< all strides of all subjects (default)
  kPopulationMean,  ///< one trajectory: the mean over subjects of each subject's stride mean
  kOneSubject,      ///< all strides of one subject
};

std::string_view to_string(TrainingSource source);
/// "pooled_strides", "population_mean", "one_subject"; throws Error otherwise.
TrainingSource parse_training_source(std::string_view text);

struct TrainingSelection {
  TrainingSource source = TrainingSource::kPooledStrides;
  std::string subject_id;  ///< for kOneSubject
};

/// The training strides of one task for one joint, side by side (column j = stride j). SI: angle
/// rad, velocity rad/s (joint_velocity, data/dataset.hpp), moment N·m/kg, thigh angle rad.
struct TrainingStrides {
  data::StrideBlock angle, velocity, moment, thigh;
  Eigen::VectorXd toe_off_phase;  ///< per stride (NaN for sit-stand)
  int stride_count() const { return static_cast<int>(angle.cols()); }
};

/// The trials a selection uses at a task (at most one per subject, in subject order). Throws Error
/// naming the task if no selected subject has it, or naming the subject if it is unknown.
std::vector<const data::Trial*> selected_trials(const data::Dataset& data, const Task& task,
                                                const TrainingSelection& selection);

/// Mean kinematics of a task: knee and ankle angle (rad) and velocity (rad/s), thigh angle (rad),
/// each the mean over the selected subjects of the subject's stride mean (kPooledStrides and
/// kPopulationMean alike: every subject weighs the same), or one subject's own mean. The thigh is
/// the mean over the trials that recorded it (zero if none did). What the assessment replays through a model.
struct TaskKinematics {
  Task task;
  std::array<data::Curve, 2> angle, velocity;  ///< indexed by prosthesis_index
  data::Curve thigh;
  double stride_period_s = 0.0;  ///< mean over the subjects of each one's mean stride duration
  int subjects = 0;
};
TaskKinematics mean_kinematics(const data::Dataset& data, const Task& task,
                               const TrainingSelection& selection);

/// Copies of the strides (tests and tools; the fits accumulate sums from the trials instead).
/// Throws Error if no selected subject has the task, or the subject is unknown.
TrainingStrides training_strides(const data::Dataset& data, const Task& task, Joint joint,
                                 const TrainingSelection& selection);

}  // namespace legtune::fit
