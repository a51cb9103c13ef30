#include "legtune/io/fit_json.hpp"

#include <cmath>
#include <string>

#include "legtune/core/units.hpp"

namespace legtune::io {
namespace {

using nlohmann::json;

json bounds_json(const fit::StanceJointBounds& b) {
  return {{"stiffness_min_heel_strike_Nm_per_rad_kg", b.stiffness_min_heel_strike_Nm_per_rad_kg},
          {"stiffness_min_Nm_per_rad_kg", b.stiffness_min_Nm_per_rad_kg},
          {"damping_min_Nms_per_rad_kg", b.damping_min_Nms_per_rad_kg},
          {"damping_max_Nms_per_rad_kg", b.damping_max_Nms_per_rad_kg},
          {"equilibrium_min_deg", rad_to_deg(b.equilibrium_min_rad)},
          {"equilibrium_max_deg", rad_to_deg(b.equilibrium_max_rad)},
          {"heel_strike_window_flat_fraction", b.heel_strike_window_flat},
          {"heel_strike_window_end_fraction", b.heel_strike_window_end}};
}

/// The reports' one-line notes: "<activity>: not available: <reason>".
json notes_json(const std::vector<fit::UnavailableActivity>& unavailable) {
  json notes = json::array();
  for (const fit::UnavailableActivity& u : unavailable) notes.push_back(u.note());
  return notes;
}

json unavailable_json(const std::vector<fit::UnavailableActivity>& unavailable) {
  json out = json::array();
  for (const fit::UnavailableActivity& u : unavailable)
    out.push_back({{"activity", activity_key(u.activity)}, {"reason", u.reason}});
  return out;
}

}  // namespace

json settings_json(const fit::ModelFitSettings& s) {
  json j;
  j["training"] = {{"source", fit::to_string(s.training.source)},
                   {"subject_id", s.training.subject_id}};
  j["stance"] = {{"order", s.stance.order},
                 {"basis", "shifted_legendre_on_stance_fraction"},
                 {"constraint_grid_points", s.stance.constraint_grid_points},
                 {"tikhonov_relative", s.stance.tikhonov},
                 {"acceptance_knee_pct", s.stance.acceptance_knee_pct},
                 {"acceptance_ankle_pct", s.stance.acceptance_ankle_pct},
                 {"bound_between_grid_points", s.stance.bound_between_grid_points},
                 {"exclude_trajectories", s.stance.exclude_trajectories},
                 {"max_excluded_fraction", s.stance.max_excluded_fraction},
                 {"max_damping_torque_Nm_kg", s.stance.max_damping_torque_Nm_kg},
                 {"offset_on_mean_trajectory", s.stance.offset_on_mean_trajectory},
                 {"knee", bounds_json(s.stance.bounds[0])},
                 {"ankle", bounds_json(s.stance.bounds[1])}};
  j["swing"] = {{"knee",
                 {{"speed_degree", s.swing.joints[0].speed_degree},
                  {"incline_degree", s.swing.joints[0].incline_degree}}},
                {"ankle",
                 {{"speed_degree", s.swing.joints[1].speed_degree},
                  {"incline_degree", s.swing.joints[1].incline_degree}}},
                {"ridge", s.swing.ridge},
                {"weighting",
                 s.swing.weighting == fit::SwingTaskWeighting::kStrides ? "strides" : "task_mean"}};
  auto sit_stand_bounds = [](const fit::SitStandJointBounds& b) {
    return json{{"stiffness_min_Nm_per_rad_kg", b.stiffness_min_Nm_per_rad_kg},
                {"damping_min_Nms_per_rad_kg", b.damping_min_Nms_per_rad_kg},
                {"damping_max_Nms_per_rad_kg", b.damping_max_Nms_per_rad_kg},
                {"equilibrium_min_deg", rad_to_deg(b.equilibrium_min_rad)},
                {"equilibrium_max_deg", rad_to_deg(b.equilibrium_max_rad)}};
  };
  j["sit_stand"] = {{"order", s.sit_stand.order},
                    {"constraint_grid_points", s.sit_stand.constraint_grid_points},
                    {"saturation_velocity_rad_s", s.sit_stand.saturation_velocity_rad_s},
                    {"tikhonov_relative", s.sit_stand.tikhonov},
                    {"knee", sit_stand_bounds(s.sit_stand.bounds[0])},
                    {"ankle", sit_stand_bounds(s.sit_stand.bounds[1])}};
  return j;
}

json excluded_tasks_json(const fit::FitReport& report) {
  json excluded = json::array();
  for (const auto& row : report.stance) {
    if (!row.excluded()) continue;
    excluded.push_back({{"joint", to_string(row.joint)},
                        {"speed_mps", row.task.speed_mps},
                        {"incline_deg", row.task.incline_deg},
                        {"reason", row.result.reason}});
  }
  return excluded;
}

namespace {

/// The trajectories one task's fit left out, with the errors that made each go.
json left_out_of(const fit::StanceFitResult& res) {
  json left_out = json::array();
  for (const auto& e : res.excluded_trajectories) {
    left_out.push_back({{"subject", e.subject_id},
                        {"normalized_error_pct", e.normalized_error_pct},
                        {"task_normalized_error_pct", e.task_normalized_error_pct},
                        {"why", "the task's fit with it missed the acceptance limit; the fit "
                                "met this trajectory worst"}});
  }
  return left_out;
}

}  // namespace

json left_out_trajectories_json(const fit::FitReport& report) {
  json out = json::array();
  for (const auto& row : report.stance) {
    const auto& res = row.result;
    if (res.excluded_trajectories.empty()) continue;
    out.push_back({{"joint", to_string(row.joint)},
                   {"speed_mps", row.task.speed_mps},
                   {"incline_deg", row.task.incline_deg},
                   {"trajectories_kept", res.trajectories_kept},
                   {"trajectories_total", res.trajectories_total},
                   {"left_out", left_out_of(res)}});
  }
  return out;
}

json fit_gauges_json(const fit::FitReport& r) {
  // An activity the data lack has no VAF: null, not a 0 that reads as a failed fit.
  const auto vaf_pair = [](bool available, double knee, double ankle) {
    return available ? json{{"knee", knee}, {"ankle", ankle}} : json{{"knee", nullptr}, {"ankle", nullptr}};
  };
  return {
      {"vaf",
       {{"walking", vaf_pair(r.activities.walking, r.stance_vaf[0], r.stance_vaf[1])},
        {"sit_stand", vaf_pair(r.activities.sit_stand, r.sit_stand[0].vaf, r.sit_stand[1].vaf)}}},
      {"activities", {{"walking", r.activities.walking}, {"sit_stand", r.activities.sit_stand}}},
      {"notes", notes_json(r.unavailable)},
      {"unavailable", unavailable_json(r.unavailable)},
      {"excluded", excluded_tasks_json(r)}};
}

namespace {

json stance_row_json(const fit::StanceTaskReport& row) {
  const auto& res = row.result;
  return {{"joint", to_string(row.joint)},
          {"speed_mps", row.task.speed_mps},
          {"incline_deg", row.task.incline_deg},
          {"status", fit::to_string(res.status)},
          {"qp_status", qp::to_string(res.qp_status)},
          {"excluded", row.excluded()},
          {"reason", res.reason},
          {"trajectories_total", res.trajectories_total},
          {"trajectories_kept", res.trajectories_kept},
          {"excluded_trajectories", left_out_of(res)},
          {"vaf", res.vaf},
          {"reference_vaf", res.reference_vaf},
          {"rmse_Nm_kg", res.rmse_Nm_kg},
          {"sample_rmse_Nm_kg", res.sample_rmse_Nm_kg},
          {"normalized_error_pct", res.normalized_error_pct},
          {"iterations", res.iterations},
          {"active_constraints", res.active_set.size()},
          {"solve_time_us", 1e6 * res.solve_time_s}};
}

json swing_json(const fit::SwingFitResult& k) {
  return {{"speed_degree", k.model.speed_degree},
          {"incline_degree", k.model.incline_degree},
          {"degree_note", k.degree_note},
          {"vaf", k.vaf},
          {"rmse_deg", rad_to_deg(k.rmse_rad)},
          {"loto_rmse_deg", rad_to_deg(k.loto_rmse_rad)},
          {"loto_max_rmse_deg", rad_to_deg(k.loto_max_rmse_rad)}};
}

/// Where each stance node's coefficients came from (fitted, bridged, nearest) and with what
/// weights.
json continuity_json(const std::vector<fit::NodeSource>& sources) {
  json nodes = json::array();
  for (const auto& n : sources) {
    json w = json::array();
    for (const auto& [node, weight] : n.weights) w.push_back({{"node", node}, {"weight", weight}});
    nodes.push_back(
        {{"speed_mps", n.speed_mps}, {"incline_deg", n.incline_deg}, {"how", n.how}, {"from", w}});
  }
  return nodes;
}

void add_sit_stand_json(json& section, const std::string& joint, const fit::SitStandFitResult& ss) {
  section["vaf"][joint] = ss.vaf;
  section["vaf_sit_to_stand"][joint] = ss.vaf_sit_to_stand;
  section["vaf_stand_to_sit"][joint] = ss.vaf_stand_to_sit;
  section["rmse_Nm_kg"][joint] = ss.rmse_Nm_kg;
  section["iterations"][joint] = ss.iterations;
}

}  // namespace

json report_json(const fit::FitReport& r) {
  json j;
  j["stance"] = json::array();
  for (const auto& row : r.stance) j["stance"].push_back(stance_row_json(row));
  j["vaf"] = {{"knee", r.stance_vaf[0]}, {"ankle", r.stance_vaf[1]}};
  j["reference_vaf"] = {{"knee", r.stance_reference_vaf[0]}, {"ankle", r.stance_reference_vaf[1]}};
  for (Joint joint : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(joint));
    const std::string name(to_string(joint));
    j["kinematic"][name] = swing_json(r.swing[i]);
    add_sit_stand_json(j["sit_stand"], name, r.sit_stand[i]);
    j["continuity"][name] = continuity_json(r.stance_nodes[i]);
  }
  j["sit_stand"]["thigh_seated_deg"] = rad_to_deg(r.sit_stand_phase.thigh_seated_rad);
  j["sit_stand"]["thigh_standing_deg"] = rad_to_deg(r.sit_stand_phase.thigh_standing_rad);
  // An activity the data lacked: its section says so instead of zero gauges.
  if (!r.activities.sit_stand) j["sit_stand"] = {{"available", false}};
  if (!r.activities.walking) j["kinematic"] = {{"available", false}};
  j["activities"] = {{"walking", r.activities.walking}, {"sit_stand", r.activities.sit_stand}};
  j["notes"] = notes_json(r.unavailable);
  j["fit_ms"] = r.fit_ms;
  return j;
}

