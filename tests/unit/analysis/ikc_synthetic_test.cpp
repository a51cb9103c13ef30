#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "legtune/analysis/ikc.hpp"
#include "legtune/analysis/ikc_report.hpp"
#include "legtune/data/synthetic.hpp"
#include "paper_table.hpp"

namespace legtune::analysis {

using data::Channel;
using data::Curve;
using data::Dataset;
using data::generate_synthetic_population;
using data::kSyntheticLabel;
using data::leave_one_out_mean;
using data::mean_of_strides;
using data::split_halves;
using data::subject_mean;
using data::SyntheticSettings;
using data::Trial;

namespace {

// The synthetic population is generated once for the whole suite (it takes ~1 s).
class IkcSynthetic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = std::make_unique<Dataset>(generate_synthetic_population());
  }
  static void TearDownTestSuite() { data_.reset(); }
  static std::unique_ptr<Dataset> data_;
};
std::unique_ptr<Dataset> IkcSynthetic::data_;

TEST_F(IkcSynthetic, BaselineMethodImprovesTheFitForEveryJointKinetic) {
  const IkcReport r = analyse_ikc(*data_);
  EXPECT_EQ(r.study.rows.size(), 10u * 15u * 3u);
  for (std::size_t j = 0; j < kIkcJoints.size(); ++j) {
    const JointSummary& js = r.summary.all.joints[j];
    EXPECT_GT(js.improvement.abs, 0.0) << to_string(kIkcJoints[j]);
    EXPECT_LT(r.statistics.ttest[j].p, 0.05) << to_string(kIkcJoints[j]);
    EXPECT_LT(r.statistics.tukey_method[j].p_adjusted, 0.05);
    EXPECT_GT(r.statistics.tukey_method[j].difference, 0.0);
  }
  EXPECT_GT(r.summary.all.share_improved, 0.5);
  // The method factor of the ANOVA is significant, as in the paper.
  EXPECT_EQ(r.statistics.anova.effects[4].source, "method");
  EXPECT_LT(r.statistics.anova.effects[4].p, 0.05);
}

// The default population is calibrated to the paper's Appendix table (paper_table.hpp): the
// averages of its individualized and LOO rows, the share of improved (subject, joint) cells it
// gives (26 of 30) and the "76 %" of its text, read as (subject, task, joint) rows, and the spread
// of its subjects. Targets (docs/synthetic-population.md): each average within 10 % of the
// paper's, cells 87 ± 7 %, rows 76 ± 6 %.
constexpr double kAverageTolerance = 0.10;

TEST_F(IkcSynthetic, AveragesWithinTenPercentOfThePapersTable) {
  const IkcReport r = analyse_ikc(*data_);
  for (const paper::JointRows& table : paper::kJoints) {
    const MethodMeans& m = r.summary.all.joints[ikc_joint_slot(table.joint)].average;
    EXPECT_NEAR(m.individualized / paper::mean(*table.walk), 1.0, kAverageTolerance)
        << to_string(table.joint) << " individualized " << m.individualized;
    EXPECT_NEAR(m.untuned / paper::mean(*table.loo), 1.0, kAverageTolerance)
        << to_string(table.joint) << " LOO " << m.untuned;
  }
}

TEST_F(IkcSynthetic, SharesImprovedInThePapersBands) {
  const IkcReport r = analyse_ikc(*data_);
  EXPECT_NEAR(r.summary.all.share_improved, 0.87, 0.07);
  EXPECT_NEAR(r.summary.all.share_improved_rows, 0.76, 0.06);
  // As AB07 in the paper: some subject gains nothing at some joint.
  bool someone_gains_nothing = false;
  for (const auto& subject : r.summary.all.cells) {
    for (const MethodMeans& cell : subject) {
      someone_gains_nothing |= cell.individualized >= cell.untuned;
    }
  }
  EXPECT_TRUE(someone_gains_nothing);
}

TEST_F(IkcSynthetic, SpreadOverSubjectsLikeThePapersTable) {
  // The subjects differ as much as the paper's do: per joint and method, the coefficient of
  // variation of the subjects' cells within a factor 1.5 of the table's (paper 0.18–0.40).
  const IkcReport r = analyse_ikc(*data_);
  for (const paper::JointRows& table : paper::kJoints) {
    for (bool individualized : {true, false}) {
      std::vector<double> cells;
      for (const auto& subject : r.summary.all.cells) {
        const MethodMeans& m = subject[ikc_joint_slot(table.joint)];
        cells.push_back(individualized ? m.individualized : m.untuned);
      }
      const std::vector<double>& published = individualized ? *table.walk : *table.loo;
      const double ratio =
          paper::coefficient_of_variation(cells) / paper::coefficient_of_variation(published);
      EXPECT_GT(ratio, 1.0 / 1.5) << to_string(table.joint) << " " << individualized;
      EXPECT_LT(ratio, 1.5) << to_string(table.joint) << " " << individualized;
    }
  }
}

TEST_F(IkcSynthetic, AnovaFactorsSignificantAsInThePaper) {
  // The paper: subject, incline, joint and method significant, velocity not.
  const IkcReport r = analyse_ikc(*data_);
  for (const AnovaRow& e : r.statistics.anova.effects) {
    if (e.source == "speed") {
      EXPECT_GT(e.p, 0.05) << e.source;
    } else {
      EXPECT_LT(e.p, 0.05) << e.source;
    }
  }
  for (const TTestResult& t : r.statistics.ttest_subjects) EXPECT_LT(t.p, 0.05);
}

