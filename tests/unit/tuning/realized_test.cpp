#include "legtune/tuning/realized.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "legtune/assess/comparison.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/control/crc32.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/tuning/presets.hpp"
#include "legtune/tuning/session.hpp"
#include "support/population.hpp"

// What each parameter realizes on the model the leg runs, checked against measurements that do
// not go through tuning/realized: the controller's own law replayed open-loop along the mean
// kinematics (assess), and brute force over the coefficients.

namespace legtune::tuning {

using data::Dataset;

namespace {

using test::population;

const std::vector<assess::ReferenceTask>& replay_reference() {
  static const auto r = assess::reference_kinematics(population(), std::nullopt);
  return r;
}

TuningSession& shared_session() {
  static TuningSession s(population());
  return s;
}

assess::Assessment compare_models(const GaitModel& a, const GaitModel& b) {
  return assess::compare(assess::run_open_loop(a, replay_reference()),
                         assess::run_open_loop(b, replay_reference()));
}

std::vector<std::uint8_t> model_bin(const GaitModel& m) {
  return control::encode_model(control::compile_controller_model(m, 75.0));
}

}  // namespace

// The request is what the leg gets at level ground over the slider's whole range, measured by the
// controller's own law along the population-mean kinematics (not by tuning/realized).
TEST(Realized, PushOffAtLevelEqualsTheRequestWithinTwoPointsWhereALevelFitCanFollow) {
  TuningSession& session = shared_session();
  for (double pct : {-50.0, -25.0, 25.0, 50.0, 60.0}) {
    ClinicalParameters p;
    p.push_off_pct = pct;
    session.apply(p);
    const assess::Assessment a = compare_models(session.baseline_model(), session.model());
    bool level_seen = false;
    for (const auto& w : a.walking) {
      if (w.speed_mps != 1.0 || w.incline_deg != 0.0) continue;
      level_seen = true;
      std::printf("push-off %+.0f %%: realized at level %+.2f %% (applied %+.2f %%)\n", pct,
                  w.ankle_peak_torque_change_pct(), session.push_off_applied_pct());
      EXPECT_NEAR(w.ankle_peak_torque_change_pct(), pct, 2.0) << pct;
    }
    EXPECT_TRUE(level_seen);
    // The library's own figure agrees with the replay.
    EXPECT_NEAR(session.realized().level()->push_off_change_pct, pct, 2.0);
  }
  session.apply(ClinicalParameters{});
}

// The realized quantities against brute force: the stance law written out from the model's
// shifted-Legendre coefficients at the level node, and the mean trajectory.
TEST(Realized, PeakPushOffIsTheMinimumOfTheLawAlongTheMeanTrajectory) {
  TuningSession& session = shared_session();
  ClinicalParameters p;
  p.push_off_pct = 30;
  session.apply(p);
  const RealizedReference& ref = session.realized_reference();
  const std::size_t level = session.realized().level_task;
  const fit::TaskKinematics& k = ref.walking[level];
  ASSERT_EQ(k.task.speed_mps, 1.0);
  ASSERT_EQ(k.task.incline_deg, 0.0);
  const StanceJointModel& ankle = session.model().stance[1];
  // The level task is a grid node: its coefficients are the node's own.
  const auto node_of = [&](const std::vector<double>& speeds, const std::vector<double>& inclines) {
    const auto si = std::find(speeds.begin(), speeds.end(), 1.0) - speeds.begin();
    const auto ii = std::find(inclines.begin(), inclines.end(), 0.0) - inclines.begin();
    return static_cast<std::size_t>(si * static_cast<long>(inclines.size()) + ii);
  };
  const std::size_t node = node_of(ankle.speeds_mps, ankle.inclines_deg);
  const int n = ankle.order + 1;
  const double toe_off = ankle.toe_off_phase[node];
  double brute = 0.0;
  for (std::size_t i = 0; phase_at(i) < toe_off; ++i) {
    const double x = phase_at(i) / toe_off;
    double phi[kMaxPolynomialOrder + 1];
    shifted_legendre(x, ankle.order, phi);
    double kk = 0, pp = 0, bb = 0;
    for (int c = 0; c < n; ++c) {
      kk += phi[c] * ankle.stiffness[node * n + c];
      pp += phi[c] * ankle.equilibrium_torque[node * n + c];
      bb += phi[c] * ankle.damping[node * n + c];
    }
    brute = std::min(brute, -kk * k.angle[1][static_cast<Eigen::Index>(i)] + pp -
                                bb * k.velocity[1][static_cast<Eigen::Index>(i)]);
  }
  EXPECT_NEAR(push_off_peak_Nm_kg(ankle, k), brute, 1e-9);
  session.apply(ClinicalParameters{});
}

// Every task's realized push-off is reported; all move in the requested direction.
TEST(Realized, EveryTaskReportsItsPushOffChange) {
  TuningSession& session = shared_session();
  ClinicalParameters p;
  p.push_off_pct = 40;
  session.apply(p);
  const RealizedChanges r = session.realized();
  ASSERT_EQ(r.walking.size(), 15u);
  for (const auto& w : r.walking) {
    std::printf("%s: push-off %+.1f %%\n", describe(w.task).c_str(), w.push_off_change_pct);
    EXPECT_GT(w.push_off_change_pct, 15.0) << describe(w.task);
    EXPECT_NEAR(w.swing_change_deg, 0.0, 1e-9);
  }
  session.apply(ClinicalParameters{});
}

// A sit-stand direction whose parameter is 0 realizes no change of its peak when only the other
// moves (the blend at standing is the only coupling, and it is outside the peaks).
namespace {

/// The largest change of a curve along a replayed sit-stand motion, relative to the baseline's
/// largest magnitude there, % (the controller's own law, run_open_loop: not tuning/realized).
double largest_change_pct(const data::Curve& base, const data::Curve& tuned) {
  const double scale = base.cwiseAbs().maxCoeff();
  return scale > 0.0 ? 100.0 * (tuned - base).cwiseAbs().maxCoeff() / scale : 0.0;
}

const assess::OpenLoopTask& replayed(const assess::OpenLoopRun& run, Activity a) {
  for (const assess::OpenLoopTask& t : run.tasks)
    if (t.task.activity == a) return t;
  throw Error("no replayed task " + describe(sit_stand_task(a)));
}

}  // namespace

// Split tuning, sit-to-stand +20 %, stand-to-sit 0 %: sit-to-stand's peak knee torque rises
// +20 ± 1 % through the equilibrium (K and B held), and stand-to-sit's K, B, θ_eq and torque stay
// within 2 % — measured by replaying the controller's law along the population-mean motions
// (assess), and compared with what tuning/realized reports.
TEST(Realized, SitToStandMovesTheEquilibriumAndLeavesStandToSit) {
  TuningSession& session = shared_session();
  ClinicalParameters p;
  p.sit_to_stand_pct = 20;
  p.stand_to_sit_pct = 0;
  session.apply(p);
  const RealizedChanges r = session.realized();
  ASSERT_TRUE(r.sit_stand[0] && r.sit_stand[1]);
  const assess::OpenLoopRun base =
      assess::run_open_loop(session.baseline_model(), replay_reference());
  const assess::OpenLoopRun tuned = assess::run_open_loop(session.model(), replay_reference());
  const assess::Assessment a = assess::compare(base, tuned);
  const std::array<Activity, 2> directions = {Activity::kSitToStand, Activity::kStandToSit};
  std::array<std::array<double, 4>, 2> replay{};  // K, B, θ_eq, τ per direction
  for (std::size_t d = 0; d < 2; ++d) {
    const assess::OpenLoopJoint& kb = replayed(base, directions[d]).joints[0];
    const assess::OpenLoopJoint& kt = replayed(tuned, directions[d]).joints[0];
    replay[d] = {largest_change_pct(kb.stiffness, kt.stiffness),
                 largest_change_pct(kb.damping, kt.damping),
                 largest_change_pct(kb.equilibrium, kt.equilibrium),
                 largest_change_pct(kb.torque, kt.torque)};
    const SitStandRealized& s = *r.sit_stand[d];
    std::printf(
        "%s: peak %+.2f %% (replay %+.2f %%); along the motion K %.2f %%, B %.2f %%, theta_eq "
        "%.2f deg = %.2f %%, torque %.2f %% (replay K %.2f B %.2f theta_eq %.2f torque %.2f %%)\n",
        d == 0 ? "sit-to-stand" : "stand-to-sit", s.change_pct,
        d == 0 ? a.sit_stand.sit_to_stand_change_pct() : a.sit_stand.stand_to_sit_change_pct(),
        s.stiffness_change_pct, s.damping_change_pct, s.equilibrium_change_deg,
        s.equilibrium_change_pct, s.torque_change_pct, replay[d][0], replay[d][1], replay[d][2],
        replay[d][3]);
  }
  // Sit-to-stand: +20 ± 1 % at the peak, by both measurements, with K and B unchanged; the
  // equilibrium moves (the torque change has nowhere else to come from).
  EXPECT_NEAR(a.sit_stand.sit_to_stand_change_pct(), 20.0, 1.0);
  EXPECT_NEAR(r.sit_stand[0]->change_pct, 20.0, 1.0);
  EXPECT_LT(replay[0][0], 2.0);
  EXPECT_LT(replay[0][1], 2.0);
  EXPECT_GT(r.sit_stand[0]->equilibrium_change_deg, 5.0);
  // Stand-to-sit: K, B, θ_eq and torque within 2 %, by the replay and as reported.
  for (std::size_t q = 0; q < 4; ++q) EXPECT_LT(replay[1][q], 2.0) << q;
  EXPECT_LT(std::abs(a.sit_stand.stand_to_sit_change_pct()), 2.0);
  const SitStandRealized& sit = *r.sit_stand[1];
  for (double v : {sit.stiffness_change_pct, sit.damping_change_pct, sit.equilibrium_change_pct,
                   sit.torque_change_pct, std::abs(sit.change_pct)})
    EXPECT_LT(v, 2.0);
  // The realized report agrees with the replay (different velocity means and device limits).
  EXPECT_NEAR(r.sit_stand[0]->change_pct, a.sit_stand.sit_to_stand_change_pct(), 1.0);
  EXPECT_NEAR(r.sit_stand[0]->stiffness_change_pct, replay[0][0], 0.5);
  session.apply(ClinicalParameters{});
}

// The untuned fit is the one the session starts with, byte for byte, after sit-stand tuning.
TEST(Realized, SitStandBackToZeroIsTheUntunedModel) {
  TuningSession session(population());
  const auto untuned = model_bin(session.model());
  ClinicalParameters p;
  p.sit_to_stand_pct = 30, p.stand_to_sit_pct = -10;
  session.apply(p);
  EXPECT_NE(model_bin(session.model()), untuned);
  session.apply(ClinicalParameters{});
  EXPECT_EQ(model_bin(session.model()), untuned);
}

// One parameter set, one model: three paths to the same parameters give the same model.bin bytes.
TEST(Realized, ThreePathsToTheSameParametersGiveByteIdenticalModels) {
  const ClinicalParameters target = find_preset("case-study-TF01")->parameters;
  TuningSession direct(population());
  direct.apply(target);
  TuningSession round_trip(population());
  ClinicalParameters other = target;
  other.push_off_pct = -30, other.stance_flexion_resistance_pct = 40,
  other.swing_knee_flexion_deg = 12;
  round_trip.apply(other);
  round_trip.apply(ClinicalParameters{});
  round_trip.apply(target);
  TuningSession one_by_one(population());
  ClinicalParameters step;
  step.push_off_pct = target.push_off_pct;
  one_by_one.apply(step);
  one_by_one.apply(target);
  one_by_one.apply(target);  // a repeated apply (a second export) changes nothing
  const auto a = model_bin(direct.model()), b = model_bin(round_trip.model()),
             c = model_bin(one_by_one.model());
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_EQ(control::crc32(a), control::crc32(c));
  // And back to baseline: the same bytes as the untouched baseline (the A/B baseline condition).
  round_trip.apply(ClinicalParameters{});
  EXPECT_EQ(model_bin(round_trip.model()), model_bin(TuningSession(population()).model()));
}

// Held still at the mean angle (θ̇ = 0), the leg commands nearly what it commands along the mean
// motion (|B·θ̄̇| is capped at 0.10 N·m/kg): no spring and damper that cancel along the data. Every
// trained task, every stance phase, both joints; baseline and the case study. The mean angle and
// torque are the training set's (the fit's sums), not the model's; the torque is the controller
// model's evaluation.
TEST(Realized, StaticTorqueStaysNearTheMeanTorqueAndTheKneeEquilibriumInRange) {
  TuningSession session(population());
  for (const char* preset : {"baseline", "case-study-TF01", "stance-flexion-resistance-high",
                             "push-off-high", "push-off-low"}) {
    session.apply(find_preset(preset)->parameters);
    const auto carried = session.carried_contributions();
    double worst[2] = {0, 0}, worst_still[2] = {0, 0}, worst_knee_eq_deg = -1e9;
    for (std::size_t t = 0; t < session.fitter().walking_tasks().size(); ++t) {
      const Task task = session.fitter().walking_tasks()[t];
      for (Joint joint : kProsthesisJoints) {
        const std::size_t j = static_cast<std::size_t>(prosthesis_index(joint));
        const fit::StanceStatistics& st = session.fitter().stance(t, joint).statistics();
        for (int k = 0; k < st.stance_points; ++k) {
          const double theta = st.theta[k] / st.count[k];
          double tau = st.tau[k] / st.count[k];
          if (joint == Joint::kAnkle) tau += carried[t].push_off_offset_Nm_kg[k];
          const ImpedanceParams p = evaluate_stance(session.model().stance[j], phase_at(k),
                                                    task.speed_mps, task.incline_deg);
          // The artefact itself, at every task: held still vs moving along the mean.
          const double theta_dot = st.theta_dot[k] / st.count[k];
          worst_still[j] =
              std::max(worst_still[j], std::abs(p.torque(theta, 0.0) - p.torque(theta, theta_dot)));
          // Against the mean torque, where the task's own fit stands (a bridged task's node is its
          // neighbours' fit, which misses this task's torque by its exclusion error already).
          if (session.fitter().stance(t, joint).result().accepted())
            worst[j] = std::max(worst[j], std::abs(p.torque(theta, 0.0) - tau));
          if (joint == Joint::kKnee)
            worst_knee_eq_deg = std::max(worst_knee_eq_deg, rad_to_deg(p.equilibrium));
        }
      }
    }
    std::printf(
        "%s: static torque vs mean torque (accepted tasks) max knee %.3f ankle %.3f; vs "
        "the moving torque (all tasks) knee %.3f ankle %.3f N*m/kg; knee equilibrium max "
        "%.1f deg\n",
        preset, worst[0], worst[1], worst_still[0], worst_still[1], worst_knee_eq_deg);
    EXPECT_LE(worst_still[0], 0.101) << preset;  // the cap, to the QP's feasibility tolerance
    EXPECT_LE(worst_still[1], 0.101) << preset;
    // Against the mean torque: the held-still band of the fit, through the model the leg runs
    // (task continuity and the evaluator's projection), at every task its own fit stands for.
    EXPECT_LE(worst[0], 0.3 + 1e-6) << preset;
    EXPECT_LE(worst[1], 0.3 + 1e-6) << preset;
    EXPECT_LE(worst_knee_eq_deg, 90.0) << preset;
    // And the paper's limits still hold at every accepted task.
    for (const auto& row : session.fitter().report().stance) {
      if (row.excluded()) continue;
      EXPECT_LE(row.result.normalized_error_pct, row.joint == Joint::kAnkle ? 5.0 : 15.0);
    }
  }
}

namespace {

const Task& level_task(const TuningSession& session) {
  return session.realized_reference().walking[session.realized().level_task].task;
}

/// The knee's stiffness change (%) of the session's model against its baseline at 0, 10, 20 and
/// 30 % of stance at the level task, evaluated on the controller's model (brute force).
std::array<double, 4> knee_stiffness_change_pct(const TuningSession& session) {
  const Task task = level_task(session);
  const double toe_off =
      evaluate_toe_off(session.model().stance[0], task.speed_mps, task.incline_deg);
  std::array<double, 4> change{};
  for (std::size_t i = 0; i < change.size(); ++i) {
    const double s = 0.1 * static_cast<double>(i) * toe_off;
    const double k0 =
        evaluate_stance(session.baseline_model().stance[0], s, task.speed_mps, task.incline_deg)
            .stiffness;
    const double k1 =
        evaluate_stance(session.model().stance[0], s, task.speed_mps, task.incline_deg).stiffness;
    change[i] = 100.0 * (k1 / k0 - 1.0);
  }
  return change;
}

}  // namespace

// Stance flexion resistance acts over weight acceptance: +50 % raises the knee's stiffness by
// 50 % at heel strike and by at least 25 % at 10 % and 20 % of stance, at level ground, measured
// on the controller's model (brute force: the evaluated K at those stance fractions).
TEST(Realized, StanceFlexionResistanceActsOverWeightAcceptance) {
  TuningSession& session = shared_session();
  ClinicalParameters p;
  p.stance_flexion_resistance_pct = 50;
  session.apply(p);
  const Task task = level_task(session);
  const std::array<double, 4> change = knee_stiffness_change_pct(session);
  std::printf(
      "stance flexion resistance +50 %%: K change at 0/10/20/30 %% of stance "
      "%+.1f/%+.1f/%+.1f/%+.1f %%\n",
      change[0], change[1], change[2], change[3]);
  EXPECT_NEAR(change[0], 50.0, 1.0);
  EXPECT_GE(change[1], 25.0);
  EXPECT_GE(change[2], 25.0);
  // realized() returns by value: hold it before taking references into it.
  const RealizedChanges rc = session.realized();
  const auto& r = rc.level()->stiffness_change_pct;
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r[i], change[i], 1e-9);
  // The response to a 5° deviation is −K·5° at every stance sample (baseline and tuned).
  ASSERT_FALSE(rc.deviation_Nm_kg.empty());
  const double k_hs =
      evaluate_stance(session.model().stance[0], 0.0, task.speed_mps, task.incline_deg).stiffness;
  EXPECT_NEAR(rc.deviation_Nm_kg[0], -k_hs * deg_to_rad(5.0), 1e-12);
  session.apply(ClinicalParameters{});
}

