#include "legtune/sim/simulation.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "leg_library.hpp"
#include "legtune/core/error.hpp"

namespace legtune::sim {

Bench parse_bench(std::string_view text) {
  if (text == "swing") return Bench::kSwing;
  if (text == "stance") return Bench::kStance;
  if (text == "both") return Bench::kBoth;
  throw_unexpected("simulate", "--bench", "swing, stance or both", quoted_text(text));
}

namespace {

void add_flags(const std::string& prefix, const Flags& flags, std::vector<std::string>& out) {
  for (const std::string& f : flags.list) out.push_back(prefix + f);
}

}  // namespace

SimulationReport simulate(const VirtualLeg& leg, const std::vector<TaskStride>& strides,
                          Bench bench, std::vector<LabelledTrace>* traces) {
  const auto start = std::chrono::steady_clock::now();
  SimulationReport report;
  LoadedLegLibrary library(leg.package());  // read and validated once for every run
  for (const TaskStride& st : strides) {
    TaskSimulation t;
    t.task = st.task;
    if (bench != Bench::kStance) {
      std::vector<TraceRow>* rows = nullptr;
      if (traces) rows = &traces->emplace_back(LabelledTrace{st.task, "swing", {}}).rows;
      t.swing = leg.swing(st, library, rows);
      add_flags("swing.", t.swing->flags, t.flags);
    }
    if (bench != Bench::kSwing) {
      std::vector<TraceRow>* rows = nullptr;
      if (traces) rows = &traces->emplace_back(LabelledTrace{st.task, "stance", {}}).rows;
      t.stance = leg.stance(st, library, rows);
      add_flags("stance.", t.stance->flags, t.flags);
    }
    report.tasks.push_back(std::move(t));
  }
  report.sim_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return report;
}

SwingGainSuggestion suggest_swing_gains(double inertia_kgm2, double joint_damping_Nms_per_rad,
                                        double stiffness_Nm_per_rad, double damping_ratio) {
  if (!(inertia_kgm2 > 0.0))
    throw_out_of_bounds("swing gains", "inertia_kgm2", inertia_kgm2, 1e-9, 1e9);
  if (!(stiffness_Nm_per_rad > 0.0))
    throw_out_of_bounds("swing gains", "stiffness_Nm_per_rad", stiffness_Nm_per_rad, 1e-9, 1e9);
  SwingGainSuggestion g;
  g.inertia_kgm2 = inertia_kgm2;
  g.stiffness_Nm_per_rad = stiffness_Nm_per_rad;
  g.damping_ratio = damping_ratio;
  g.natural_frequency_rad_s = std::sqrt(stiffness_Nm_per_rad / inertia_kgm2);
  g.damping_Nms_per_rad =
      std::max(0.0, 2.0 * damping_ratio * std::sqrt(stiffness_Nm_per_rad * inertia_kgm2) -
                        joint_damping_Nms_per_rad);
  return g;
}

double knee_swing_damping_ratio(const DeviceFigures& device, const control::DeviceSettings& gains) {
  const double inertia = device.knee_link_inertia_kgm2 + device.drive[0].armature_kgm2();
  const control::JointLimits& k = gains.joints[0];
  return (k.swing_damping_Nms_per_rad + device.drive[0].damping_Nms_per_rad()) /
         (2.0 * std::sqrt(k.swing_stiffness_Nm_per_rad * inertia));
}

namespace {

nlohmann::json swing_json(const SwingResult& s) {
  return {{"knee_peak_flexion_deg", s.knee_peak_flexion_deg},
          {"knee_peak_flexion_reference_deg", s.knee_peak_flexion_reference_deg},
          {"knee_peak_timing_pct", s.knee_peak_timing_pct},
          {"knee_peak_reference_timing_pct", s.knee_peak_reference_timing_pct},
          {"knee_rmse_deg", s.knee_rmse_deg},
          {"ankle_rmse_deg", s.ankle_rmse_deg},
          {"knee_at_heel_strike_deg", s.knee_at_heel_strike_deg},
          {"knee_reference_at_heel_strike_deg", s.knee_reference_at_heel_strike_deg},
          {"min_toe_clearance_m", s.min_toe_clearance_m},
          {"scuffs", s.scuffs},
          {"knee_extension_impact_speed_rad_s", s.knee_extension_impact_speed_rad_s},
          {"peak_knee_torque_Nm", s.peak_knee_torque_Nm},
          {"peak_ankle_torque_Nm", s.peak_ankle_torque_Nm},
          {"peak_knee_speed_rad_s", s.peak_knee_speed_rad_s},
          {"peak_ankle_speed_rad_s", s.peak_ankle_speed_rad_s}};
}

nlohmann::json stance_json(const StanceResult& s) {
  return {{"knee_loading_flexion_deg", s.knee_loading_flexion_deg},
          {"knee_loading_flexion_reference_deg", s.knee_loading_flexion_reference_deg},
          {"knee_loading_flexion_plus20_deg", s.knee_loading_flexion_plus20_deg},
          {"knee_loading_yield_deg", s.knee_loading_yield_deg},
          {"knee_loading_yield_reference_deg", s.knee_loading_yield_reference_deg},
          {"knee_loading_yield_plus20_deg", s.knee_loading_yield_plus20_deg},
          {"knee_at_toe_off_deg", s.knee_at_toe_off_deg},
          {"knee_at_toe_off_reference_deg", s.knee_at_toe_off_reference_deg},
          {"ankle_late_stance_min_deg", s.ankle_late_stance_min_deg},
          {"ankle_late_stance_min_reference_deg", s.ankle_late_stance_min_reference_deg},
          {"peak_knee_torque_Nm", s.peak_knee_torque_Nm},
          {"peak_ankle_torque_Nm", s.peak_ankle_torque_Nm}};
}

nlohmann::json drive_json(const JointDrive& d) {
  return {{"transmission_ratio", d.transmission_ratio},
          {"rotor_inertia_kgm2", d.rotor_inertia_kgm2},
          {"motor_damping_Nms_per_rad", d.motor_damping_Nms_per_rad},
          {"reflected_armature_kgm2", d.armature_kgm2()},
          {"reflected_damping_Nms_per_rad", d.damping_Nms_per_rad()},
          {"peak_torque_Nm", d.peak_torque_Nm},
          {"peak_speed_rad_s", d.peak_speed_rad_s}};
}

/// The damping ratio the swing suggestion aims at (docs/simulation.md: chosen with the simulator).
constexpr double kSuggestedSwingDampingRatio = 1.4;

nlohmann::json device_json(const VirtualLeg& leg) {
  const DeviceFigures& f = leg.plant().figures();
  const control::JointLimits& knee = leg.package_model().device.joints[0];
  const double inertia = f.knee_link_inertia_kgm2 + f.drive[0].armature_kgm2();
  const SwingGainSuggestion g =
      suggest_swing_gains(inertia, f.drive[0].damping_Nms_per_rad(),
                          knee.swing_stiffness_Nm_per_rad, kSuggestedSwingDampingRatio);
  return {
      {"name", f.name},
      {"knee", drive_json(f.drive[0])},
      {"ankle", drive_json(f.drive[1])},
      {"thigh_length_m", f.thigh_length_m},
      {"knee_to_ankle_m", f.knee_to_ankle_m},
      {"shank_foot_mass_kg", f.shank_foot_mass_kg},
      {"knee_link_inertia_kgm2", f.knee_link_inertia_kgm2},
      {"knee_swing_inertia_kgm2", inertia},
      {"hip_height_excursion_m", f.hip_height_excursion_m},
      {"package_knee_swing_stiffness_Nm_per_rad", knee.swing_stiffness_Nm_per_rad},
      {"package_knee_swing_damping_Nms_per_rad", knee.swing_damping_Nms_per_rad},
      {"package_knee_swing_damping_ratio", knee_swing_damping_ratio(f, leg.package_model().device)},
      {"suggested_knee_swing_damping_Nms_per_rad", g.damping_Nms_per_rad},
      {"suggested_knee_swing_damping_ratio", g.damping_ratio},
      {"user_mass_kg", leg.package_model().user_mass_kg}};
}

}  // namespace

nlohmann::json to_json(const SimulationReport& report, const VirtualLeg& leg) {
  nlohmann::json tasks = nlohmann::json::array();
  for (const TaskSimulation& t : report.tasks) {
    nlohmann::json j = {
        {"speed_mps", t.task.speed_mps}, {"incline_deg", t.task.incline_deg}, {"flags", t.flags}};
    if (t.swing) j["swing"] = swing_json(*t.swing);
    if (t.stance) j["stance"] = stance_json(*t.stance);
    tasks.push_back(std::move(j));
  }
  return {{"tasks", std::move(tasks)}, {"device", device_json(leg)}, {"sim_ms", report.sim_ms}};
}

std::string trace_csv(const std::vector<LabelledTrace>& traces) {
  std::string out =
      "time_s,thigh_angle_deg,knee_angle_deg,ankle_angle_deg,knee_torque_Nm,ankle_torque_Nm,"
      "toe_height_m,heel_height_m,phase,mode,speed_mps,incline_deg,bench,true_phase,"
      "knee_reference_deg,ankle_reference_deg,load_N,knee_stiffness_Nm_per_rad,"
      "knee_damping_Nms_per_rad\n";
  char line[512];
  for (const LabelledTrace& t : traces) {
    for (const TraceRow& r : t.rows) {
      std::snprintf(line, sizeof line,
                    "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.4f,%d,%.2f,%.1f,%s,%.4f,%.4f,%.4f,"
                    "%.2f,%.3f,%.3f\n",
                    r.time_s, r.thigh_angle_deg, r.knee_angle_deg, r.ankle_angle_deg,
                    r.knee_torque_Nm, r.ankle_torque_Nm, r.toe_height_m, r.heel_height_m, r.phase,
                    r.mode, t.task.speed_mps, t.task.incline_deg, t.bench.c_str(), r.true_phase,
                    r.knee_reference_deg, r.ankle_reference_deg, r.load_N,
                    r.knee_stiffness_Nm_per_rad, r.knee_damping_Nms_per_rad);
      out += line;
    }
  }
  return out;
}

std::vector<std::string> clinical_comparison(const SimulationReport& baseline,
                                             const SimulationReport& tuned) {
  std::vector<std::string> out;
  for (const TaskSimulation& b : baseline.tasks) {
    for (const TaskSimulation& t : tuned.tasks) {
      if (t.task != b.task) continue;
      std::string s = describe(b.task) + ":";
      char part[200];
      if (b.swing && t.swing) {
        std::snprintf(part, sizeof part,
                      " peak swing flexion %.0f° → %.0f°, toe clearance %.0f → %.0f mm",
                      b.swing->knee_peak_flexion_deg, t.swing->knee_peak_flexion_deg,
                      1e3 * b.swing->min_toe_clearance_m, 1e3 * t.swing->min_toe_clearance_m);
        s += part;
      }
      if (b.stance && t.stance) {
        std::snprintf(part, sizeof part,
                      "%s knee yields %.0f° → %.0f° at loading (%.0f° → %.0f° at +20 %% load)",
                      b.swing && t.swing ? ";" : "", b.stance->knee_loading_yield_deg,
                      t.stance->knee_loading_yield_deg, b.stance->knee_loading_yield_plus20_deg,
                      t.stance->knee_loading_yield_plus20_deg);
        s += part;
      }
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace legtune::sim