TEST_F(IkcSynthetic, BaselineMethodImprovesTheFitForEveryJointKinematic) {
  IkcSettings s;
  s.kind = IkcKind::kKinematic;
  const IkcReport r = analyse_ikc(*data_, s);
  for (std::size_t j = 0; j < kIkcJoints.size(); ++j) {
    EXPECT_GT(r.summary.all.joints[j].improvement.abs, 0.0) << to_string(kIkcJoints[j]);
    EXPECT_LT(r.statistics.ttest[j].p, 0.05) << to_string(kIkcJoints[j]);
  }
  const auto j = ikc_report_json(r);
  EXPECT_EQ(j["units"]["rmse"], "deg");
  // Degrees at the edge: the JSON average is the SI one × 180/π.
  EXPECT_NEAR(j["average"]["knee"]["individualized_rmse"].get<double>(),
              r.summary.all.joints[ikc_joint_slot(Joint::kKnee)].average.individualized * 180.0 /
                  3.14159265358979323846,
              1e-9);
}

TEST_F(IkcSynthetic, CachedMeansAgreeWithTheDataLayerQueries) {
  const IkcSettings settings;
  const IkcMeans means(*data_, settings);
  const std::size_t t = 3;
  for (std::size_t s : {0u, 4u, 9u}) {
    for (Joint j : kIkcJoints) {
      const Channel c = ikc_channel(IkcKind::kKinetic, j);
      const Curve loo = leave_one_out_mean(*data_, means.tasks()[t], c, s);
      EXPECT_LT((means.leave_one_out_mean(s, t, j) - loo).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((means.full_mean(s, t, j) - subject_mean(*data_, s, means.tasks()[t], c))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-12);
    }
  }
  // One row recomputed from the data layer alone, following the definition in docs/analysis.md.
  const IkcStudy study = run_ikc_study(*data_, means, settings);
  const IkcRow& row = study.rows[5 * 15 * 3 + 7 * 3 + 1];  // subject 5, task 7, knee
  ASSERT_EQ(row.subject, 5u);
  ASSERT_EQ(row.joint, Joint::kKnee);
  const Channel c = Channel::kKneeMoment;
  const Task base = walking_task(1.0, 0.0);
  const Trial* bt = data_->find(5, base);
  const Trial* tt = data_->find(5, row.task);
  const Curve predicted =
      mean_of_strides(bt->channel(c), split_halves(bt->stride_count()).baseline) -
      leave_one_out_mean(*data_, base, c, 5);
  const Curve observed =
      mean_of_strides(tt->channel(c), split_halves(tt->stride_count()).validation) -
      leave_one_out_mean(*data_, row.task, c, 5);
  EXPECT_NEAR(row.individualized_rmse, std::sqrt((predicted - observed).squaredNorm() / 150.0),
              1e-12);
  EXPECT_NEAR(row.untuned_rmse, std::sqrt(observed.squaredNorm() / 150.0), 1e-12);
}

TEST_F(IkcSynthetic, ReportSaysTheDataAreSynthetic) {
  const IkcReport r = analyse_ikc(*data_);
  EXPECT_TRUE(r.study.synthetic);
  EXPECT_NE(ikc_report_text(r).find(kSyntheticLabel), std::string::npos);
  const auto j = ikc_report_json(r);
  EXPECT_TRUE(j["data"]["synthetic"].get<bool>());
  EXPECT_EQ(j["data"]["notice"], kSyntheticLabel);
}

TEST_F(IkcSynthetic, JsonHasTheFieldsTheIssueLists) {
  const auto j = ikc_report_json(analyse_ikc(*data_));
  ASSERT_EQ(j["rows"].size(), 450u);
  for (const char* f :
       {"subject", "joint", "speed_mps", "incline_deg", "individualized_rmse", "untuned_rmse"}) {
    EXPECT_TRUE(j["rows"][0].contains(f)) << f;
  }
  EXPECT_TRUE(j["table"]["AB01"]["ankle"].contains("individualized_rmse"));
  EXPECT_TRUE(j["table"]["AB10"]["hip"].contains("loo_rmse"));
  EXPECT_TRUE(j["average"]["knee"].contains("loo_rmse"));
  EXPECT_TRUE(j["improvement"]["ankle"].contains("abs"));
  EXPECT_TRUE(j["improvement"]["ankle"].contains("pct"));
  EXPECT_TRUE(j["share_improved"].is_number());
  for (const char* f : {"t", "df", "p"}) EXPECT_TRUE(j["ttest"]["hip"].contains(f)) << f;
  ASSERT_EQ(j["anova"]["rows"].size(), 6u);  // five factors and the residual
  EXPECT_EQ(j["anova"]["sum_of_squares"], "type II");
  for (const char* f : {"factor", "ss", "df", "ms", "f", "p"}) {
    EXPECT_TRUE(j["anova"]["rows"][0].contains(f)) << f;
  }
  EXPECT_EQ(j["tukey"]["rows"].size(), 3u + 10u);  // method in 3 joints, 5 inclines pairwise
  EXPECT_EQ(j["units"]["rmse"], "N*m/kg");
  EXPECT_EQ(j["by_incline"].size(), 5u);
  EXPECT_EQ(j["by_speed"].size(), 3u);
}

TEST_F(IkcSynthetic, NumbersChangeOnlyWithTheSeed) {
  const auto a = ikc_report_json(analyse_ikc(*data_));
  const auto b = ikc_report_json(analyse_ikc(generate_synthetic_population()));
  EXPECT_EQ(a.dump(), b.dump());  // same seed: identical, bit for bit
  SyntheticSettings other;
  other.seed = 7;
  const auto c = ikc_report_json(analyse_ikc(generate_synthetic_population(other)));
  EXPECT_NE(a["average"].dump(), c["average"].dump());
  EXPECT_NE(a["rows"][0]["untuned_rmse"], c["rows"][0]["untuned_rmse"]);
}

}  // namespace
}  // namespace legtune::analysis
