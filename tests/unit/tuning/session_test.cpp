#include "legtune/tuning/session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "legtune/assess/comparison.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/tuning/presets.hpp"
#include "support/population.hpp"

// The tuning requirements on the synthetic population: what each clinical parameter does to the
// model, carried from level ground to every slope, and that incremental regeneration equals a
// refit.

namespace legtune::tuning {

using data::Dataset;
using data::generate_synthetic_population;

namespace {

using test::population;

const std::vector<assess::ReferenceTask>& reference() {
  static const auto r = assess::reference_kinematics(population(), std::nullopt);
  return r;
}

/// One session shared by the tests that only move forward through parameter sets.
TuningSession& shared_session() {
  static TuningSession s(population());
  return s;
}

assess::Assessment compare_models(const GaitModel& a, const GaitModel& b) {
  return assess::compare(assess::run_open_loop(a, reference()),
                         assess::run_open_loop(b, reference()));
}

const Preset& preset(std::string_view name) {
  const Preset* p = find_preset(name);
  if (p == nullptr) throw Error("no preset " + std::string(name));
  return *p;
}

void expect_same_coefficients(const std::vector<double>& a, const std::vector<double>& b,
                              const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i], b[i], 1e-9 * (1.0 + std::abs(b[i]))) << what << " [" << i << "]";
  }
}

void expect_same_model(const GaitModel& a, const GaitModel& b) {
  for (std::size_t j = 0; j < 2; ++j) {
    expect_same_coefficients(a.stance[j].stiffness, b.stance[j].stiffness, "stance K");
    expect_same_coefficients(a.stance[j].equilibrium_torque, b.stance[j].equilibrium_torque,
                             "stance P");
    expect_same_coefficients(a.stance[j].damping, b.stance[j].damping, "stance B");
    expect_same_coefficients(a.swing[j].weights, b.swing[j].weights, "swing W");
    expect_same_coefficients(a.sit_stand[j].stiffness, b.sit_stand[j].stiffness, "sit-stand K");
    expect_same_coefficients(a.sit_stand[j].equilibrium_torque_1,
                             b.sit_stand[j].equilibrium_torque_1, "sit-stand P1");
    expect_same_coefficients(a.sit_stand[j].equilibrium_torque_2,
                             b.sit_stand[j].equilibrium_torque_2, "sit-stand P2");
  }
}

constexpr double kLevelPushOffTolerancePct = 2.0;
constexpr double kMinCarriedPushOffPct = 20.0;

/// How the ankle's stance model fills the node at (speed, incline): "fitted", "bridged …", or
/// "nearest".
std::string ankle_node_source(const TuningSession& session, double speed_mps, double incline_deg) {
  for (const auto& node : session.fitter().stance_continuity(Joint::kAnkle).nodes)
    if (node.speed_mps == speed_mps && node.incline_deg == incline_deg) return node.how;
  return "";
}

TEST(TuningSession, StanceFlexionResistanceScalesTheHeelStrikeBoundByThePercentage) {
  TuningSession& session = shared_session();
  session.apply(ClinicalParameters{});
  const double base = session.model().stance[0].stiffness_min[0];
  for (double pct : {-40.0, 30.0, 55.0}) {
    ClinicalParameters p;
    p.stance_flexion_resistance_pct = pct;
    session.apply(p);
    // Softer: the floor is the untuned one, or 10 % below the ceiling (the untuned level K(0)
    // scaled by the applied percentage) when that is lower.
    const double scale = 1.0 + session.stance_flexion_applied_pct() / 100.0;
    const double k0 = evaluate_stance(session.baseline_model().stance[0], 0.0, 1.0, 0.0).stiffness;
    const double floor = pct > 0.0 ? base * scale : std::min(base, 0.9 * k0 * scale);
    EXPECT_NEAR(session.model().stance[0].stiffness_min[0],
                std::max(floor, session.model().stance[0].stiffness_min.back()), 1e-12 * base)
        << pct;
    // Only the knee's heel-strike bound moves (the ankle and the rest of the knee table stay).
    EXPECT_EQ(
        session.model().stance[1].stiffness_min[0],
        session.fitter().stance(0, Joint::kAnkle).bounds().stiffness_min_heel_strike_Nm_per_rad_kg);
  }
  session.apply(ClinicalParameters{});
}

