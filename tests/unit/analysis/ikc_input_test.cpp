#include <gtest/gtest.h>

#include <string>

#include "legtune/analysis/ikc.hpp"
#include "legtune/analysis/ikc_report.hpp"
#include "legtune/core/error.hpp"
#include "tiny_dataset.hpp"

namespace legtune::analysis {

using data::Channel;
using data::Dataset;
using data::index_of;
using data::Subject;
using data::Trial;

namespace {

using test::kBaseline;
using test::kUphill;
using test::make_dataset;
using test::TinyTrial;

std::string error_of(const Dataset& d, const IkcSettings& s = {}) {
  try {
    run_ikc_study(d, s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(IkcInput, FewerThanThreeSubjectsIsAnError) {
  const Dataset d = make_dataset(2, {{0, kBaseline, {1, 2}}, {1, kBaseline, {3, 4}}});
  const std::string e = error_of(d);
  EXPECT_NE(e.find("at least 3 subjects"), std::string::npos) << e;
  EXPECT_NE(e.find("has 2"), std::string::npos) << e;
}

TEST(IkcInput, ASubjectMissingTheBaselineTaskIsNamed) {
  const Dataset d = make_dataset(
      3,
      {{0, kBaseline, {1, 2}}, {1, kBaseline, {3, 4}}, {2, kUphill, {3, 4}}, {0, kUphill, {1, 2}}});
  const std::string e = error_of(d);
  EXPECT_NE(e.find("S3"), std::string::npos) << e;
  EXPECT_NE(e.find("baseline task walk 1.0 m/s"), std::string::npos) << e;
}

TEST(IkcInput, AnAbsentBaselineTaskIsNamed) {
  IkcSettings s;
  s.baseline_speed_mps = 1.2;
  const std::string e = error_of(make_dataset(3, test::hand_trials()), s);
  EXPECT_NE(e.find("no subject has the baseline task walk 1.2 m/s"), std::string::npos) << e;
}

TEST(IkcInput, FewerThanTwoStridesToSplitIsNamed) {
  auto trials = test::hand_trials();
  trials[5].ankle_strides = {6};  // S3 at +5 deg: one stride
  const std::string e = error_of(make_dataset(3, trials));
  EXPECT_NE(e.find("S3"), std::string::npos) << e;
  EXPECT_NE(e.find("1 stride(s) at walk 1.0 m/s +5 deg"), std::string::npos) << e;
  EXPECT_NE(e.find("at least 2"), std::string::npos) << e;
}

TEST(IkcInput, AMissingChannelIsNamed) {
  auto trials = test::hand_trials();
  std::vector<Trial> built;
  for (const auto& t : trials) built.push_back(test::make_trial(t));
  built[2].channels[index_of(Channel::kHipMoment)].resize(static_cast<Eigen::Index>(kPhasePoints),
                                                          0);
  std::vector<Subject> subjects = {{"S1", 70}, {"S2", 70}, {"S3", 70}};
  const Dataset d(subjects, built, "test", false);
  const std::string e = error_of(d);
  EXPECT_NE(e.find("hip_moment"), std::string::npos) << e;
  EXPECT_NE(e.find("S2"), std::string::npos) << e;
}

TEST(IkcInput, SubjectsLackingNonBaselineTasksAreAnalysedOnWhatTheyHave) {
  auto trials = test::hand_trials();
  trials.push_back({3, kBaseline, {2, 2}});  // S4 has only the baseline task
  const Dataset d = make_dataset(4, trials);
  const IkcReport r = analyse_ikc(d);
  std::size_t s4_rows = 0;
  for (const IkcRow& row : r.study.rows) s4_rows += row.subject == 3;
  EXPECT_EQ(s4_rows, 3u);  // one task × three joints
  ASSERT_EQ(r.study.notes.size(), 1u);
  EXPECT_NE(r.study.notes[0].find("S4 lacks 1 walking task(s) (walk 1.0 m/s +5 deg)"),
            std::string::npos)
      << r.study.notes[0];
  EXPECT_NE(ikc_report_text(r).find("S4 lacks"), std::string::npos);
  EXPECT_EQ(ikc_report_json(r)["notes"].size(), 1u);
  // The table cell of S4 is over its one task.
  EXPECT_EQ(r.summary.all.cells[3][0].tasks, 1u);
  // LOO means are over the other subjects that HAVE the task. S1 at +5 deg: S2 and S3 only,
  // (1 + 3)/2 = 2, observed 4 − 2 = 2 as without S4. S1 at the baseline: S2, S3 and S4 (full
  // mean 2): (1 + 4 + 2)/3 = 7/3, observed 3 − 7/3 = 2/3.
  for (const IkcRow& row : r.study.rows) {
    if (row.subject != 0 || row.joint != Joint::kAnkle) continue;
    EXPECT_NEAR(row.untuned_rmse, row.task == kUphill ? 2.0 : 2.0 / 3.0, 1e-12);
  }
}

TEST(IkcInput, ATaskOnlyOneSubjectHasIsSkippedAndNoted) {
  auto trials = test::hand_trials();
  trials.push_back({0, walking_task(1.0, 10.0), {1, 2}});
  const IkcStudy s = run_ikc_study(make_dataset(3, trials));
  EXPECT_EQ(s.tasks.size(), 2u);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes[0].find("+10 deg skipped"), std::string::npos) << s.notes[0];
}

}  // namespace
}  // namespace legtune::analysis
