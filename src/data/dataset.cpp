#include "legtune/data/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "legtune/core/error.hpp"

namespace legtune::data {
namespace {

bool task_order(const Task& a, const Task& b) {
  if (a.activity != b.activity) return a.activity < b.activity;
  if (a.speed_mps != b.speed_mps) return a.speed_mps < b.speed_mps;
  return a.incline_deg < b.incline_deg;
}

std::string trial_name(const std::vector<Subject>& subjects, const Trial& t) {
  const std::string who = t.subject < subjects.size() ? subjects[t.subject].id : "?";
  return who + " " + describe(t.task);
}

void validate_trial(const std::vector<Subject>& subjects, const Trial& t) {
  if (t.subject >= subjects.size()) {
    throw_out_of_bounds("dataset", "trial subject index", static_cast<double>(t.subject), 0,
                        static_cast<double>(subjects.size()) - 1);
  }
  const std::string where = "dataset: " + trial_name(subjects, t);
  const auto n = static_cast<Eigen::Index>(t.stride_count());
  if (n == 0) throw Error(where + ": no strides");
  if (t.toe_off_phase.size() != n) {
    throw_unexpected(where, "toe_off_phase", std::to_string(n) + " values",
                     std::to_string(t.toe_off_phase.size()));
  }
  for (Channel c : kAllChannels) {
    const auto& block = t.channels[index_of(c)];
    if (block.cols() != 0 && block.cols() != n) {
      throw_unexpected(where, std::string(to_string(c)), std::to_string(n) + " strides",
                       std::to_string(block.cols()));
    }
    if (block.cols() != 0 && !block.allFinite()) {
      throw Error(where + ": " + std::string(to_string(c)) + " has NaN or Inf samples");
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double d = t.stride_duration_s[j];
    if (!std::isfinite(d) || d <= 0.0) {
      throw_unexpected(where, "stride_duration_s", "a positive finite duration",
                       format_number(d));
    }
  }
}

}  // namespace

const StrideBlock& Trial::channel(Channel c) const {
  const auto& block = channels[index_of(c)];
  if (block.cols() == 0) {
    throw Error("trial " + describe(task) + ": channel " + std::string(to_string(c)) +
                " is missing in this dataset");
  }
  return block;
}

Dataset::Dataset(std::vector<Subject> subjects, std::vector<Trial> trials, std::string source,
                 bool synthetic)
    : subjects_(std::move(subjects)),
      trials_(std::move(trials)),
      source_(std::move(source)),
      synthetic_(synthetic) {
  for (const Trial& t : trials_) {
    validate_trial(subjects_, t);
    tasks_.push_back(t.task);
  }
  std::sort(tasks_.begin(), tasks_.end(), task_order);
  tasks_.erase(std::unique(tasks_.begin(), tasks_.end()), tasks_.end());
  index_.assign(subjects_.size() * tasks_.size(), -1);
  for (std::size_t i = 0; i < trials_.size(); ++i) {
    const Trial& t = trials_[i];
    const std::size_t slot = t.subject * tasks_.size() + *task_index(t.task);
    if (index_[slot] >= 0) {
      throw Error("dataset: duplicate trial for " + trial_name(subjects_, t) +
                  " (each subject and task may appear once)");
    }
    index_[slot] = static_cast<int>(i);
  }
}

std::optional<std::size_t> Dataset::subject_index(std::string_view id) const {
  for (std::size_t i = 0; i < subjects_.size(); ++i) {
    if (subjects_[i].id == id) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> Dataset::task_index(const Task& task) const {
  const auto it = std::lower_bound(tasks_.begin(), tasks_.end(), task, task_order);
  if (it == tasks_.end() || *it != task) return std::nullopt;
  return static_cast<std::size_t>(it - tasks_.begin());
}

const Trial* Dataset::find(std::size_t subject, std::size_t task) const {
  if (subject >= subjects_.size() || task >= tasks_.size()) return nullptr;
  const int i = index_[subject * tasks_.size() + task];
  return i < 0 ? nullptr : &trials_[static_cast<std::size_t>(i)];
}

const Trial* Dataset::find(std::size_t subject, const Task& task) const {
  const auto ti = task_index(task);
  return ti ? find(subject, *ti) : nullptr;
}

std::vector<Task> Dataset::walking_tasks() const {
  std::vector<Task> out;
  for (const Task& t : tasks_) {
    if (t.activity == Activity::kWalk) out.push_back(t);
  }
  return out;
}

std::vector<Channel> Dataset::missing_channels() const {
  std::vector<Channel> out;
  for (Channel c : kAllChannels) {
    const bool any = std::any_of(trials_.begin(), trials_.end(),
                                 [c](const Trial& t) { return t.has(c); });
    if (!any) out.push_back(c);
  }
  return out;
}

std::vector<Channel> Dataset::partially_missing_channels() const {
  std::vector<Channel> out;
  for (Channel c : kAllChannels) {
    const auto with = std::count_if(trials_.begin(), trials_.end(),
                                    [c](const Trial& t) { return t.has(c); });
    if (with > 0 && static_cast<std::size_t>(with) < trials_.size()) out.push_back(c);
  }
  return out;
}

// ---- Queries -----------------------------------------------------------------------------------

StrideSplit split_halves(std::size_t stride_count) {
  const std::size_t half = stride_count / 2;
  return StrideSplit{{0, half}, {half, stride_count}};
}

Curve mean_of_strides(const StrideBlock& block, StrideRange range) {
  if (range.size() == 0 || range.end > static_cast<std::size_t>(block.cols())) {
    throw Error("mean_of_strides: stride range [" + std::to_string(range.begin) + ", " +
                std::to_string(range.end) + ") is empty or beyond " +
                std::to_string(block.cols()) + " strides");
  }
  const auto first = static_cast<Eigen::Index>(range.begin);
  const auto count = static_cast<Eigen::Index>(range.size());
  return block.middleCols(first, count).rowwise().mean();
}

Curve mean_of_strides(const StrideBlock& block) {
  return mean_of_strides(block, StrideRange{0, static_cast<std::size_t>(block.cols())});
}

Curve subject_mean(const Dataset& data, std::size_t subject, const Task& task, Channel channel) {
  const Trial* t = data.find(subject, task);
  if (t == nullptr) {
    const std::string who = subject < data.subjects().size() ? data.subjects()[subject].id : "?";
    throw Error("dataset: subject " + who + " has no trial at " + describe(task));
  }
  return mean_of_strides(t->channel(channel));
}

Curve leave_one_out_mean(const Dataset& data, const Task& task, Channel channel,
                         std::size_t excluded_subject) {
  const auto ti = data.task_index(task);
  Curve sum = Curve::Zero();
  std::size_t count = 0;
  for (std::size_t s = 0; ti && s < data.subjects().size(); ++s) {
    if (s == excluded_subject) continue;
    if (const Trial* t = data.find(s, *ti); t != nullptr && t->has(channel)) {
      sum += mean_of_strides(t->channels[index_of(channel)]);
      ++count;
    }
  }
  if (count == 0) {
    throw Error("dataset: no other subject has " + std::string(to_string(channel)) + " at " +
                describe(task) + " for a leave-one-out mean");
  }
  return sum / static_cast<double>(count);
}

Curve population_mean(const Dataset& data, const Task& task, Channel channel) {
  return leave_one_out_mean(data, task, channel, data.subjects().size());
}

void stride_velocity(const Trial& trial, Channel angle, Eigen::Index stride,
                     Eigen::Ref<Eigen::VectorXd> out, int rows) {
  const auto x = trial.channel(angle).col(stride);
  const Eigen::Index n = static_cast<Eigen::Index>(kPhasePoints);
  const Eigen::Index end = std::clamp<Eigen::Index>(rows, 0, n);
  if (end == 0) return;
  // d/ds over 2 samples = (x[k+1] − x[k−1]) · 150 / 2, then divided by the duration: one factor.
  const double scale = static_cast<double>(kPhasePoints) / (2.0 * trial.stride_duration_s[stride]);
  for (Eigen::Index k = 1; k < std::min(end, n - 1); ++k) out[k] = (x[k + 1] - x[k - 1]) * scale;
  const bool periodic = trial.task.activity == Activity::kWalk;
  out[0] = periodic ? (x[1] - x[n - 1]) * scale : (-3 * x[0] + 4 * x[1] - x[2]) * scale;
  if (end < n) return;
  out[n - 1] =
      periodic ? (x[0] - x[n - 2]) * scale : (3 * x[n - 1] - 4 * x[n - 2] + x[n - 3]) * scale;
}

StrideBlock joint_velocity(const Trial& trial, Channel angle) {
  const StrideBlock& theta = trial.channel(angle);
  StrideBlock out(static_cast<Eigen::Index>(kPhasePoints), theta.cols());
  for (Eigen::Index j = 0; j < theta.cols(); ++j) stride_velocity(trial, angle, j, out.col(j));
  return out;
}

std::optional<double> detect_toe_off(const Eigen::Ref<const Eigen::VectorXd>& grf,
                                     double threshold_bw) {
  const auto start = static_cast<Eigen::Index>(0.2 * static_cast<double>(grf.size()));
  for (Eigen::Index k = start; k < grf.size(); ++k) {
    if (grf[k] < threshold_bw) return static_cast<double>(k) / static_cast<double>(grf.size());
  }
  return std::nullopt;
}

double estimated_toe_off_phase(double speed_mps) { return 0.62 - 0.05 * (speed_mps - 0.8); }

double estimated_stride_duration_s(double speed_mps) {
  return 1.10 * std::pow(std::max(speed_mps, 0.1), -0.6);
}

}  // namespace legtune::data
