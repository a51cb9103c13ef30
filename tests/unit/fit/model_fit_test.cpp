#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "legtune/core/units.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/core/model_check.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/model_fit.hpp"

namespace legtune::fit {

using data::Dataset;
using data::generate_synthetic_population;
using data::Trial;

namespace {

struct Fitted {
  Dataset data = generate_synthetic_population();
  GaitModelFitter fitter{data};
  GaitModel model;
  FitReport report;
  Fitted() {
    fitter.solve_all(false);
    model = fitter.model();
    report = fitter.report();
  }
};

const Fitted& fitted() {
  static const Fitted f;
  return f;
}

double table(const std::vector<double>& t, double x) {
  const double pos = std::clamp(x, 0.0, 1.0) * static_cast<double>(t.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(pos), t.size() - 2);
  const double f = pos - static_cast<double>(i);
  return (1 - f) * t[i] + f * t[i + 1];
}

/// Samples (s, v, γ) over the trained range and checks the UNPROJECTED stance model.
void expect_bounds_hold_everywhere(const GaitModel& model, int samples, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> s(0.0, 1.0), v(0.8, 1.2), g(-10.0, 10.0);
  int checked = 0;
  for (const StanceJointModel& m : model.stance) {
    for (int i = 0; i < samples; ++i) {
      const double si = s(rng), vi = v(rng), gi = g(rng);
      const ImpedanceParams p = evaluate_stance_unprojected(m, si, vi, gi);
      const double x = std::min(si / evaluate_toe_off(m, vi, gi), 1.0);
      ASSERT_GE(p.stiffness, table(m.stiffness_min, x) - 1e-8) << si << " " << vi << " " << gi;
      ASSERT_GE(p.damping, table(m.damping_min, x) - 1e-8) << si << " " << vi << " " << gi;
      ASSERT_LE(p.damping, table(m.damping_max, x) + 1e-8) << si << " " << vi << " " << gi;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2 * samples);
}

TEST(ModelFit, UntunedModelAcceptsEveryWalkingTaskWithinThePaperThresholds) {
  const FitReport& r = fitted().report;
  ASSERT_EQ(r.stance.size(), 30u);
  for (const auto& row : r.stance) {
    EXPECT_TRUE(row.result.accepted())
        << describe(row.task) << " " << to_string(row.joint) << ": " << row.result.reason;
    EXPECT_LT(row.result.normalized_error_pct, row.joint == Joint::kAnkle ? 5.0 : 15.0)
        << describe(row.task);
    EXPECT_GT(row.result.reference_vaf, 0.97) << describe(row.task);
  }
  for (const auto& k : r.swing) {
    EXPECT_LT(rad_to_deg(k.loto_rmse_rad), 3.0);
    EXPECT_LT(rad_to_deg(k.loto_max_rmse_rad), 3.0);
    EXPECT_GT(k.vaf, 0.99);
  }
  for (const auto& ss : r.sit_stand) {
    EXPECT_TRUE(ss.solved());
    EXPECT_GT(ss.vaf_sit_to_stand, 0.9);
    EXPECT_GT(ss.vaf_stand_to_sit, 0.9);
  }
}

TEST(ModelFit, PropertyBoundsHoldAtEveryPhaseAndTaskWithoutTheFinalProjection) {
  expect_bounds_hold_everywhere(fitted().model, 5000, 7);
}

TEST(ModelFit, FittedNodesReproduceTheirTasksAndTaskEdgesClamp) {
  const Fitted& f = fitted();
  const StanceJointModel& knee = f.model.stance[0];
  const StanceFitResult& r = f.fitter.stance(7, Joint::kKnee).result();  // 1.0 m/s, 0°
  const Task t = f.fitter.walking_tasks()[7];
  ASSERT_EQ(t, walking_task(1.0, 0.0));
  const double toe_off = f.fitter.stance(7, Joint::kKnee).toe_off_phase();
  for (double x : {0.0, 0.3, 0.9}) {
    const ImpedanceParams p = evaluate_stance_unprojected(knee, x * toe_off, 1.0, 0.0);
    EXPECT_NEAR(p.stiffness, shifted_legendre_sum({r.coefficients.stiffness.data(), 5}, x), 1e-12);
  }
  const ImpedanceParams edge = evaluate_stance(knee, 0.1, 1.2, 10.0);
  const ImpedanceParams beyond = evaluate_stance(knee, 0.1, 2.0, 25.0);
  EXPECT_DOUBLE_EQ(edge.stiffness, beyond.stiffness);
  EXPECT_TRUE(task_weights(knee.speeds_mps, knee.inclines_deg, 2.0, 25.0).clamped);
}

/// Fits with some tasks excluded (an impossible acceptance threshold at chosen tasks is not a
/// setting, so we mark them through the continuity builder directly).
std::vector<StanceNodeFit> nodes_of(const GaitModelFitter& f, Joint joint,
                                    const std::vector<int>& keep) {
  std::vector<StanceNodeFit> nodes;
  for (std::size_t t = 0; t < f.walking_tasks().size(); ++t) {
    const StanceFitCache& c = f.stance(t, joint);
    StanceNodeFit n{f.walking_tasks()[t].speed_mps, f.walking_tasks()[t].incline_deg, std::nullopt,
                    c.toe_off_phase()};
    if (std::find(keep.begin(), keep.end(), static_cast<int>(t)) != keep.end())
      n.coefficients = c.result().coefficients;
    nodes.push_back(n);
  }
  return nodes;
}

TEST(Continuity, BridgesExcludedTasksByConvexCombinationsAndKeepsBounds) {
  const Fitted& f = fitted();
  const auto tables = stance_constraint_tables(f.fitter.stance(0, Joint::kAnkle).bounds(), 30);
  // Keep inclines −10 and +10 at 1.0 m/s and everything at 0.8 m/s; drop the rest.
  std::vector<int> keep = {0, 1, 2, 3, 4, 5, 9};
  const StanceContinuity c =
      build_stance_model(Joint::kAnkle, nodes_of(f.fitter, Joint::kAnkle, keep), 4, tables);
  // Node (1.0, 0°) = index 7: halfway between (1.0, −10) and (1.0, +10) along incline.
  EXPECT_EQ(c.nodes[7].how, "bridged along incline");
  const auto& a = f.fitter.stance(5, Joint::kAnkle).result().coefficients.stiffness;
  const auto& b = f.fitter.stance(9, Joint::kAnkle).result().coefficients.stiffness;
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(c.model.stiffness[7 * 5 + i], 0.5 * a[i] + 0.5 * b[i], 1e-12);
  // Node (1.2, 0°): no accepted incline at 1.2 m/s; along speed only 0.8 and 1.0 (one side) →
  // nearest.
  EXPECT_EQ(c.nodes[12].how, "nearest");
  GaitModel m = f.model;
  m.stance[1] = c.model;
  expect_bounds_hold_everywhere(m, 3000, 11);
}

TEST(Continuity, SingleAcceptedTaskGivesAConstantModel) {
  const Fitted& f = fitted();
  const auto tables = stance_constraint_tables(f.fitter.stance(0, Joint::kKnee).bounds(), 30);
  const StanceContinuity c =
      build_stance_model(Joint::kKnee, nodes_of(f.fitter, Joint::kKnee, {7}), 4, tables);
  // Toe-off is data (each task keeps its own), so compare at the same stance fraction.
  for (double x : {0.0, 0.5, 1.0}) {
    const double s1 = x * evaluate_toe_off(c.model, 0.8, -10.0),
                 s2 = x * evaluate_toe_off(c.model, 1.2, 7.0);
    EXPECT_NEAR(evaluate_stance_unprojected(c.model, s1, 0.8, -10.0).stiffness,
                evaluate_stance_unprojected(c.model, s2, 1.2, 7.0).stiffness, 1e-12);
  }
  EXPECT_THROW(build_stance_model(Joint::kKnee, nodes_of(f.fitter, Joint::kKnee, {}), 4, tables),
               Error);
}

TEST(ModelFit, WarmStartedSolveAllReproducesTheColdModel) {
  const Dataset& d = fitted().data;
  GaitModelFitter f(d);
  f.solve_all(false);
  const GaitModel cold = f.model();
  f.solve_all(true);
  const GaitModel warm = f.model();
  for (int j = 0; j < 2; ++j) {
    for (std::size_t i = 0; i < cold.stance[j].stiffness.size(); ++i) {
      EXPECT_NEAR(cold.stance[j].stiffness[i], warm.stance[j].stiffness[i], 1e-9);
      EXPECT_NEAR(cold.stance[j].damping[i], warm.stance[j].damping[i], 1e-9);
    }
  }
}

}  // namespace
}  // namespace legtune::fit

namespace legtune::fit {
namespace {

TEST(ModelFit, TrainingSetOptionsFitAndUnknownSubjectIsAnError) {
  const Dataset& d = fitted().data;
  for (TrainingSource src : {TrainingSource::kPopulationMean, TrainingSource::kOneSubject}) {
    ModelFitSettings s;
    s.training = {src, "AB03"};
    FitReport r;
    (void)fit_gait_model(d, s, &r);
    for (const auto& row : r.stance)
      EXPECT_TRUE(row.result.accepted()) << to_string(src) << " " << describe(row.task);
  }
  ModelFitSettings s;
  s.training = {TrainingSource::kOneSubject, "ZZ99"};
  EXPECT_THROW((void)fit_gait_model(d, s), Error);
  EXPECT_THROW((void)parse_training_source("everything"), Error);
}

TEST(ModelFit, StanceBoundsPerJointReachEveryTaskAndTheModelTables) {
  GaitModelFitter f(fitted().data);
  StanceJointBounds b = f.settings().stance.bounds[0];
  b.stiffness_min_heel_strike_Nm_per_rad_kg *= 1.25;
  f.set_stance_bounds(Joint::kKnee, b);
  f.solve_all(true);
  const GaitModel m = f.model();
  EXPECT_DOUBLE_EQ(m.stance[0].stiffness_min[0], b.stiffness_min_heel_strike_Nm_per_rad_kg);
  int binding = 0;
  for (std::size_t t = 0; t < f.walking_tasks().size(); ++t) {
    const auto& c = f.stance(t, Joint::kKnee).result().coefficients.stiffness;
    const double k0 = shifted_legendre_sum({c.data(), 5}, 0.0);
    EXPECT_GE(k0, b.stiffness_min_heel_strike_Nm_per_rad_kg - 1e-9);
    binding += std::abs(k0 - b.stiffness_min_heel_strike_Nm_per_rad_kg) < 1e-8 ? 1 : 0;
  }
  EXPECT_GE(binding, 10);  // the raised bound binds at most tasks
}

}  // namespace
}  // namespace legtune::fit

namespace legtune::fit {
namespace {

/// One subject's level walking at 1.0 m/s (30 strides) and its sit-stand trials: a common
/// recording, and a fit with one task.
Dataset one_subject_one_task() {
  const Dataset& all = fitted().data;
  std::vector<Trial> trials;
  for (const Trial& t : all.trials()) {
    if (t.subject != 0) continue;
    if (t.task.activity == Activity::kWalk && !(t.task == walking_task(1.0, 0.0))) continue;
    trials.push_back(t);
  }
  return Dataset({all.subjects()[0]}, std::move(trials), "one subject, level 1.0 m/s", true);
}

TEST(ModelFit, OneSubjectAtOneTaskFitsWithConstantTaskFunctionsAndMeetsTheVafFloors) {
  const Dataset data = one_subject_one_task();
  FitReport report;
  const GaitModel model = fit_gait_model(data, {}, &report);
  ASSERT_EQ(report.stance.size(), 2u);
  for (const auto& row : report.stance) {
    EXPECT_TRUE(row.result.accepted()) << row.result.reason;
    // Over the subject's own strides (30 real strides of the synthetic subject).
    EXPECT_GE(row.result.vaf, row.joint == Joint::kAnkle ? 0.95 : 0.90) << to_string(row.joint);
  }
  for (const SwingFitResult& s : report.swing) {
    EXPECT_EQ(s.model.speed_degree, 0);
    EXPECT_EQ(s.model.incline_degree, 0);
    EXPECT_NE(s.degree_note.find("constant"), std::string::npos) << s.degree_note;
  }
  // The model is the task's fit everywhere (constant along speed and incline).
  EXPECT_NEAR(evaluate_swing(model.swing[0], 0.7, 0.8, -10.0),
              evaluate_swing(model.swing[0], 0.7, 1.0, 0.0), 1e-12);
  // And it is a model every loader accepts (a one-value axis keeps a range of positive width).
  EXPECT_TRUE(validate(model).ok()) << describe(validate(model));
}

}  // namespace
}  // namespace legtune::fit
