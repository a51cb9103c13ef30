#include "legtune/fit/training_set.hpp"

#include <vector>

#include "legtune/core/error.hpp"
#include "legtune/core/gait_model.hpp"

namespace legtune::fit {

using data::angle_channel;
using data::Channel;
using data::Dataset;
using data::joint_velocity;
using data::mean_of_strides;
using data::moment_channel;
using data::StrideBlock;
using data::Trial;

namespace {

void append(StrideBlock& to, const StrideBlock& block) {
  const Eigen::Index at = to.cols();
  to.conservativeResize(Eigen::NoChange, at + block.cols());
  to.middleCols(at, block.cols()) = block;
}

TrainingStrides pooled(const std::vector<const Trial*>& trials, Joint joint) {
  TrainingStrides out;
  Eigen::Index n = 0;
  for (const Trial* t : trials) n += static_cast<Eigen::Index>(t->stride_count());
  out.toe_off_phase.resize(n);
  Eigen::Index at = 0;
  for (const Trial* t : trials) {
    append(out.angle, t->channel(angle_channel(joint)));
    append(out.velocity, joint_velocity(*t, angle_channel(joint)));
    append(out.moment, t->channel(moment_channel(joint)));
    if (t->has(Channel::kThighAngle)) append(out.thigh, t->channel(Channel::kThighAngle));
    out.toe_off_phase.segment(at, t->toe_off_phase.size()) = t->toe_off_phase;
    at += t->toe_off_phase.size();
  }
  if (out.thigh.cols() != n)
    out.thigh.resize(static_cast<int>(kPhasePoints), 0);  // not in every trial
  return out;
}

/// One column: the mean over trials of each trial's stride mean (every subject weighs the same).
TrainingStrides population_mean_of(const std::vector<const Trial*>& trials, Joint joint) {
  TrainingStrides out;
  for (StrideBlock* b : {&out.angle, &out.velocity, &out.moment, &out.thigh}) {
    b->setZero(static_cast<int>(kPhasePoints), 1);
  }
  double toe_off = 0.0;
  for (const Trial* t : trials) {
    out.angle.col(0) += mean_of_strides(t->channel(angle_channel(joint)));
    out.velocity.col(0) += mean_of_strides(joint_velocity(*t, angle_channel(joint)));
    out.moment.col(0) += mean_of_strides(t->channel(moment_channel(joint)));
    if (t->has(Channel::kThighAngle))
      out.thigh.col(0) += mean_of_strides(t->channel(Channel::kThighAngle));
    toe_off += t->toe_off_phase.mean();
  }
  const double n = static_cast<double>(trials.size());
  for (StrideBlock* b : {&out.angle, &out.velocity, &out.moment, &out.thigh}) *b /= n;
  out.toe_off_phase = Eigen::VectorXd::Constant(1, toe_off / n);
  return out;
}

}  // namespace

std::string_view to_string(TrainingSource source) {
  switch (source) {
    case TrainingSource::kPooledStrides:
      return "pooled_strides";
    case TrainingSource::kPopulationMean:
      return "population_mean";
    case TrainingSource::kOneSubject:
      return "one_subject";
  }
  return "?";
}

TrainingSource parse_training_source(std::string_view text) {
  for (auto s : {TrainingSource::kPooledStrides, TrainingSource::kPopulationMean,
                 TrainingSource::kOneSubject}) {
    if (to_string(s) == text) return s;
  }
  throw_unexpected("training set", "source", "pooled_strides, population_mean or one_subject",
                   std::string(text));
}

std::vector<const Trial*> selected_trials(const Dataset& data, const Task& task,
                                          const TrainingSelection& selection) {
  std::vector<const Trial*> out;
  if (selection.source == TrainingSource::kOneSubject) {
    const auto s = data.subject_index(selection.subject_id);
    if (!s)
      throw Error("training set: subject_id = '" + selection.subject_id +
                  "' is not in the dataset");
    if (const Trial* t = data.find(*s, task)) out.push_back(t);
  } else {
    for (std::size_t s = 0; s < data.subjects().size(); ++s) {
      if (const Trial* t = data.find(s, task)) out.push_back(t);
    }
  }
  if (out.empty())
    throw Error("training set: no selected subject has a trial at " + describe(task));
  return out;
}

TaskKinematics mean_kinematics(const Dataset& data, const Task& task,
                               const TrainingSelection& selection) {
  TaskKinematics out;
  out.task = task;
  for (auto* c : {&out.angle[0], &out.angle[1], &out.velocity[0], &out.velocity[1]}) c->setZero();
  out.thigh.setZero();
  int with_thigh = 0;
  for (const Trial* t : selected_trials(data, task, selection)) {
    for (Joint j : kProsthesisJoints) {
      const auto i = static_cast<std::size_t>(prosthesis_index(j));
      out.angle[i] += mean_of_strides(t->channel(angle_channel(j)));
      out.velocity[i] += mean_of_strides(joint_velocity(*t, angle_channel(j)));
    }
    if (t->has(Channel::kThighAngle)) {
      out.thigh += mean_of_strides(t->channel(Channel::kThighAngle));
      ++with_thigh;
    }
    out.stride_period_s += t->stride_duration_s.mean();
    ++out.subjects;
  }
  if (out.subjects > 0) out.stride_period_s /= out.subjects;
  for (auto* c : {&out.angle[0], &out.angle[1], &out.velocity[0], &out.velocity[1]})
    *c /= out.subjects;
  if (with_thigh > 0) out.thigh /= with_thigh;
  return out;
}

TrainingStrides training_strides(const Dataset& data, const Task& task, Joint joint,
                                 const TrainingSelection& selection) {
  const auto trials = selected_trials(data, task, selection);
  return selection.source == TrainingSource::kPopulationMean ? population_mean_of(trials, joint)
                                                             : pooled(trials, joint);
}

}  // namespace legtune::fit
