#include <gtest/gtest.h>

#include <cmath>

#include "legtune/analysis/ikc.hpp"
#include "legtune/analysis/ikc_report.hpp"
#include "legtune/analysis/ikc_summary.hpp"
#include "tiny_dataset.hpp"

namespace legtune::analysis {

using data::Dataset;

namespace {

// Three subjects S1..S3, tasks B = level 1.0 m/s (baseline) and T = +5 deg 1.0 m/s, two strides
// each. Ankle moment strides (constant curves, N·m/kg):
//        B       T
//   S1  [1, 3]  [2, 4]
//   S2  [0, 2]  [1, 1]
//   S3  [4, 4]  [0, 6]
// Full-stride means:          S1: B 2, T 3    S2: B 1, T 1    S3: B 4, T 3
// Baseline half (stride 1, ⌊2/2⌋ = 1) at B:  S1 1, S2 0, S3 4
// Validation half (stride 2):  S1: B 3, T 4   S2: B 2, T 1    S3: B 4, T 6
// LOO means (other subjects' full means):
//   at B: S1 (1+4)/2 = 2.5   S2 (2+4)/2 = 3   S3 (2+1)/2 = 1.5
//   at T: S1 (1+3)/2 = 2     S2 (3+3)/2 = 3   S3 (3+1)/2 = 2
// Predicted IKC = baseline half at B − LOO at B:  S1 −1.5, S2 −3, S3 2.5
// Observed IKC  = validation half − LOO:
//   S1: B 0.5, T 2     S2: B −1, T −2     S3: B 2.5, T 4
// Constant curves, so RMSE over the 150 points = |predicted − observed|:
//   individualized  S1: B 2, T 3.5     S2: B 2, T 1     S3: B 0, T 1.5
//   un-tuned |obs|  S1: B 0.5, T 2     S2: B 1, T 2     S3: B 2.5, T 4
// Knee: ankle value on the first 75 points, 0 on the other 75 → RMSE = ankle RMSE / √2.
// Hip: twice the ankle → RMSE = 2 × ankle RMSE.
struct Expected {
  std::size_t subject;
  Task task;
  double individualized;
  double untuned;
};
const Expected kAnkle[] = {
    {0, test::kBaseline, 2.0, 0.5}, {0, test::kUphill, 3.5, 2.0},
    {1, test::kBaseline, 2.0, 1.0}, {1, test::kUphill, 1.0, 2.0},
    {2, test::kBaseline, 0.0, 2.5}, {2, test::kUphill, 1.5, 4.0},
};

const IkcRow& find_row(const IkcStudy& s, std::size_t subject, const Task& task, Joint joint) {
  for (const IkcRow& r : s.rows) {
    if (r.subject == subject && r.task == task && r.joint == joint) return r;
  }
  throw std::runtime_error("row not found");
}

TEST(IkcHand, RmsesMatchTheHandComputation) {
  const Dataset data = test::make_dataset(3, test::hand_trials());
  const IkcStudy s = run_ikc_study(data);
  ASSERT_EQ(s.rows.size(), 3u * 2u * 3u);
  EXPECT_EQ(s.tasks.size(), 2u);
  EXPECT_TRUE(s.notes.empty());
  for (const Expected& e : kAnkle) {
    const IkcRow& a = find_row(s, e.subject, e.task, Joint::kAnkle);
    EXPECT_NEAR(a.individualized_rmse, e.individualized, 1e-12) << e.subject;
    EXPECT_NEAR(a.untuned_rmse, e.untuned, 1e-12) << e.subject;
    const IkcRow& k = find_row(s, e.subject, e.task, Joint::kKnee);
    EXPECT_NEAR(k.individualized_rmse, e.individualized / std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(k.untuned_rmse, e.untuned / std::sqrt(2.0), 1e-12);
    const IkcRow& h = find_row(s, e.subject, e.task, Joint::kHip);
    EXPECT_NEAR(h.individualized_rmse, 2.0 * e.individualized, 1e-12);
    EXPECT_NEAR(h.untuned_rmse, 2.0 * e.untuned, 1e-12);
  }
}

// Appendix-table cells (mean over the two tasks), ankle:
//   S1: individualized (2 + 3.5)/2 = 2.75, un-tuned (0.5 + 2)/2 = 1.25
//   S2: (2 + 1)/2 = 1.5, (1 + 2)/2 = 1.5
//   S3: (0 + 1.5)/2 = 0.75, (2.5 + 4)/2 = 3.25
// Average over subjects: individualized 5/3, un-tuned 6/3 = 2; improvement 1/3 (16.67 %).
// Baseline method wins (strictly) only for S3: share 1/3 for each joint, so 1/3 overall.
TEST(IkcHand, SummaryMatchesTheHandComputation) {
  const Dataset data = test::make_dataset(3, test::hand_trials());
  const IkcSummary sum = summarize_ikc(run_ikc_study(data));
  const std::size_t ankle = ikc_joint_slot(Joint::kAnkle);
  EXPECT_NEAR(sum.all.cells[0][ankle].individualized, 2.75, 1e-12);
  EXPECT_NEAR(sum.all.cells[0][ankle].untuned, 1.25, 1e-12);
  EXPECT_NEAR(sum.all.cells[2][ankle].untuned, 3.25, 1e-12);
  EXPECT_NEAR(sum.all.joints[ankle].average.individualized, 5.0 / 3.0, 1e-12);
  EXPECT_NEAR(sum.all.joints[ankle].average.untuned, 2.0, 1e-12);
  EXPECT_NEAR(sum.all.joints[ankle].improvement.abs, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(sum.all.joints[ankle].improvement.pct, 100.0 / 6.0, 1e-10);
  EXPECT_NEAR(sum.all.share_improved, 1.0 / 3.0, 1e-12);
  // By incline: at +5 deg alone, S2 (1 < 2) and S3 (1.5 < 4) win, S1 (3.5 > 2) does not.
  ASSERT_EQ(sum.by_incline.size(), 2u);
  EXPECT_EQ(sum.by_incline[1].incline_deg, 5.0);
  EXPECT_NEAR(sum.by_incline[1].share_improved, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(sum.by_incline[1].joints[ankle].average.individualized, 6.0 / 3.0, 1e-12);
  ASSERT_EQ(sum.by_speed.size(), 1u);
  EXPECT_NEAR(sum.by_speed[0].share_improved, 1.0 / 3.0, 1e-12);
}

// Paired differences individualized − un-tuned (ankle): 1.5, 1.5, 1, −1, −2.5, −2.5.
// Mean −1/3; Σ(d − mean)² = 18.3333; s² = 3.6667; se = √(3.6667/6) = 0.781736;
// t = −0.333333 / 0.781736 = −0.426401, df = 5. The hip's differences are 2× the ankle's: same t.
TEST(IkcHand, PairedTTestMatchesTheHandComputation) {
  const Dataset data = test::make_dataset(3, test::hand_trials());
  const IkcReport r = analyse_ikc(data);
  const TTestResult& t = r.statistics.ttest[ikc_joint_slot(Joint::kAnkle)];
  EXPECT_NEAR(t.t, -0.426401, 1e-6);
  EXPECT_EQ(t.df, 5.0);
  EXPECT_NEAR(r.statistics.ttest[ikc_joint_slot(Joint::kHip)].t, t.t, 1e-12);
  // 18 rows × 2 methods; subject 2 df, speed 0 (one speed), incline 1, joint 2, method 1.
  EXPECT_EQ(r.statistics.anova.observations, 36u);
  EXPECT_EQ(r.statistics.anova.effects[1].df, 0.0);
  EXPECT_EQ(r.statistics.anova.residual.df, 36.0 - 7.0);
}

// Per-subject paired test (ankle), over the cells above: d = individualized − un-tuned per
// subject = 1.5, 0, −2.5; mean −1/3; Σ(d − mean)² = 49/6; s² = 49/12; se = √(49/36) = 7/6;
// t = (−1/3) / (7/6) = −2/7, df = 2. Rows: individualized below un-tuned in S2 T, S3 B, S3 T:
// 3 of 6 rows per joint, so share_improved_rows = 1/2 (the cells give 1/3).
TEST(IkcHand, PerSubjectTestAndRowShareMatchTheHandComputation) {
  const Dataset data = test::make_dataset(3, test::hand_trials());
  const IkcReport r = analyse_ikc(data);
  const TTestResult& t = r.statistics.ttest_subjects[ikc_joint_slot(Joint::kAnkle)];
  EXPECT_NEAR(t.t, -2.0 / 7.0, 1e-12);
  EXPECT_EQ(t.df, 2.0);
  EXPECT_EQ(t.pairs, 3u);
  EXPECT_NEAR(r.summary.all.share_improved_rows, 0.5, 1e-12);
  EXPECT_NEAR(r.summary.all.share_improved, 1.0 / 3.0, 1e-12);
  const nlohmann::json j = ikc_report_json(r);
  EXPECT_NEAR(j["ttest_subjects"]["ankle"]["t"].get<double>(), -2.0 / 7.0, 1e-12);
  EXPECT_EQ(j["ttest_subjects"]["ankle"]["df"].get<double>(), 2.0);
  EXPECT_NEAR(j["share_improved_rows"].get<double>(), 0.5, 1e-12);
}

}  // namespace
}  // namespace legtune::analysis
