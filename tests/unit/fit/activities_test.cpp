// Fit what the data have: walking trials alone give the walking model, sit-stand trials alone the
// sit-stand model; the model and the report say which activity is not available, why, and what
// data would make it so. Each model fitted alone equals the same activity of the full fit (the two
// models share no data), an answer independent of the code that leaves an activity out.
#include <gtest/gtest.h>

#include "legtune/core/error.hpp"
#include "legtune/core/model_check.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/model_fit.hpp"
#include "legtune/tuning/session.hpp"
#include "support/population.hpp"

namespace legtune::fit {

using data::Dataset;
using data::generate_synthetic_population;
using data::Trial;

namespace {

using test::population;

/// The population with only the trials of the listed activities.
Dataset keep(std::initializer_list<Activity> activities, std::string source) {
  std::vector<Trial> trials;
  for (const Trial& t : population().trials()) {
    for (Activity a : activities) {
      if (t.task.activity == a) trials.push_back(t);
    }
  }
  return Dataset(population().subjects(), std::move(trials), std::move(source), true);
}

const GaitModel& full_model() {
  static const GaitModel m = fit_gait_model(population());
  return m;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(FitActivities, WalkingOnlyDataGiveTheWalkingModelAndSaySitStandIsNotAvailable) {
  const Dataset data = keep({Activity::kWalk}, "walking-only.csv");
  FitReport report;
  const GaitModel m = fit_gait_model(data, {}, &report);
  EXPECT_TRUE(m.activities.walking);
  EXPECT_FALSE(m.activities.sit_stand);
  EXPECT_TRUE(validate(m).ok()) << describe(validate(m));
  EXPECT_TRUE(m.sit_stand[0].stiffness.empty());
  ASSERT_EQ(report.unavailable.size(), 1u);
  EXPECT_EQ(report.unavailable[0].activity, ModelActivity::kSitStand);
  const std::string note = report.unavailable[0].note();
  EXPECT_EQ(note.rfind("sit-stand: not available: ", 0), 0u) << note;
  EXPECT_TRUE(contains(note, "walking-only.csv")) << note;  // names the data set
  EXPECT_TRUE(contains(note, "sit_to_stand or stand_to_sit")) << note;
  EXPECT_TRUE(contains(note, "add sit_to_stand and stand_to_sit trials")) << note;  // the fix
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(m.stance[j].stiffness, full_model().stance[j].stiffness);
    EXPECT_EQ(m.swing[j].weights, full_model().swing[j].weights);
  }
}

TEST(FitActivities, SitStandOnlyDataGiveTheSitStandModelAndSayWalkingIsNotAvailable) {
  const Dataset data = keep({Activity::kSitToStand, Activity::kStandToSit}, "chair.csv");
  FitReport report;
  const GaitModel m = fit_gait_model(data, {}, &report);
  EXPECT_FALSE(m.activities.walking);
  EXPECT_TRUE(m.activities.sit_stand);
  EXPECT_TRUE(validate(m).ok()) << describe(validate(m));
  EXPECT_TRUE(m.stance[0].speeds_mps.empty());
  EXPECT_TRUE(report.stance.empty());
  ASSERT_EQ(report.unavailable.size(), 1u);
  EXPECT_EQ(report.unavailable[0].activity, ModelActivity::kWalking);
  const std::string note = report.unavailable[0].note();
  EXPECT_EQ(note.rfind("walking: not available: ", 0), 0u) << note;
  EXPECT_TRUE(contains(report.unavailable[0].reason, "add walking trials")) << note;
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(m.sit_stand[j].stiffness, full_model().sit_stand[j].stiffness);
    EXPECT_EQ(m.sit_stand[j].equilibrium_torque_2, full_model().sit_stand[j].equilibrium_torque_2);
  }
  EXPECT_EQ(m.sit_stand_phase.thigh_seated_rad, full_model().sit_stand_phase.thigh_seated_rad);
}

TEST(FitActivities, OneSitStandDirectionIsNotASitStandModelAndTheNoteSaysWhichIsMissing) {
  const Dataset data = keep({Activity::kWalk, Activity::kSitToStand}, "rise-only.csv");
  FitReport report;
  const GaitModel m = fit_gait_model(data, {}, &report);
  EXPECT_FALSE(m.activities.sit_stand);
  ASSERT_EQ(report.unavailable.size(), 1u);
  EXPECT_EQ(report.unavailable[0].activity, ModelActivity::kSitStand);
  EXPECT_TRUE(contains(report.unavailable[0].reason, "no stand_to_sit trials"))
      << report.unavailable[0].reason;
}

TEST(FitActivities, DataWithNeitherActivityAreRefusedNamingTheDataSetAndTheFix) {
  const Dataset data = keep({Activity::kStandToSit}, "sit-down-only.csv");
  try {
    (void)fit_gait_model(data);
    ADD_FAILURE() << "fitted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(contains(msg, "sit-down-only.csv")) << msg;
    EXPECT_TRUE(contains(msg, "no walking trials")) << msg;
    EXPECT_TRUE(contains(msg, "no sit_to_stand trials")) << msg;
    EXPECT_TRUE(contains(msg, "a model needs walking trials")) << msg;
  }
}

TEST(FitActivities, AWalkingOnlySessionTunesWalkingAndRefusesSitStandParameters) {
  tuning::TuningSession session(keep({Activity::kWalk}, "walking-only.csv"));
  EXPECT_FALSE(session.model().activities.sit_stand);
  tuning::ClinicalParameters p;
  p.push_off_pct = 20.0;
  const tuning::Regeneration r = session.apply(p);
  EXPECT_EQ(r.regenerated(), (std::vector<std::string>{"ankle stance"}));
  // The pieces the model does not hold are neither re-solved nor "kept as they were".
  EXPECT_EQ(r.reused(), (std::vector<std::string>{"knee stance", "knee swing", "ankle swing"}));
  p.sit_to_stand_pct = 10.0;
  const auto unfitted = session.find_unfitted(p);
  ASSERT_TRUE(unfitted.has_value());
  EXPECT_EQ(unfitted->field, "sit_to_stand_pct");
  EXPECT_EQ(unfitted->value, 10.0);
  EXPECT_EQ(unfitted->lower, 0.0);
  EXPECT_EQ(unfitted->upper, 0.0);
  try {
    (void)session.apply(p);
    ADD_FAILURE() << "applied";
  } catch (const ViolationError& e) {  // typed: the caller maps it without a second check
    EXPECT_EQ(e.violation().field, "sit_to_stand_pct");
    EXPECT_EQ(e.violation().upper, 0.0);
    const std::string msg = e.what();
    EXPECT_TRUE(contains(msg, "sit_to_stand_pct = 10")) << msg;
    EXPECT_TRUE(contains(msg, "leave it at 0")) << msg;
    EXPECT_TRUE(contains(msg, "add sit_to_stand and stand_to_sit trials")) << msg;
  }
  // The refused change left the session as it was.
  EXPECT_EQ(session.parameters().push_off_pct, 20.0);
  EXPECT_EQ(session.parameters().sit_to_stand_pct, 0.0);
}

}  // namespace
}  // namespace legtune::fit
