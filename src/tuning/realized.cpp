#include "legtune/tuning/realized.hpp"

#include <algorithm>
#include <cmath>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"

namespace legtune::tuning {

namespace {

constexpr std::size_t kJointKnee = 0, kJointAnkle = 1;

double change_pct(double baseline, double tuned) {
  return baseline != 0.0 ? 100.0 * (tuned / baseline - 1.0) : 0.0;
}

/// The phase samples of the task's stance (s < toe-off of the model at that task).
std::size_t stance_samples(const StanceJointModel& m, const Task& task) {
  const double toe_off = evaluate_toe_off(m, task.speed_mps, task.incline_deg);
  std::size_t n = 0;
  while (n < kPhasePoints && phase_at(n) < toe_off) ++n;
  return n;
}

std::size_t find_level(const std::vector<fit::TaskKinematics>& walking) {
  std::size_t best = 0;
  double best_distance = 1e18;
  for (std::size_t t = 0; t < walking.size(); ++t) {
    const double d = std::abs(walking[t].task.speed_mps - kBaselineSpeedMps) * 100.0 +
                     std::abs(walking[t].task.incline_deg - kBaselineInclineDeg);
    if (d < best_distance) best_distance = d, best = t;
  }
  return best;
}

WalkingRealized walking_realized(const GaitModel& base, const GaitModel& tuned,
                                 const fit::TaskKinematics& k) {
  WalkingRealized w;
  w.task = k.task;
  w.push_off_baseline_Nm_kg = push_off_peak_Nm_kg(base.stance[kJointAnkle], k);
  w.push_off_Nm_kg = push_off_peak_Nm_kg(tuned.stance[kJointAnkle], k);
  w.push_off_change_pct = change_pct(w.push_off_baseline_Nm_kg, w.push_off_Nm_kg);
  w.swing_peak_baseline_deg =
      rad_to_deg(swing_peak_flexion_rad(base.swing[kJointKnee], base.stance[kJointKnee], k.task));
  w.swing_peak_deg =
      rad_to_deg(swing_peak_flexion_rad(tuned.swing[kJointKnee], tuned.stance[kJointKnee], k.task));
  w.swing_change_deg = w.swing_peak_deg - w.swing_peak_baseline_deg;
  for (std::size_t i = 0; i < kStiffnessReportFractions.size(); ++i) {
    const double x = kStiffnessReportFractions[i];
    w.stiffness_baseline[i] = stance_stiffness_at(base.stance[kJointKnee], k.task, x);
    w.stiffness[i] = stance_stiffness_at(tuned.stance[kJointKnee], k.task, x);
    w.stiffness_change_pct[i] = change_pct(w.stiffness_baseline[i], w.stiffness[i]);
  }
  return w;
}

}  // namespace

RealizedReference realized_reference(const data::Dataset& data, const std::vector<Task>& walking,
                                     bool sit_stand, const fit::TrainingSelection& selection) {
  RealizedReference r;
  for (const Task& task : walking) r.walking.push_back(fit::mean_kinematics(data, task, selection));
  if (sit_stand) {
    r.sit_stand[0] = fit::mean_kinematics(data, sit_stand_task(Activity::kSitToStand), selection);
    r.sit_stand[1] = fit::mean_kinematics(data, sit_stand_task(Activity::kStandToSit), selection);
  }
  return r;
}

double push_off_peak_Nm_kg(const StanceJointModel& ankle, const fit::TaskKinematics& k) {
  const std::size_t n = stance_samples(ankle, k.task);
  double peak = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const ImpedanceParams p =
        evaluate_stance(ankle, phase_at(i), k.task.speed_mps, k.task.incline_deg);
    peak = std::min(peak, p.torque(k.angle[kJointAnkle][static_cast<Eigen::Index>(i)],
                                   k.velocity[kJointAnkle][static_cast<Eigen::Index>(i)]));
  }
  return peak;
}

double stance_stiffness_at(const StanceJointModel& knee, const Task& task, double x) {
  const double toe_off = evaluate_toe_off(knee, task.speed_mps, task.incline_deg);
  return evaluate_stance(knee, x * toe_off, task.speed_mps, task.incline_deg).stiffness;
}

double swing_peak_flexion_rad(const SwingJointModel& knee, const StanceJointModel& knee_stance,
                              const Task& task) {
  const std::size_t first = stance_samples(knee_stance, task);
  double peak = -1e9;
  for (std::size_t i = first; i < kPhasePoints; ++i)
    peak = std::max(peak, evaluate_swing(knee, phase_at(i), task.speed_mps, task.incline_deg));
  return peak;
}

double sit_stand_peak_knee_torque_Nm_kg(const SitStandJointModel& knee, const SitStandPhaseMap& map,
                                        const fit::TaskKinematics& k) {
  double peak = 0.0;
  for (Eigen::Index i = 0; i < k.thigh.size(); ++i) {
    const double w = k.velocity[kJointKnee][i];
    const ImpedanceParams p = evaluate_sit_stand(knee, map.phase(k.thigh[i]), w);
    peak = std::min(peak, p.torque(k.angle[kJointKnee][i], w));
  }
  return peak;
}

