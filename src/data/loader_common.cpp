#include "loader_common.hpp"

#include <cmath>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"

namespace legtune::data::detail {

double estimated_duration_s(const Task& task, const LoadSettings& settings) {
  return task.activity == Activity::kWalk ? estimated_stride_duration_s(task.speed_mps)
                                          : settings.sit_stand_duration_s;
}

void fill_toe_off(Trial& trial, ToeOffTally& tally) {
  const auto n = static_cast<Eigen::Index>(trial.stride_count());
  if (trial.task.activity != Activity::kWalk) {
    trial.toe_off_phase = Eigen::VectorXd::Constant(n, std::nan(""));
    return;
  }
  trial.toe_off_phase.resize(n);
  const double estimate = estimated_toe_off_phase(trial.task.speed_mps);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!trial.has(Channel::kVerticalGrf)) {
      trial.toe_off_phase[j] = estimate;
      ++tally.estimated_no_force;
      continue;
    }
    const Eigen::VectorXd grf = trial.channels[index_of(Channel::kVerticalGrf)].col(j);
    if (const auto detected = detect_toe_off(grf)) {
      trial.toe_off_phase[j] = *detected;
      ++tally.detected;
    } else {
      trial.toe_off_phase[j] = estimate;
      ++tally.estimated_not_found;
    }
  }
}

std::vector<std::string> toe_off_notes(const ToeOffTally& t) {
  std::vector<std::string> notes;
  const std::string how =
      "toe-off phase estimated from speed (estimated_toe_off_phase: 0.62 - 0.05 * (v - 0.8))";
  if (t.estimated_no_force > 0) {
    notes.push_back(how + " for " + std::to_string(t.estimated_no_force) +
                    " walking strides without vertical_grf");
  }
  if (t.estimated_not_found > 0) {
    notes.push_back(how + " for " + std::to_string(t.estimated_not_found) +
                    " walking strides whose vertical_grf never fell below 0.05 BW after 20 %");
  }
  return notes;
}

std::string duration_note(std::size_t count, std::string_view why, const LoadSettings& settings) {
  if (count == 0) return "";
  return std::to_string(count) + " stride durations " + std::string(why) +
         ": estimated as T = 1.10 s * v^-0.6 for walking (estimated_stride_duration_s) and " +
         format_number(settings.sit_stand_duration_s) +
         " s per sit-stand motion; joint velocities of these strides rest on the estimate";
}

namespace {

/// The plausible range of a channel in file units, its unit and the settings field that holds it.
struct ChannelRange {
  double lo, hi;
  const char* unit;
  const char* field;
};

ChannelRange plausible_range(Channel c, const PlausibilityLimits& p) {
  if (is_angle(c))
    return {-p.angle_abs_max_deg, p.angle_abs_max_deg, "deg", "plausibility.angle_abs_max_deg"};
  if (is_moment(c)) {
    return {-p.moment_abs_max_Nm_per_kg, p.moment_abs_max_Nm_per_kg, "N*m/kg",
            "plausibility.moment_abs_max_Nm_per_kg"};
  }
  return {p.vertical_grf_min_bw, p.vertical_grf_max_bw, "BW", "plausibility.vertical_grf_*_bw"};
}

}  // namespace

void check_plausible(const Dataset& data, const LoadSettings& settings) {
  const PlausibilityLimits& p = settings.plausibility;
  for (const Subject& s : data.subjects()) {
    if (!(s.mass_kg >= p.mass_min_kg && s.mass_kg <= p.mass_max_kg)) {
      throw Error(data.source() + ": subject " + s.id + ": " +
                  outside_message("mass_kg", s.mass_kg, p.mass_min_kg, p.mass_max_kg) +
                  " (plausibility.mass_*_kg)");
    }
  }
  for (const Trial& t : data.trials()) {
    for (Channel c : kAllChannels) {
      if (!t.has(c)) continue;
      const ChannelRange r = plausible_range(c, p);
      const StrideBlock& block = t.channels[index_of(c)];
      for (Eigen::Index j = 0; j < block.cols(); ++j) {
        for (Eigen::Index k = 0; k < block.rows(); ++k) {
          const double v = is_angle(c) ? rad_to_deg(block(k, j)) : block(k, j);
          if (v >= r.lo && v <= r.hi) continue;
          throw Error(data.source() + ": " + data.subjects()[t.subject].id + " " +
                      describe(t.task) + ": " + std::string(to_string(c)) + " = " +
                      format_number(v) + " " + r.unit + " at stride " + std::to_string(j + 1) +
                      ", phase point " + std::to_string(k) + " is outside [" +
                      format_number(r.lo) + ", " + format_number(r.hi) + "] " + r.unit +
                      " (physiologically implausible: a corrupt or mis-scaled file; the bound is " +
                      r.field + " of the load settings)");
        }
      }
    }
  }
}

}  // namespace legtune::data::detail
