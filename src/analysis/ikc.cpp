#include "legtune/analysis/ikc.hpp"

#include <cmath>
#include <string>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"

namespace legtune::analysis {

using data::angle_channel;
using data::Channel;
using data::Curve;
using data::Dataset;
using data::index_of;
using data::leave_one_out_mean;
using data::mean_of_strides;
using data::moment_channel;
using data::split_halves;
using data::StrideBlock;
using data::StrideSplit;
using data::Subject;
using data::Trial;

namespace {

constexpr std::size_t kJointCount = kIkcJoints.size();
constexpr std::size_t kMinimumSubjects = 3;
constexpr std::size_t kMinimumStrides = 2;

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

void check_subject_count(const Dataset& data) {
  if (data.subjects().size() < kMinimumSubjects) {
    throw Error("ikc: the study needs at least " + std::to_string(kMinimumSubjects) +
                " subjects (one left out, at least two for its leave-one-out mean); the data set "
                "has " +
                std::to_string(data.subjects().size()));
  }
}

const Trial& checked_trial(const Dataset& data, std::size_t subject, const Trial* trial,
                           IkcKind kind) {
  const std::string& who = data.subjects()[subject].id;
  if (trial->stride_count() < kMinimumStrides) {
    throw Error("ikc: subject " + who + " has " + std::to_string(trial->stride_count()) +
                " stride(s) at " + describe(trial->task) + "; at least " +
                std::to_string(kMinimumStrides) +
                " are needed to split into baseline and "
                "validation halves");
  }
  for (Joint j : kIkcJoints) {
    if (!trial->has(ikc_channel(kind, j))) {
      throw Error("ikc: subject " + who + " at " + describe(trial->task) + " has no " +
                  std::string(to_string(ikc_channel(kind, j))) + " channel, needed for the " +
                  std::string(to_string(kind)) + " study");
    }
  }
  return *trial;
}

/// RMS over the phase grid of a − b, without temporaries.
double rms_difference(const Curve& a, const Curve& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(kPhasePoints));
}

}  // namespace

std::string_view to_string(IkcKind kind) {
  return kind == IkcKind::kKinetic ? "kinetic" : "kinematic";
}

std::optional<IkcKind> parse_ikc_kind(std::string_view text) {
  if (text == "kinetic") return IkcKind::kKinetic;
  if (text == "kinematic") return IkcKind::kKinematic;
  return std::nullopt;
}

Channel ikc_channel(IkcKind kind, Joint joint) {
  return kind == IkcKind::kKinetic ? moment_channel(joint) : angle_channel(joint);
}

double display_scale(IkcKind kind) {
  return kind == IkcKind::kKinetic ? 1.0 : rad_to_deg(1.0);
}

std::string_view display_unit(IkcKind kind) {
  return kind == IkcKind::kKinetic ? "N*m/kg" : "deg";
}

std::size_t ikc_joint_slot(Joint joint) {
  for (std::size_t i = 0; i < kIkcJoints.size(); ++i) {
    if (kIkcJoints[i] == joint) return i;
  }
  return 0;  // unreachable: kIkcJoints holds every Joint
}

// ---- IkcMeans ----------------------------------------------------------------------------------

IkcMeans::IkcMeans(const Dataset& data, const IkcSettings& settings)
    : subject_count_(data.subjects().size()), tasks_(data.walking_tasks()) {
  check_subject_count(data);
  const Task baseline = walking_task(settings.baseline_speed_mps, settings.baseline_incline_deg);
  std::optional<std::size_t> baseline_index;
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    if (tasks_[t] == baseline) baseline_index = t;
  }
  if (!baseline_index) {
    throw Error("ikc: no subject has the baseline task " + describe(baseline) +
                " (choose another with --baseline-speed / --baseline-incline)");
  }
  baseline_task_ = *baseline_index;
  const std::size_t n_tasks = tasks_.size();
  present_.assign(subject_count_ * n_tasks, 0);
  full_.assign(subject_count_ * n_tasks * kJointCount, Curve::Zero());
  validation_.assign(full_.size(), Curve::Zero());
  baseline_half_.assign(subject_count_ * kJointCount, Curve::Zero());
  task_sum_.assign(n_tasks * kJointCount, Curve::Zero());
  task_count_.assign(n_tasks, 0);
  std::vector<std::string> missing_baseline;
  for (std::size_t s = 0; s < subject_count_; ++s) {
    for (std::size_t t = 0; t < n_tasks; ++t) {
      const Trial* found = data.find(s, tasks_[t]);
      if (found == nullptr) {
        if (t == baseline_task_) missing_baseline.push_back(data.subjects()[s].id);
        continue;
      }
      const Trial& trial = checked_trial(data, s, found, settings.kind);
      const StrideSplit split = split_halves(trial.stride_count());
      present_[s * n_tasks + t] = 1;
      ++task_count_[t];
      for (Joint j : kIkcJoints) {
        const StrideBlock& block = trial.channels[index_of(ikc_channel(settings.kind, j))];
        const std::size_t i = slot(s, t, j);
        full_[i] = mean_of_strides(block);
        validation_[i] = mean_of_strides(block, split.validation);
        task_sum_[t * kJointCount + ikc_joint_slot(j)] += full_[i];
        if (t == baseline_task_) {
          baseline_half_[s * kJointCount + ikc_joint_slot(j)] =
              mean_of_strides(block, split.baseline);
        }
      }
    }
  }
  if (!missing_baseline.empty()) {
    throw Error("ikc: subject(s) " + join(missing_baseline) + " lack the baseline task " +
                describe(baseline) + "; every subject needs it for the predicted IKC");
  }
}

