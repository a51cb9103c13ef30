#pragma once
#include <string>
#include <vector>

#include "legtune/data/dataset.hpp"

// Small hand-made data sets for the IKC tests. Every stride of the ankle moment is a constant
// curve; the knee moment is the ankle value over the first half of the phase grid and 0 over the
// second; the hip moment is twice the ankle value. So, for any IKC difference e of the ankle,
// the knee's RMSE is |e|/√2 and the hip's 2|e|: the hand computation is done once, for the ankle.

namespace legtune::test {

struct TinyTrial {
  std::size_t subject;
  Task task;
  std::vector<double> ankle_strides;  ///< one constant value per stride
};

inline data::Trial make_trial(const TinyTrial& t) {
  data::Trial trial;
  trial.subject = t.subject;
  trial.task = t.task;
  const auto n = static_cast<Eigen::Index>(t.ankle_strides.size());
  const auto rows = static_cast<Eigen::Index>(kPhasePoints);
  data::StrideBlock ankle(rows, n), knee(rows, n), hip(rows, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double v = t.ankle_strides[static_cast<std::size_t>(j)];
    ankle.col(j).setConstant(v);
    knee.col(j).setZero();
    knee.col(j).head(rows / 2).setConstant(v);
    hip.col(j).setConstant(2.0 * v);
  }
  trial.channels[data::index_of(data::Channel::kAnkleMoment)] = ankle;
  trial.channels[data::index_of(data::Channel::kKneeMoment)] = knee;
  trial.channels[data::index_of(data::Channel::kHipMoment)] = hip;
  trial.stride_duration_s = Eigen::VectorXd::Constant(n, 1.1);
  trial.toe_off_phase = Eigen::VectorXd::Constant(n, 0.6);
  return trial;
}

inline data::Dataset make_dataset(std::size_t subjects, const std::vector<TinyTrial>& trials) {
  std::vector<data::Subject> s;
  for (std::size_t i = 0; i < subjects; ++i) {
    std::string id = "S";
    id += std::to_string(i + 1);
    s.push_back({id, 70.0});
  }
  std::vector<data::Trial> t;
  for (const TinyTrial& tt : trials) t.push_back(make_trial(tt));
  return data::Dataset(std::move(s), std::move(t), "hand-made test data", false);
}

inline const Task kBaseline = walking_task(1.0, 0.0);
inline const Task kUphill = walking_task(1.0, 5.0);

/// The hand-checked design: three subjects, two tasks, two strides each (see ikc_hand_test.cpp).
inline std::vector<TinyTrial> hand_trials() {
  return {
      {0, kBaseline, {1, 3}}, {0, kUphill, {2, 4}},   {1, kBaseline, {0, 2}},
      {1, kUphill, {1, 1}},   {2, kBaseline, {4, 4}}, {2, kUphill, {0, 6}},
  };
}

}  // namespace legtune::test
