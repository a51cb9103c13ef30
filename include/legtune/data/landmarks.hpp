#pragma once
#include <nlohmann/json.hpp>

#include "legtune/data/dataset.hpp"

// Clinical landmarks of population-mean gait at one task: what a gait lab reads off a curve first.
// Used by the demo report and by the plausibility tests of the synthetic population.

namespace legtune::data {

struct WalkingLandmarks {
  double knee_loading_flexion_deg;      ///< max knee flexion in the first 25 % of the cycle
  double knee_peak_swing_flexion_deg;   ///< max knee flexion after 50 %
  double knee_peak_swing_phase;         ///< where it occurs
  double ankle_peak_dorsiflexion_deg;   ///< max in stance
  double ankle_peak_plantarflexion_deg; ///< min after toe-off
  double ankle_peak_plantarflexor_moment_Nm_kg;  ///< magnitude of the most negative moment
  double ankle_peak_plantarflexor_phase;
  double knee_peak_extensor_moment_Nm_kg;  ///< magnitude of the most negative moment before 30 %
  double hip_flexion_at_heel_strike_deg;
  double hip_peak_extensor_moment_Nm_kg;   ///< magnitude of the most negative moment before 30 %
  double toe_off_phase;                    ///< mean over all strides
  double stride_duration_s;                ///< mean over all strides
};

WalkingLandmarks walking_landmarks(const Dataset& data, const Task& task);

struct SitStandLandmarks {
  double knee_start_deg, knee_end_deg;
  double thigh_start_deg, thigh_end_deg;
  double knee_peak_extensor_moment_Nm_kg;
  double knee_peak_extensor_moment_phase;
  double duration_s;
};

SitStandLandmarks sit_stand_landmarks(const Dataset& data, Activity activity);

nlohmann::json to_json(const WalkingLandmarks& l);
nlohmann::json to_json(const SitStandLandmarks& l);

}  // namespace legtune::data