std::size_t IkcMeans::slot(std::size_t subject, std::size_t task, Joint joint) const {
  return (subject * tasks_.size() + task) * kJointCount + ikc_joint_slot(joint);
}

bool IkcMeans::has(std::size_t subject, std::size_t task) const {
  return present_[subject * tasks_.size() + task] != 0;
}

const Curve& IkcMeans::full_mean(std::size_t subject, std::size_t task, Joint joint) const {
  return full_[slot(subject, task, joint)];
}

const Curve& IkcMeans::validation_mean(std::size_t subject, std::size_t task, Joint joint) const {
  return validation_[slot(subject, task, joint)];
}

const Curve& IkcMeans::baseline_half_mean(std::size_t subject, Joint joint) const {
  return baseline_half_[subject * kJointCount + ikc_joint_slot(joint)];
}

Curve IkcMeans::leave_one_out_mean(std::size_t subject, std::size_t task, Joint joint) const {
  const double others = static_cast<double>(task_count_[task]) - 1.0;
  return (task_sum_[task * kJointCount + ikc_joint_slot(joint)] - full_mean(subject, task, joint)) /
         others;
}

Curve IkcMeans::contribution(std::size_t subject, std::size_t task, Joint joint) const {
  return full_mean(subject, task, joint) - leave_one_out_mean(subject, task, joint);
}

// ---- The study ---------------------------------------------------------------------------------

IkcStudy run_ikc_study(const Dataset& data, const IkcSettings& settings) {
  const IkcMeans means(data, settings);
  return run_ikc_study(data, means, settings);
}

IkcStudy run_ikc_study(const Dataset& data, const IkcMeans& means, const IkcSettings& settings) {
  IkcStudy study;
  study.settings = settings;
  study.baseline = means.tasks()[means.baseline_task()];
  study.source = data.source();
  study.synthetic = data.synthetic();
  for (const Subject& s : data.subjects()) study.subject_ids.push_back(s.id);
  std::vector<char> analysed(means.tasks().size(), 0);
  for (std::size_t t = 0; t < means.tasks().size(); ++t) {
    analysed[t] = means.subjects_with(t) >= 2;
    if (means.subjects_with(t) == 1) {
      study.notes.push_back("task " + describe(means.tasks()[t]) +
                            " skipped: only one subject has it, so it has no leave-one-out mean");
    }
    if (analysed[t]) study.tasks.push_back(means.tasks()[t]);
  }
  study.rows.reserve(means.subject_count() * study.tasks.size() * kJointCount);
  for (std::size_t s = 0; s < means.subject_count(); ++s) {
    // The prediction is the same for every task: compute it once per subject and joint.
    std::array<Curve, kJointCount> predicted;
    for (Joint j : kIkcJoints) {
      predicted[ikc_joint_slot(j)] =
          means.baseline_half_mean(s, j) - means.leave_one_out_mean(s, means.baseline_task(), j);
    }
    std::vector<std::string> lacking;
    for (std::size_t t = 0; t < means.tasks().size(); ++t) {
      if (!analysed[t]) continue;
      if (!means.has(s, t)) {
        lacking.push_back(describe(means.tasks()[t]));
        continue;
      }
      for (Joint j : kIkcJoints) {
        const Curve observed = means.validation_mean(s, t, j) - means.leave_one_out_mean(s, t, j);
        IkcRow row;
        row.subject = s;
        row.task = means.tasks()[t];
        row.joint = j;
        row.individualized_rmse = rms_difference(predicted[ikc_joint_slot(j)], observed);
        row.untuned_rmse = std::sqrt(observed.squaredNorm() / static_cast<double>(kPhasePoints));
        study.rows.push_back(row);
      }
    }
    if (!lacking.empty()) {
      study.notes.push_back("subject " + study.subject_ids[s] + " lacks " +
                            std::to_string(lacking.size()) + " walking task(s) (" + join(lacking) +
                            "); analysed on the " +
                            std::to_string(study.tasks.size() - lacking.size()) + " it has");
    }
  }
  return study;
}

}  // namespace legtune::analysis
