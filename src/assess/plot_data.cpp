#include "legtune/assess/plot_data.hpp"

#include <cmath>

#include "legtune/core/phase.hpp"
#include "legtune/core/units.hpp"

namespace legtune::assess {

using data::Curve;

namespace {

using nlohmann::json;

json curve_json(const Curve& curve, const PlotDataSettings& settings, double scale = 1.0) {
  json values = json::array();
  for (std::size_t k = 0; k < kPhasePoints; k += settings.phase_step) {
    const double v = curve[static_cast<int>(k)] * scale;
    values.push_back(std::isfinite(v) ? json(round_significant(v, settings.significant_digits))
                                      : json(nullptr));
  }
  return values;
}

json impedance_json(const OpenLoopJoint& joint, const PlotDataSettings& settings) {
  return {{"stiffness_Nm_per_rad_kg", curve_json(joint.stiffness, settings)},
          {"damping_Nms_per_rad_kg", curve_json(joint.damping, settings)},
          {"equilibrium_deg", curve_json(joint.equilibrium, settings, rad_to_deg(1.0))}};
}

json walking_json(const OpenLoopTask& task, const PlotDataSettings& settings) {
  const OpenLoopJoint& knee = task.joints[0];
  const OpenLoopJoint& ankle = task.joints[1];
  json knee_j{{"torque_Nm_per_kg", curve_json(knee.torque, settings)},
              {"swing_reference_deg", curve_json(knee.swing_reference, settings, rad_to_deg(1.0))}};
  json ankle_j{{"torque_Nm_per_kg", curve_json(ankle.torque, settings)}};
  if (task.task.speed_mps == settings.impedance_speed_mps) {
    knee_j.update(impedance_json(knee, settings));
    ankle_j.update(impedance_json(ankle, settings));
  }
  return {
      {"speed_mps", task.task.speed_mps},
      {"incline_deg", task.task.incline_deg},
      {"toe_off_pct", round_significant(100.0 * task.toe_off_phase, settings.significant_digits)},
      {"knee", knee_j},
      {"ankle", ankle_j}};
}

json sit_stand_json(const OpenLoopTask& task, const PlotDataSettings& settings) {
  return {{"activity", to_string(task.task.activity)},
          {"knee", {{"torque_Nm_per_kg", curve_json(task.joints[0].torque, settings)}}},
          {"ankle", {{"torque_Nm_per_kg", curve_json(task.joints[1].torque, settings)}}}};
}

}  // namespace

double round_significant(double value, int digits) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  const double magnitude = std::floor(std::log10(std::abs(value)));
  const double exponent = static_cast<double>(digits - 1) - magnitude;
  // Multiply and divide by an exact power of ten (never by 0.1, which is inexact).
  if (exponent >= 0) {
    const double scale = std::pow(10.0, exponent);
    return std::round(value * scale) / scale;
  }
  const double scale = std::pow(10.0, -exponent);
  return std::round(value / scale) * scale;
}

json plot_data_json(const OpenLoopRun& replay, const PlotDataSettings& settings) {
  json phase = json::array();
  for (std::size_t k = 0; k < kPhasePoints; k += settings.phase_step)
    phase.push_back(round_significant(100.0 * phase_at(k), settings.significant_digits));
  json walking = json::array(), sit_stand = json::array();
  for (const OpenLoopTask& task : replay.tasks) {
    if (task.task.activity == Activity::kWalk)
      walking.push_back(walking_json(task, settings));
    else
      sit_stand.push_back(sit_stand_json(task, settings));
  }
  return {{"phase_pct", phase},
          {"walking", walking},
          {"sit_stand", sit_stand},
          {"impedance_speed_mps", settings.impedance_speed_mps}};
}

}  // namespace legtune::assess