TEST(TuningSession, CaseStudyTF01AgainstBaseline) {
  TuningSession session(population());
  const GaitModel baseline = session.model();
  const auto& knee_bound_base =
      session.fitter().stance(0, Joint::kKnee).bounds().stiffness_min_heel_strike_Nm_per_rad_kg;
  const double bound = knee_bound_base;
  session.apply(preset("case-study-TF01").parameters);
  const assess::Assessment s = compare_models(baseline, session.model());
  int binding = 0;
  for (const auto& w : s.walking) {
    // The +50 % request is calibrated so that the fitted model's level-ground peak rises 50 %
    // (the session scales the level reference by what realizes it) and the same offset is added
    // to every task. The controller's replay along the reference kinematics must show 50 ± 2 %
    // at 1.0 m/s level; every task ≥ 20 % (printed per task).
    std::printf("push-off change at %.1f m/s %+.0f deg: %.1f %% (peak %.3f -> %.3f N·m/kg)\n",
                w.speed_mps, w.incline_deg, w.ankle_peak_torque_change_pct(), w.ankle_peak_torque_a,
                w.ankle_peak_torque_b);
    if (w.speed_mps == 1.0 && w.incline_deg == 0.0) {
      EXPECT_NEAR(w.ankle_peak_torque_change_pct(), 50.0, kLevelPushOffTolerancePct);
    }
    std::printf("  ankle node: %s\n",
                ankle_node_source(session, w.speed_mps, w.incline_deg).c_str());
    EXPECT_GE(w.ankle_peak_torque_change_pct(), kMinCarriedPushOffPct)
        << w.speed_mps << " " << w.incline_deg;
    EXPECT_NEAR(w.swing_knee_flexion_peak_change_deg(), 0.0, 1e-9);
    // The floor's scale is calibrated on the level task's heel-strike stiffness.
    if (w.speed_mps == 1.0 && w.incline_deg == 0.0) {
      ++binding;
      EXPECT_NEAR(w.knee_heel_strike_stiffness_change_pct(), 25.0, 1.0);
    }
    EXPECT_GE(w.knee_heel_strike_stiffness_b, 1.25 * bound - 1e-6);
  }
  EXPECT_EQ(binding, 1) << "no level task in the replay";
  EXPECT_GT(s.sit_stand.sit_to_stand_change_pct(), 0.0);
  EXPECT_LT(std::abs(s.sit_stand.stand_to_sit_change_pct()), 2.0);
}

// The case study's +50 % push-off cannot be met by every subject's trajectory at the declines:
// the paper leaves trajectories out. At most 30 % of a task's subjects may go (3 of 10); a task
// that still misses its limit is excluded, named with its reason, and its node bridged from
// accepted ones. Every accepted task is within the paper's limits.
TEST(TuningSession, CaseStudyLeavesOutAtMostThreeOfTenAndBridgesTheRest) {
  TuningSession session(population());
  session.apply(preset("case-study-TF01").parameters);
  const fit::FitReport r = session.fitter().report();
  std::size_t left_out = 0;
  std::array<std::size_t, 2> bridged{};
  for (const auto& row : r.stance) {
    const double limit = row.joint == Joint::kAnkle ? 5.0 : 15.0;
    if (row.result.accepted()) {
      EXPECT_LE(row.result.normalized_error_pct, limit) << describe(row.task);
    } else {
      ++bridged[static_cast<std::size_t>(prosthesis_index(row.joint))];
      EXPECT_EQ(row.result.status, fit::StanceFitStatus::kRejectedAccuracy) << describe(row.task);
      EXPECT_FALSE(row.result.reason.empty());
      EXPECT_EQ(row.result.excluded_trajectories.size(), 3u) << describe(row.task);
    }
    EXPECT_GE(row.result.trajectories_kept, 7) << describe(row.task);
    EXPECT_EQ(
        row.result.trajectories_kept + static_cast<int>(row.result.excluded_trajectories.size()),
        row.result.trajectories_total);
    left_out += row.result.excluded_trajectories.size();
    for (const auto& e : row.result.excluded_trajectories) {
      EXPECT_GT(e.task_normalized_error_pct, limit);  // left out only while the task missed
      EXPECT_FALSE(e.subject_id.empty());
    }
  }
  EXPECT_GT(left_out, 0u) << "nothing left out: the check is vacuous";
  // A bridged task's node is not "fitted"; an accepted one's is.
  for (std::size_t j = 0; j < 2; ++j) {
    std::size_t not_fitted = 0;
    for (const auto& n : r.stance_nodes[j]) not_fitted += n.how == "fitted" ? 0 : 1;
    EXPECT_EQ(not_fitted, bridged[j]);
  }
}