namespace {

json stiffness_by_fraction(const std::array<double, 4>& values) {
  json out = json::object();
  for (std::size_t i = 0; i < tuning::kStiffnessReportFractions.size(); ++i)
    out[std::to_string(static_cast<int>(std::lround(100 * tuning::kStiffnessReportFractions[i])))] =
        values[i];
  return out;
}

json walking_realized_json(const tuning::WalkingRealized& w) {
  return {{"speed_mps", w.task.speed_mps},
          {"incline_deg", w.task.incline_deg},
          {"push_off_peak_baseline_Nm_kg", w.push_off_baseline_Nm_kg},
          {"push_off_peak_Nm_kg", w.push_off_Nm_kg},
          {"push_off_pct", w.push_off_change_pct},
          {"swing_peak_flexion_baseline_deg", w.swing_peak_baseline_deg},
          {"swing_peak_flexion_deg", w.swing_peak_deg},
          {"swing_peak_flexion_change_deg", w.swing_change_deg},
          {"knee_stiffness_baseline_Nm_per_rad_kg_at_stance_pct",
           stiffness_by_fraction(w.stiffness_baseline)},
          {"knee_stiffness_Nm_per_rad_kg_at_stance_pct", stiffness_by_fraction(w.stiffness)},
          {"knee_stiffness_pct_at_stance_pct", stiffness_by_fraction(w.stiffness_change_pct)}};
}

json sit_stand_realized_json(const std::optional<tuning::SitStandRealized>& s) {
  if (!s) return nullptr;
  return {{"peak_knee_torque_baseline_Nm_kg", s->peak_baseline_Nm_kg},
          {"peak_knee_torque_Nm_kg", s->peak_Nm_kg},
          {"peak_knee_torque_pct", s->change_pct},
          {"knee_stiffness_change_pct", s->stiffness_change_pct},
          {"knee_damping_change_pct", s->damping_change_pct},
          {"knee_equilibrium_change_deg", s->equilibrium_change_deg},
          {"knee_equilibrium_change_pct", s->equilibrium_change_pct},
          {"knee_torque_change_pct", s->torque_change_pct}};
}

}  // namespace

json realized_json(const tuning::RealizedChanges& r, double push_off_applied_pct) {
  json walking = json::array();
  for (const auto& w : r.walking) walking.push_back(walking_realized_json(w));
  json out = {{"walking", walking},
              {"sit_to_stand", sit_stand_realized_json(r.sit_stand[0])},
              {"stand_to_sit", sit_stand_realized_json(r.sit_stand[1])},
              {"push_off_applied_pct", push_off_applied_pct},
              {"knee_deviation_response",
               {{"deviation_deg", tuning::kDeviationResponseDeg},
                {"phase_pct", r.deviation_phase_pct},
                {"baseline_Nm_kg", r.deviation_baseline_Nm_kg},
                {"tuned_Nm_kg", r.deviation_Nm_kg}}}};
  const tuning::WalkingRealized* level = r.level();
  out["level"] = level == nullptr ? json(nullptr) : walking_realized_json(*level);
  return out;
}

}  // namespace legtune::io
