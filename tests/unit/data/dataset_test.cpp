#include <gtest/gtest.h>

#include <cmath>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/dataset.hpp"

namespace legtune::data {
namespace {

const int kN = static_cast<int>(kPhasePoints);

/// A trial whose every channel at stride j, phase k holds base + 10·j + k/1000.
Trial constant_trial(std::size_t subject, Task task, int strides, double base) {
  Trial t;
  t.subject = subject;
  t.task = task;
  for (auto& block : t.channels) {
    block.resize(kN, strides);
    for (int j = 0; j < strides; ++j) {
      for (int k = 0; k < kN; ++k) block(k, j) = base + 10.0 * j + k / 1000.0;
    }
  }
  t.stride_duration_s = Eigen::VectorXd::Constant(strides, 1.0);
  t.toe_off_phase = Eigen::VectorXd::Constant(strides, 0.6);
  return t;
}

Dataset three_subjects() {
  std::vector<Subject> subjects = {{"A", 60}, {"B", 70}, {"C", 80}};
  const Task level = walking_task(1.0, 0.0), up = walking_task(1.0, 5.0);
  std::vector<Trial> trials;
  trials.push_back(constant_trial(0, level, 2, 1.0));
  trials.push_back(constant_trial(1, level, 3, 2.0));
  trials.push_back(constant_trial(2, level, 4, 3.0));
  trials.push_back(constant_trial(0, up, 2, 5.0));
  trials.push_back(constant_trial(2, up, 2, 7.0));
  return Dataset(subjects, std::move(trials), "test", false);
}

TEST(Dataset, TasksSortedAndFindWithoutScan) {
  const Dataset d = three_subjects();
  ASSERT_EQ(d.tasks().size(), 2u);
  EXPECT_EQ(d.tasks()[0], walking_task(1.0, 0.0));
  EXPECT_EQ(d.tasks()[1], walking_task(1.0, 5.0));
  ASSERT_NE(d.find(1, walking_task(1.0, 0.0)), nullptr);
  EXPECT_EQ(d.find(1, walking_task(1.0, 0.0))->stride_count(), 3u);
  EXPECT_EQ(d.find(1, walking_task(1.0, 5.0)), nullptr);
  EXPECT_EQ(d.find(0, walking_task(0.8, 0.0)), nullptr);
  EXPECT_EQ(d.subject_index("C"), 2u);
  EXPECT_EQ(d.subject_index("Z"), std::nullopt);
}

TEST(Dataset, SubjectMeanIsMeanOfStrides) {
  const Dataset d = three_subjects();
  // Subject B, 3 strides: base 2 + 10·{0,1,2} → mean 12 (+k/1000).
  const Curve m = subject_mean(d, 1, walking_task(1.0, 0.0), Channel::kKneeAngle);
  EXPECT_NEAR(m[0], 12.0, 1e-12);
  EXPECT_NEAR(m[149], 12.149, 1e-12);
  EXPECT_THROW(subject_mean(d, 1, walking_task(1.0, 5.0), Channel::kKneeAngle), Error);
}

TEST(Dataset, LeaveOneOutMeanAveragesOtherSubjectsMeans) {
  const Dataset d = three_subjects();
  const Task level = walking_task(1.0, 0.0);
  // Subject means at phase 0: A = 1 + 5 = 6, B = 12, C = 3 + 15 = 18.
  EXPECT_NEAR(leave_one_out_mean(d, level, Channel::kAnkleMoment, 0)[0], (12 + 18) / 2.0, 1e-12);
  EXPECT_NEAR(leave_one_out_mean(d, level, Channel::kAnkleMoment, 1)[0], (6 + 18) / 2.0, 1e-12);
  EXPECT_NEAR(population_mean(d, level, Channel::kAnkleMoment)[0], 12.0, 1e-12);
  // Only A and C have the incline: the LOO of A there is C's mean alone.
  EXPECT_NEAR(leave_one_out_mean(d, walking_task(1.0, 5.0), Channel::kHipAngle, 0)[0], 12.0,
              1e-12);
  EXPECT_THROW(leave_one_out_mean(d, walking_task(2.0, 0.0), Channel::kHipAngle, 0), Error);
}

TEST(Dataset, SplitHalvesIsDeterministicFloor) {
  EXPECT_EQ(split_halves(30).baseline.size(), 15u);
  EXPECT_EQ(split_halves(31).baseline.size(), 15u);
  EXPECT_EQ(split_halves(31).validation.begin, 15u);
  EXPECT_EQ(split_halves(31).validation.size(), 16u);
  EXPECT_EQ(split_halves(1).baseline.size(), 0u);
  const Dataset d = three_subjects();
  const auto& block = d.find(2, walking_task(1.0, 0.0))->channel(Channel::kKneeAngle);
  const auto split = split_halves(4);
  EXPECT_NEAR(mean_of_strides(block, split.baseline)[0], 3 + 5, 1e-12);     // strides 0, 1
  EXPECT_NEAR(mean_of_strides(block, split.validation)[0], 3 + 25, 1e-12);  // strides 2, 3
  EXPECT_THROW(mean_of_strides(block, split_halves(1).baseline), Error);
}

TEST(Dataset, RejectsDuplicatesBadShapesAndNonFinite) {
  std::vector<Subject> s = {{"A", 60}};
  const Task level = walking_task(1.0, 0.0);
  {
    std::vector<Trial> trials = {constant_trial(0, level, 2, 0), constant_trial(0, level, 2, 0)};
    EXPECT_THROW(Dataset(s, trials, "t", false), Error);
  }
  {
    Trial t = constant_trial(0, level, 2, 0);
    t.channels[index_of(Channel::kKneeAngle)](3, 1) = std::nan("");
    try {
      Dataset(s, {t}, "t", false);
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("knee_angle"), std::string::npos);
    }
  }
  {
    Trial t = constant_trial(0, level, 2, 0);
    t.channels[index_of(Channel::kHipMoment)].resize(kN, 3);
    EXPECT_THROW(Dataset(s, {t}, "t", false), Error);
  }
  {
    Trial t = constant_trial(0, level, 2, 0);
    t.stride_duration_s[0] = -1;
    EXPECT_THROW(Dataset(s, {t}, "t", false), Error);
  }
  {
    Trial t = constant_trial(3, level, 2, 0);
    EXPECT_THROW(Dataset(s, {t}, "t", false), Error);
  }
}

TEST(Dataset, MissingChannelsAreReported) {
  std::vector<Subject> s = {{"A", 60}, {"B", 60}};
  Trial a = constant_trial(0, walking_task(1.0, 0.0), 2, 0);
  Trial b = constant_trial(1, walking_task(1.0, 0.0), 2, 0);
  a.channels[index_of(Channel::kThighAngle)].resize(kN, 0);
  b.channels[index_of(Channel::kThighAngle)].resize(kN, 0);
  b.channels[index_of(Channel::kVerticalGrf)].resize(kN, 0);
  const Dataset d(s, {a, b}, "t", false);
  EXPECT_EQ(d.missing_channels(), std::vector<Channel>{Channel::kThighAngle});
  EXPECT_EQ(d.partially_missing_channels(), std::vector<Channel>{Channel::kVerticalGrf});
  EXPECT_THROW(d.trials()[1].channel(Channel::kVerticalGrf), Error);
}

TEST(JointVelocity, PeriodicCentralDifferencesOnWalking) {
  Trial t = constant_trial(0, walking_task(1.0, 0.0), 1, 0);
  const double T = 1.2, amp = 0.5;
  auto& knee = t.channels[index_of(Channel::kKneeAngle)];
  for (int k = 0; k < kN; ++k) knee(k, 0) = amp * std::sin(2 * kPi * phase_at(k));
  t.stride_duration_s[0] = T;
  const StrideBlock v = joint_velocity(t, Channel::kKneeAngle);
  // Exact derivative 2π·amp·cos(2πs)/T; central differences err by (2πh)²/6 relative.
  const double rel = std::pow(2 * kPi / kN, 2) / 6;
  for (int k : {0, 37, 75, 149}) {
    const double exact = 2 * kPi * amp * std::cos(2 * kPi * phase_at(k)) / T;
    EXPECT_NEAR(v(k, 0), exact, rel * 2 * kPi * amp / T * 1.01);
  }
}

TEST(JointVelocity, OneSidedEndsForSitStandAreExactOnQuadratics) {
  Trial t = constant_trial(0, sit_stand_task(Activity::kSitToStand), 1, 0);
  auto& knee = t.channels[index_of(Channel::kKneeAngle)];
  for (int k = 0; k < kN; ++k) {
    const double s = phase_at(k);
    knee(k, 0) = 1.5 - 2.0 * s + 0.7 * s * s;
  }
  t.stride_duration_s[0] = 2.0;
  const StrideBlock v = joint_velocity(t, Channel::kKneeAngle);
  for (int k : {0, 1, 80, 148, 149}) {
    EXPECT_NEAR(v(k, 0), (-2.0 + 1.4 * phase_at(k)) / 2.0, 1e-10);
  }
}

TEST(JointVelocity, OneStrideOnItsFirstRowsOnly) {
  for (const Task task : {walking_task(1.0, 0.0), sit_stand_task(Activity::kStandToSit)}) {
    Trial t = constant_trial(0, task, 3, 0);
    auto& knee = t.channels[index_of(Channel::kKneeAngle)];
    for (int k = 0; k < kN; ++k) knee(k, 1) = std::sin(0.1 * k) + 0.01 * k * k;
    t.stride_duration_s[1] = 1.3;
    const StrideBlock all = joint_velocity(t, Channel::kKneeAngle);
    for (int rows : {0, 1, 77, kN - 1, kN}) {
      Eigen::VectorXd v = Eigen::VectorXd::Constant(kN, -99.0);
      stride_velocity(t, Channel::kKneeAngle, 1, v, rows);
      EXPECT_EQ(v.head(rows), all.col(1).head(rows)) << rows;
      EXPECT_TRUE((v.tail(kN - rows).array() == -99.0).all()) << rows;  // left as they were
    }
  }
}

TEST(ToeOff, DetectedFromForceElseEstimated) {
  Eigen::VectorXd grf = Eigen::VectorXd::Zero(kN);
  for (int k = 0; k < 93; ++k) grf[k] = 1.0;
  grf[2] = 0.0;  // a dropout in loading response must not count as toe-off
  ASSERT_TRUE(detect_toe_off(grf).has_value());
  EXPECT_NEAR(*detect_toe_off(grf), 93.0 / kN, 1e-12);
  EXPECT_FALSE(detect_toe_off(Eigen::VectorXd::Ones(kN)).has_value());
  EXPECT_GT(estimated_toe_off_phase(0.8), estimated_toe_off_phase(1.2));
  EXPECT_NEAR(estimated_stride_duration_s(1.0), 1.10, 1e-12);
  EXPECT_GT(estimated_stride_duration_s(0.8), estimated_stride_duration_s(1.2));
}

}  // namespace
}  // namespace legtune::data