TEST(TuningSession, SwingFlexionMovesThePeakAndLeavesStance) {
  TuningSession& session = shared_session();
  session.apply(ClinicalParameters{});
  const GaitModel before = session.model();
  ClinicalParameters p;
  p.swing_knee_flexion_deg = 20.0;
  const Regeneration r = session.apply(p);
  EXPECT_EQ(r.regenerated(), std::vector<std::string>{"knee swing"});
  const GaitModel& after = session.model();
  for (const Task& task : population().walking_tasks()) {
    const double to = evaluate_toe_off(before.stance[0], task.speed_mps, task.incline_deg);
    double peak_before = -1e9, peak_after = -1e9, stance_change = 0.0;
    for (std::size_t k = 0; k < kPhasePoints; ++k) {
      const double s = phase_at(k);
      const double a = evaluate_swing(before.swing[0], s, task.speed_mps, task.incline_deg);
      const double b = evaluate_swing(after.swing[0], s, task.speed_mps, task.incline_deg);
      if (s < to) stance_change = std::max(stance_change, std::abs(b - a));
      if (s >= to) peak_before = std::max(peak_before, a), peak_after = std::max(peak_after, b);
    }
    EXPECT_NEAR(rad_to_deg(peak_after - peak_before), 20.0, 1.0) << describe(task);
    EXPECT_LT(rad_to_deg(stance_change), 0.5) << describe(task);
  }
  session.apply(ClinicalParameters{});
}

/// A scalar effect of the model per parameter, for the sweep.
double effect(const GaitModel& baseline, const GaitModel& m, ParameterId id) {
  const assess::Assessment s = compare_models(baseline, m);
  const assess::WalkingComparison& level = s.walking[7];
  switch (id) {
    case ParameterId::kStanceFlexionResistance:
      return level.knee_heel_strike_stiffness_b;
    case ParameterId::kSwingKneeFlexion:
      return level.swing_knee_flexion_peak_b;
    case ParameterId::kPushOff:
      return level.ankle_peak_torque_b;
    case ParameterId::kSitToStand:
      return s.sit_stand.sit_to_stand_peak_b;
    case ParameterId::kStandToSit:
      return s.sit_stand.stand_to_sit_peak_b;
  }
  return 0.0;
}

TEST(TuningSession, EachParameterIsMonotonicOverItsRange) {
  TuningSession& session = shared_session();
  session.apply(ClinicalParameters{});
  const GaitModel baseline = session.model();
  for (const ParameterInfo& info : kParameters) {
    double last = -1e9;
    for (int step = 0; step <= 4; ++step) {
      ClinicalParameters p;
      const double v = info.lower + (info.upper - info.lower) * step / 4.0;
      value_of(p, info) = v;
      if (info.id == ParameterId::kSitToStand) p.stand_to_sit_pct = std::clamp(v, -50.0, 10.0);
      if (info.id == ParameterId::kStandToSit) p.sit_to_stand_pct = std::clamp(v, -50.0, 10.0);
      session.apply(p);
      const double e = effect(baseline, session.model(), info.id);
      // Non-decreasing; strictly increasing except for stance flexion resistance, whose bound
      // only acts where it binds.
      if (info.id == ParameterId::kStanceFlexionResistance) {
        EXPECT_GE(e, last - 1e-9) << info.key << " = " << v;
      } else {
        EXPECT_GT(e, last) << info.key << " = " << v;
      }
      last = e;
    }
  }
  session.apply(ClinicalParameters{});
}

TEST(TuningSession, IncrementalRegenerationEqualsAFitFromScratch) {
  TuningSession& incremental = shared_session();
  ClinicalParameters first;
  first.push_off_pct = 30;
  first.swing_knee_flexion_deg = 10;
  incremental.apply(first);
  ClinicalParameters second = first;
  second.push_off_pct = 45;
  second.stance_flexion_resistance_pct = 25;
  second.sit_to_stand_pct = 20;
  const Regeneration r = incremental.apply(second);
  const auto regenerated = r.regenerated();
  EXPECT_EQ(regenerated,
            (std::vector<std::string>{"ankle stance", "knee stance", "knee sit-stand"}));
  EXPECT_EQ(r.reused(), (std::vector<std::string>{"knee swing", "ankle swing", "ankle sit-stand"}));

  TuningSession scratch(population());
  scratch.apply(second);
  expect_same_model(incremental.model(), scratch.model());
  incremental.apply(ClinicalParameters{});
}

TEST(TuningSession, ACopyTunesIndependentlyOfItsOriginal) {
  // The tuning interface copies the fitted baseline session per patient.
  const TuningSession original(population());
  const GaitModel baseline = original.model();
  TuningSession copy = original;
  ClinicalParameters p;
  p.push_off_pct = 40;
  p.stance_flexion_resistance_pct = -20;
  copy.apply(p);
  expect_same_model(original.model(), baseline);  // the original is untouched
  EXPECT_EQ(original.parameters(), ClinicalParameters{});
  TuningSession scratch(population());
  scratch.apply(p);
  expect_same_model(copy.model(), scratch.model());  // the copy refits as a fresh session does
}