// Symmetric for a softer knee: −50 % lowers K by 50 % at heel strike and by at least 25 % at 10 %
// and 20 % of stance (a floor alone stopped at the data's own optimum, −21 %), brute force as
// above.
TEST(Realized, NegativeStanceFlexionResistanceSoftensWeightAcceptance) {
  TuningSession& session = shared_session();
  ClinicalParameters p;
  p.stance_flexion_resistance_pct = -50;
  session.apply(p);
  const std::array<double, 4> change = knee_stiffness_change_pct(session);
  std::printf(
      "stance flexion resistance -50 %%: K change at 0/10/20/30 %% of stance "
      "%+.1f/%+.1f/%+.1f/%+.1f %% (applied %+.1f %%)\n",
      change[0], change[1], change[2], change[3], session.stance_flexion_applied_pct());
  EXPECT_NEAR(change[0], -50.0, 1.0);
  EXPECT_LE(change[1], -25.0);
  EXPECT_LE(change[2], -25.0);
  for (const auto& row : session.fitter().report().stance) {
    if (row.excluded()) continue;
    EXPECT_LE(row.result.normalized_error_pct, row.joint == Joint::kAnkle ? 5.0 : 15.0);
  }
  session.apply(ClinicalParameters{});
}

// At most 30 % of a task's subjects are left out; a task that would need more is bridged and
// reported as excluded. The case study keeps at least 7 of 10 everywhere.
TEST(Realized, NoTaskLeavesOutMoreThanThirtyPercentOfItsSubjects) {
  TuningSession session(population());
  session.apply(find_preset("case-study-TF01")->parameters);
  for (const auto& row : session.fitter().report().stance) {
    const auto& res = row.result;
    if (!res.excluded_trajectories.empty())
      std::printf("%s %s: kept %d of %d%s\n", std::string(to_string(row.joint)).c_str(),
                  describe(row.task).c_str(), res.trajectories_kept, res.trajectories_total,
                  row.excluded() ? " (bridged)" : "");
    EXPECT_GE(res.trajectories_kept, 7) << describe(row.task);
    EXPECT_LE(res.trajectories_total - res.trajectories_kept, 3);
  }
}

}  // namespace legtune::tuning
