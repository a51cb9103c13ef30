#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "legtune/data/dataset.hpp"

// The individual kinematic/kinetic contribution (IKC) validation study of Reznick et al.,
// Appendix, with its definitions fixed so anyone can recompute the numbers:
//  - a subject's trajectory at a task is the mean of its strides;
//  - the leave-one-out (LOO) mean at a task is the mean, over the other subjects that have the
//    task, of each one's mean over all its strides there;
//  - each subject's n strides at a task are split in stored order: the first ⌊n/2⌋ form the
//    baseline half, the rest the validation half;
//  - predicted IKC = baseline-half mean at the baseline task − LOO mean at the baseline task;
//    observed IKC at task χ = validation-half mean at χ − LOO mean at χ;
//  - individualized RMSE = RMS over the 150 phase points of (predicted − observed); un-tuned RMSE
//    = RMS of the observed IKC (predicted IKC = 0); improvement = un-tuned − individualized.
// Values are SI inside (N·m/kg for moments, rad for angles); display_scale() converts at the edge.

namespace legtune::analysis {

enum class IkcKind { kKinetic, kKinematic };

std::string_view to_string(IkcKind kind);  ///< "kinetic", "kinematic"
std::optional<IkcKind> parse_ikc_kind(std::string_view text);
/// The channel the study reads for a joint: its moment (kinetic) or its angle (kinematic).
data::Channel ikc_channel(IkcKind kind, Joint joint);
/// Factor from SI to the reported unit: 1 (N·m/kg) or 180/π (rad → deg).
double display_scale(IkcKind kind);
/// The reported unit: "N*m/kg" or "deg".
std::string_view display_unit(IkcKind kind);

/// The joints of the study, in the row order of the paper's Appendix table.
inline constexpr std::array<Joint, 3> kIkcJoints = {Joint::kAnkle, Joint::kKnee, Joint::kHip};
/// Position of a joint in kIkcJoints.
std::size_t ikc_joint_slot(Joint joint);

struct IkcSettings {
  IkcKind kind = IkcKind::kKinetic;
  double baseline_speed_mps = kBaselineSpeedMps;
  double baseline_incline_deg = kBaselineInclineDeg;
};

/// One subject, walking task and joint.
struct IkcRow {
  std::size_t subject = 0;  ///< index into IkcStudy::subject_ids (= Dataset::subjects)
  Task task;
  Joint joint = Joint::kAnkle;
  double individualized_rmse = 0.0;  ///< SI
  double untuned_rmse = 0.0;         ///< SI
  double improvement() const { return untuned_rmse - individualized_rmse; }
};

struct IkcStudy {
  IkcSettings settings;
  Task baseline;
  std::vector<std::string> subject_ids;
  std::vector<Task> tasks;   ///< walking tasks analysed, in Dataset::tasks() order
  std::vector<IkcRow> rows;  ///< by subject, then task, then joint (kIkcJoints order)
  /// What was left out and why (missing tasks, tasks only one subject has).
  std::vector<std::string> notes;
  std::string source;
  bool synthetic = false;
};

/// Every subject's stride means computed once: the full-stride mean at every task (and their sums
/// over subjects, so a LOO mean is (sum − own) / (count − 1)), the validation-half mean at every
/// task and the baseline-half mean at the baseline task. Validates the input.
class IkcMeans {
 public:
  /// Throws Error if fewer than 3 subjects, a subject lacks the baseline task, a trial analysed
  /// has fewer than 2 strides, or a needed channel is missing.
  IkcMeans(const data::Dataset& data, const IkcSettings& settings);

  std::size_t subject_count() const { return subject_count_; }
  const std::vector<Task>& tasks() const { return tasks_; }
  std::size_t baseline_task() const { return baseline_task_; }
  bool has(std::size_t subject, std::size_t task) const;
  /// Number of subjects with the task.
  std::size_t subjects_with(std::size_t task) const { return task_count_[task]; }
  const data::Curve& full_mean(std::size_t subject, std::size_t task, Joint joint) const;
  const data::Curve& validation_mean(std::size_t subject, std::size_t task, Joint joint) const;
  const data::Curve& baseline_half_mean(std::size_t subject, Joint joint) const;
  /// LOO mean at a task for `subject` (which must have the task; at least one other must).
  data::Curve leave_one_out_mean(std::size_t subject, std::size_t task, Joint joint) const;
  /// IKC from all strides: full mean − LOO mean (the trajectories of the paper's Fig. 2).
  data::Curve contribution(std::size_t subject, std::size_t task, Joint joint) const;

 private:
  std::size_t slot(std::size_t subject, std::size_t task, Joint joint) const;
  std::size_t subject_count_ = 0;
  std::vector<Task> tasks_;
  std::size_t baseline_task_ = 0;
  std::vector<char> present_;         ///< subject × task
  std::vector<data::Curve> full_;     ///< subject × task × joint
  std::vector<data::Curve> validation_;     ///< subject × task × joint
  std::vector<data::Curve> baseline_half_;  ///< subject × joint
  std::vector<data::Curve> task_sum_;       ///< task × joint: Σ over subjects of full means
  std::vector<std::size_t> task_count_;
};

/// Runs the study on every walking task of `data`. Subjects lacking some non-baseline tasks are
/// analysed on the tasks they have (noted); a task only one subject has cannot have a LOO mean
/// and is skipped (noted).
IkcStudy run_ikc_study(const data::Dataset& data, const IkcSettings& settings = {});
/// The same from precomputed means (the benchmark and the figures reuse them).
IkcStudy run_ikc_study(const data::Dataset& data, const IkcMeans& means,
                       const IkcSettings& settings);

}  // namespace legtune::analysis