TEST(TuningSession, CarriesTheLevelGroundContributionToEveryTask) {
  TuningSession& session = shared_session();
  ClinicalParameters p;
  p.push_off_pct = 40;
  p.swing_knee_flexion_deg = 15;
  session.apply(p);
  const auto carried = session.carried_contributions();
  ASSERT_EQ(carried.size(), 15u);
  for (const auto& c : carried) {
    EXPECT_EQ(c.push_off_offset_Nm_kg, carried[7].push_off_offset_Nm_kg);
    EXPECT_LT(c.push_off_offset_Nm_kg.minCoeff(), -0.3);
    EXPECT_NEAR(rad_to_deg(c.swing_flexion_offset_rad.maxCoeff()), 15.0, 1e-9);
  }
  session.apply(ClinicalParameters{});
}

TEST(TuningSession, RejectsInvalidParametersAndKeepsTheModel) {
  TuningSession& session = shared_session();
  const GaitModel before = session.model();
  ClinicalParameters p;
  p.push_off_pct = 75;
  EXPECT_THROW(session.apply(p), Error);
  EXPECT_EQ(session.parameters(), ClinicalParameters{});
  expect_same_model(session.model(), before);
}

/// Whether a model piece differs between two models (every stored number compared).
bool piece_differs(const GaitModel& a, const GaitModel& b, fit::ModelPiece piece) {
  const auto j = static_cast<std::size_t>(prosthesis_index(fit::piece_joint(piece)));
  switch (piece) {
    case fit::ModelPiece::kKneeStance:
    case fit::ModelPiece::kAnkleStance: {
      const StanceJointModel &x = a.stance[j], &y = b.stance[j];
      return x.stiffness != y.stiffness || x.equilibrium_torque != y.equilibrium_torque ||
             x.damping != y.damping || x.stiffness_min != y.stiffness_min;
    }
    case fit::ModelPiece::kKneeSwing:
    case fit::ModelPiece::kAnkleSwing:
      return a.swing[j].weights != b.swing[j].weights;
    case fit::ModelPiece::kKneeSitStand:
    case fit::ModelPiece::kAnkleSitStand: {
      const SitStandJointModel &x = a.sit_stand[j], &y = b.sit_stand[j];
      return x.stiffness != y.stiffness || x.damping != y.damping ||
             x.equilibrium_torque_1 != y.equilibrium_torque_1 ||
             x.equilibrium_torque_2 != y.equilibrium_torque_2;
    }
  }
  return true;
}

TEST(TuningSession, EachParameterRowNamesExactlyThePiecesItChanges) {
  // The row's `dirties` is the only statement of what a parameter changes: the session re-solves
  // exactly those pieces, and (checked here against the models themselves) they are exactly the
  // pieces whose numbers change when that parameter alone moves.
  TuningSession& session = shared_session();
  session.apply(ClinicalParameters{});
  for (const ParameterInfo& info : kParameters) {
    const GaitModel baseline = session.model();
    ClinicalParameters p;
    value_of(p, info) = 0.5 * info.upper;
    const Regeneration r = session.apply(p);
    const std::vector<std::string> regenerated = r.regenerated();
    for (fit::ModelPiece piece : fit::kModelPieces) {
      const bool named = info.dirties.contains(piece);
      const bool solved = std::find(regenerated.begin(), regenerated.end(),
                                    fit::piece_name(piece)) != regenerated.end();
      EXPECT_EQ(solved, named) << info.key << ": " << fit::piece_name(piece);
      EXPECT_EQ(piece_differs(baseline, session.model(), piece), named)
          << info.key << ": " << fit::piece_name(piece);
    }
    session.apply(ClinicalParameters{});
  }
}

TEST(TuningSession, StanceFlexionResistanceSetsTheFittersBounds) {
  TuningSession& session = shared_session();
  const double base =
      session.fitter().settings().stance.bounds[0].stiffness_min_heel_strike_Nm_per_rad_kg;
  ClinicalParameters p;
  p.stance_flexion_resistance_pct = 40.0;
  session.apply(p);
  const fit::StanceJointBounds& tuned = session.fitter().settings().stance.bounds[0];
  // The floor's scale is the calibrated one (more than the request: the level fit's heel-strike
  // stiffness sits above the untuned floor).
  EXPECT_GT(session.stance_flexion_applied_pct(), 40.0);
  EXPECT_NEAR(tuned.stiffness_min_heel_strike_Nm_per_rad_kg,
              base * (1.0 + session.stance_flexion_applied_pct() / 100.0), 1e-12);
  EXPECT_EQ(
      session.fitter().stance(0, Joint::kKnee).bounds().stiffness_min_heel_strike_Nm_per_rad_kg,
      tuned.stiffness_min_heel_strike_Nm_per_rad_kg);
  session.apply(ClinicalParameters{});
  EXPECT_EQ(session.fitter().settings().stance.bounds[0].stiffness_min_heel_strike_Nm_per_rad_kg,
            base);
}

}  // namespace
}  // namespace legtune::tuning
