#include "legtune/data/landmarks.hpp"

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"

namespace legtune::data {
namespace {

int index_at(double phase) { return static_cast<int>(phase * static_cast<double>(kPhasePoints)); }

/// Mean of a per-stride quantity over every stride of every subject at the task.
double pooled_stride_mean(const Dataset& data, const Task& task, bool toe_off) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < data.subjects().size(); ++s) {
    if (const Trial* t = data.find(s, task)) {
      sum += (toe_off ? t->toe_off_phase : t->stride_duration_s).sum();
      n += t->stride_count();
    }
  }
  if (n == 0) throw Error("landmarks: no trial at " + describe(task));
  return sum / static_cast<double>(n);
}

}  // namespace

WalkingLandmarks walking_landmarks(const Dataset& data, const Task& task) {
  const Curve knee = population_mean(data, task, Channel::kKneeAngle) * rad_to_deg(1.0);
  const Curve ankle = population_mean(data, task, Channel::kAnkleAngle) * rad_to_deg(1.0);
  const Curve hip = population_mean(data, task, Channel::kHipAngle) * rad_to_deg(1.0);
  const Curve ankle_m = population_mean(data, task, Channel::kAnkleMoment);
  const Curve knee_m = population_mean(data, task, Channel::kKneeMoment);
  const Curve hip_m = population_mean(data, task, Channel::kHipMoment);
  const double toe_off = pooled_stride_mean(data, task, true);
  const int early = index_at(0.25), half = index_at(0.5), third = index_at(0.3);
  const int stance_end = index_at(toe_off);

  WalkingLandmarks l{};
  l.knee_loading_flexion_deg = knee.head(early).maxCoeff();
  Eigen::Index at = 0;
  l.knee_peak_swing_flexion_deg = knee.tail(knee.size() - half).maxCoeff(&at);
  l.knee_peak_swing_phase = phase_at(static_cast<std::size_t>(half + at));
  l.ankle_peak_dorsiflexion_deg = ankle.head(stance_end).maxCoeff();
  l.ankle_peak_plantarflexion_deg = ankle.tail(ankle.size() - stance_end).minCoeff();
  l.ankle_peak_plantarflexor_moment_Nm_kg = -ankle_m.minCoeff(&at);
  l.ankle_peak_plantarflexor_phase = phase_at(static_cast<std::size_t>(at));
  l.knee_peak_extensor_moment_Nm_kg = -knee_m.head(third).minCoeff();
  l.hip_flexion_at_heel_strike_deg = hip[0];
  l.hip_peak_extensor_moment_Nm_kg = -hip_m.head(third).minCoeff();
  l.toe_off_phase = toe_off;
  l.stride_duration_s = pooled_stride_mean(data, task, false);
  return l;
}

SitStandLandmarks sit_stand_landmarks(const Dataset& data, Activity activity) {
  const Task task = sit_stand_task(activity);
  const Curve knee = population_mean(data, task, Channel::kKneeAngle) * rad_to_deg(1.0);
  const Curve thigh = population_mean(data, task, Channel::kThighAngle) * rad_to_deg(1.0);
  const Curve knee_m = population_mean(data, task, Channel::kKneeMoment);
  SitStandLandmarks l{};
  l.knee_start_deg = knee[0];
  l.knee_end_deg = knee[knee.size() - 1];
  l.thigh_start_deg = thigh[0];
  l.thigh_end_deg = thigh[thigh.size() - 1];
  Eigen::Index at = 0;
  l.knee_peak_extensor_moment_Nm_kg = -knee_m.minCoeff(&at);
  l.knee_peak_extensor_moment_phase = phase_at(static_cast<std::size_t>(at));
  l.duration_s = pooled_stride_mean(data, task, false);
  return l;
}

nlohmann::json to_json(const WalkingLandmarks& l) {
  return {{"knee_loading_flexion_deg", l.knee_loading_flexion_deg},
          {"knee_peak_swing_flexion_deg", l.knee_peak_swing_flexion_deg},
          {"knee_peak_swing_phase", l.knee_peak_swing_phase},
          {"ankle_peak_dorsiflexion_deg", l.ankle_peak_dorsiflexion_deg},
          {"ankle_peak_plantarflexion_deg", l.ankle_peak_plantarflexion_deg},
          {"ankle_peak_plantarflexor_moment_Nm_kg", l.ankle_peak_plantarflexor_moment_Nm_kg},
          {"ankle_peak_plantarflexor_phase", l.ankle_peak_plantarflexor_phase},
          {"knee_peak_extensor_moment_Nm_kg", l.knee_peak_extensor_moment_Nm_kg},
          {"hip_flexion_at_heel_strike_deg", l.hip_flexion_at_heel_strike_deg},
          {"hip_peak_extensor_moment_Nm_kg", l.hip_peak_extensor_moment_Nm_kg},
          {"toe_off_phase", l.toe_off_phase},
          {"stride_duration_s", l.stride_duration_s}};
}

nlohmann::json to_json(const SitStandLandmarks& l) {
  return {{"knee_start_deg", l.knee_start_deg},
          {"knee_end_deg", l.knee_end_deg},
          {"thigh_start_deg", l.thigh_start_deg},
          {"thigh_end_deg", l.thigh_end_deg},
          {"knee_peak_extensor_moment_Nm_kg", l.knee_peak_extensor_moment_Nm_kg},
          {"knee_peak_extensor_moment_phase", l.knee_peak_extensor_moment_phase},
          {"duration_s", l.duration_s}};
}

}  // namespace legtune::data