SitStandRealized sit_stand_realized(const SitStandJointModel& base, const SitStandJointModel& tuned,
                                    const SitStandPhaseMap& map, const fit::TaskKinematics& k) {
  SitStandRealized r;
  r.peak_baseline_Nm_kg = sit_stand_peak_knee_torque_Nm_kg(base, map, k);
  r.peak_Nm_kg = sit_stand_peak_knee_torque_Nm_kg(tuned, map, k);
  r.change_pct = change_pct(r.peak_baseline_Nm_kg, r.peak_Nm_kg);
  // Largest change and largest baseline magnitude of K, B, θ_eq, τ along the trajectory.
  std::array<double, 4> change{}, scale{};
  for (Eigen::Index i = 0; i < k.thigh.size(); ++i) {
    const double s = map.phase(k.thigh[i]), w = k.velocity[kJointKnee][i];
    const double theta = k.angle[kJointKnee][i];
    const ImpedanceParams b = evaluate_sit_stand(base, s, w), t = evaluate_sit_stand(tuned, s, w);
    const std::array<double, 4> vb = {b.stiffness, b.damping, b.equilibrium, b.torque(theta, w)};
    const std::array<double, 4> vt = {t.stiffness, t.damping, t.equilibrium, t.torque(theta, w)};
    for (std::size_t q = 0; q < 4; ++q) {
      change[q] = std::max(change[q], std::abs(vt[q] - vb[q]));
      scale[q] = std::max(scale[q], std::abs(vb[q]));
    }
  }
  auto relative = [&](std::size_t q) {
    return scale[q] > 0.0 ? 100.0 * change[q] / scale[q] : 0.0;
  };
  r.stiffness_change_pct = relative(0);
  r.damping_change_pct = relative(1);
  r.equilibrium_change_deg = rad_to_deg(change[2]);
  r.equilibrium_change_pct = relative(2);
  r.torque_change_pct = relative(3);
  return r;
}

double static_torque_deviation_Nm_kg(const StanceJointModel& joint, const fit::TaskKinematics& k) {
  const std::size_t j = static_cast<std::size_t>(prosthesis_index(joint.joint));
  const std::size_t n = stance_samples(joint, k.task);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const ImpedanceParams p =
        evaluate_stance(joint, phase_at(i), k.task.speed_mps, k.task.incline_deg);
    const double theta = k.angle[j][static_cast<Eigen::Index>(i)];
    const double still = p.torque(theta, 0.0);
    const double moving = p.torque(theta, k.velocity[j][static_cast<Eigen::Index>(i)]);
    worst = std::max(worst, std::abs(still - moving));
  }
  return worst;
}

std::vector<double> deviation_response_Nm_kg(const StanceJointModel& joint,
                                             const fit::TaskKinematics& k, double deviation_rad) {
  const std::size_t j = static_cast<std::size_t>(prosthesis_index(joint.joint));
  std::vector<double> out;
  for (std::size_t i = 0; i < stance_samples(joint, k.task); ++i) {
    const ImpedanceParams p =
        evaluate_stance(joint, phase_at(i), k.task.speed_mps, k.task.incline_deg);
    const double theta = k.angle[j][static_cast<Eigen::Index>(i)];
    const double w = k.velocity[j][static_cast<Eigen::Index>(i)];
    out.push_back(p.torque(theta + deviation_rad, w) - p.torque(theta, w));
  }
  return out;
}

RealizedChanges realized_changes(const GaitModel& base, const GaitModel& tuned,
                                 const RealizedReference& reference) {
  RealizedChanges out;
  const bool walking = base.activities.walking && tuned.activities.walking;
  if (!reference.walking.empty() && !walking)
    throw Error("realized changes: the reference has walking tasks but a model has no walking");
  for (const fit::TaskKinematics& k : reference.walking)
    out.walking.push_back(walking_realized(base, tuned, k));
  out.level_task = find_level(reference.walking);
  if (walking && !reference.walking.empty()) {
    const fit::TaskKinematics& level = reference.walking[out.level_task];
    const double deviation = deg_to_rad(kDeviationResponseDeg);
    out.deviation_baseline_Nm_kg =
        deviation_response_Nm_kg(base.stance[kJointKnee], level, deviation);
    out.deviation_Nm_kg = deviation_response_Nm_kg(tuned.stance[kJointKnee], level, deviation);
    // The tuned model's toe-off at level is the baseline's (toe-off is data): same samples.
    out.deviation_Nm_kg.resize(out.deviation_baseline_Nm_kg.size(), 0.0);
    for (std::size_t i = 0; i < out.deviation_baseline_Nm_kg.size(); ++i)
      out.deviation_phase_pct.push_back(100.0 * phase_at(i));
  }
  for (std::size_t d = 0; d < 2; ++d) {
    if (!reference.sit_stand[d]) continue;
    if (!(base.activities.sit_stand && tuned.activities.sit_stand))
      throw Error("realized changes: the reference has sit-stand but a model has no sit-stand");
    // The phase map is the data's, the same in both models.
    out.sit_stand[d] = sit_stand_realized(base.sit_stand[kJointKnee], tuned.sit_stand[kJointKnee],
                                          base.sit_stand_phase, *reference.sit_stand[d]);
  }
  return out;
}

}  // namespace legtune::tuning
