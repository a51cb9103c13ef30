#include "legtune/assess/comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/plot/svg_chart.hpp"

namespace legtune::assess {

using data::Curve;

namespace {

constexpr int kN = static_cast<int>(kPhasePoints);
constexpr std::size_t kKnee = 0, kAnkle = 1;

double change_pct(double a, double b) {
  return std::abs(a) > 1e-12 ? 100.0 * (b - a) / std::abs(a) : std::nan("");
}

/// Largest value of −x over phases in [from, to) (NaN samples ignored).
double peak_negative(const Curve& x, double from, double to) {
  double best = 0.0;
  for (int k = 0; k < kN; ++k) {
    const double s = phase_at(static_cast<std::size_t>(k));
    if (s >= from && s < to && std::isfinite(x[k])) best = std::max(best, -x[k]);
  }
  return best;
}

double peak_in_swing(const Curve& x, double toe_off) {
  double best = -1e9;
  for (int k = 0; k < kN; ++k) {
    if (phase_at(static_cast<std::size_t>(k)) >= toe_off) best = std::max(best, x[k]);
  }
  return best;
}

WalkingComparison compare_walking(const OpenLoopTask& a, const OpenLoopTask& b) {
  WalkingComparison w;
  w.speed_mps = a.task.speed_mps;
  w.incline_deg = a.task.incline_deg;
  w.ankle_peak_torque_a = peak_negative(a.joints[kAnkle].torque, 0.0, a.toe_off_phase);
  w.ankle_peak_torque_b = peak_negative(b.joints[kAnkle].torque, 0.0, b.toe_off_phase);
  w.knee_heel_strike_stiffness_a = a.joints[kKnee].stiffness[0];
  w.knee_heel_strike_stiffness_b = b.joints[kKnee].stiffness[0];
  w.swing_knee_flexion_peak_a = peak_in_swing(a.joints[kKnee].swing_reference, a.toe_off_phase);
  w.swing_knee_flexion_peak_b = peak_in_swing(b.joints[kKnee].swing_reference, b.toe_off_phase);
  return w;
}

nlohmann::json curve_json(const Curve& c, double scale) {
  nlohmann::json out = nlohmann::json::array();
  for (int k = 0; k < kN; ++k) {
    if (std::isfinite(c[k])) {
      out.push_back(c[k] * scale);
    } else {
      out.push_back(nullptr);
    }
  }
  return out;
}

std::vector<double> percent_axis() {
  std::vector<double> x(kN);
  for (int k = 0; k < kN; ++k) x[static_cast<std::size_t>(k)] = 100.0 * phase_at(static_cast<std::size_t>(k));
  return x;
}

std::vector<double> values(const Curve& c, double scale) {
  std::vector<double> y(kN);
  for (int k = 0; k < kN; ++k) y[static_cast<std::size_t>(k)] = c[k] * scale;
  return y;
}

std::string incline_label(double g) { return fmt::format("{:+g}°", g); }

/// Walking tasks at the reference speed closest to 1.0 m/s, one per incline.
std::vector<std::size_t> tasks_at_baseline_speed(const OpenLoopRun& r) {
  double best = 1e9;
  for (const auto& t : r.tasks) {
    if (t.task.activity == Activity::kWalk) {
      best = std::min(best, std::abs(t.task.speed_mps - kBaselineSpeedMps));
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < r.tasks.size(); ++i) {
    const auto& t = r.tasks[i].task;
    if (t.activity == Activity::kWalk && std::abs(std::abs(t.speed_mps - kBaselineSpeedMps) - best) < 1e-9) {
      out.push_back(i);
    }
  }
  return out;
}

using Member = Curve OpenLoopJoint::*;

/// One panel: a quantity of one joint over the tasks `idx`, A solid, B dashed, colour by incline.
plot::LineChart panel(const OpenLoopRun& a, const OpenLoopRun& b, const std::vector<std::size_t>& idx,
                      std::size_t joint, Member member, double scale, std::string title,
                      std::string y_label) {
  plot::LineChart c;
  c.title = std::move(title);
  c.x_label = "gait phase (% of stride)";
  c.y_label = std::move(y_label);
  c.zero_line = true;
  for (std::size_t n = 0; n < idx.size(); ++n) {
    const auto& ta = a.tasks[idx[n]];
    const auto& tb = b.tasks[idx[n]];
    const std::string color = plot::palette()[n % plot::palette().size()];
    const std::string inc = incline_label(ta.task.incline_deg);
    c.series.push_back({"A " + inc, percent_axis(), values(ta.joints[joint].*member, scale), color, false});
    c.series.push_back({"B " + inc, percent_axis(), values(tb.joints[joint].*member, scale), color, true});
  }
  return c;
}

void write_figure(const std::filesystem::path& path, const std::string& svg,
                  std::vector<std::filesystem::path>& written) {
  write_file_atomically(path, svg);
  written.push_back(path);
}

}  // namespace

double WalkingComparison::ankle_peak_torque_change_pct() const {
  return change_pct(ankle_peak_torque_a, ankle_peak_torque_b);
}
double WalkingComparison::knee_heel_strike_stiffness_change_pct() const {
  return change_pct(knee_heel_strike_stiffness_a, knee_heel_strike_stiffness_b);
}
double WalkingComparison::swing_knee_flexion_peak_change_deg() const {
  return rad_to_deg(swing_knee_flexion_peak_b - swing_knee_flexion_peak_a);
}
double SitStandComparison::sit_to_stand_change_pct() const {
  return change_pct(sit_to_stand_peak_a, sit_to_stand_peak_b);
}
double SitStandComparison::stand_to_sit_change_pct() const {
  return change_pct(stand_to_sit_peak_a, stand_to_sit_peak_b);
}

Assessment compare(const OpenLoopRun& a, const OpenLoopRun& b) {
  if (a.tasks.size() != b.tasks.size()) {
    throw_unexpected("assess", "replayed tasks", std::to_string(a.tasks.size()),
                     std::to_string(b.tasks.size()));
  }
  Assessment out;
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    const OpenLoopTask& ta = a.tasks[i];
    const OpenLoopTask& tb = b.tasks[i];
    if (ta.task != tb.task) throw Error("assess: replays of different references");
    if (ta.task.activity == Activity::kWalk) {
      out.walking.push_back(compare_walking(ta, tb));
    } else {
      const double pa = peak_negative(ta.joints[kKnee].torque, 0.0, 1.0);
      const double pb = peak_negative(tb.joints[kKnee].torque, 0.0, 1.0);
      if (ta.task.activity == Activity::kSitToStand) {
        out.sit_stand.sit_to_stand_peak_a = pa;
        out.sit_stand.sit_to_stand_peak_b = pb;
      } else {
        out.sit_stand.stand_to_sit_peak_a = pa;
        out.sit_stand.stand_to_sit_peak_b = pb;
      }
    }
  }
  return out;
}

nlohmann::json to_json(const Assessment& s, const OpenLoopRun& a, const OpenLoopRun& b) {
  nlohmann::json j;
  j["units"] = {{"torque", "N*m/kg"}, {"stiffness", "N*m/(rad*kg)"}, {"angle", "deg"},
                {"phase", "fraction of stride (walking) or of the motion (sit-stand)"}};
  for (const auto& w : s.walking) {
    j["walking"].push_back(
        {{"speed_mps", w.speed_mps},
         {"incline_deg", w.incline_deg},
         {"ankle_peak_torque_a_Nm_kg", w.ankle_peak_torque_a},
         {"ankle_peak_torque_b_Nm_kg", w.ankle_peak_torque_b},
         {"ankle_peak_torque_change_pct", w.ankle_peak_torque_change_pct()},
         {"knee_heel_strike_stiffness_a_Nm_per_rad_kg", w.knee_heel_strike_stiffness_a},
         {"knee_heel_strike_stiffness_b_Nm_per_rad_kg", w.knee_heel_strike_stiffness_b},
         {"knee_heel_strike_stiffness_change_pct", w.knee_heel_strike_stiffness_change_pct()},
         {"swing_knee_flexion_peak_a_deg", rad_to_deg(w.swing_knee_flexion_peak_a)},
         {"swing_knee_flexion_peak_b_deg", rad_to_deg(w.swing_knee_flexion_peak_b)},
         {"swing_knee_flexion_peak_change_deg", w.swing_knee_flexion_peak_change_deg()}});
  }
  j["sit_stand"] = {
      {"sit_to_stand_peak_knee_torque_a_Nm_kg", s.sit_stand.sit_to_stand_peak_a},
      {"sit_to_stand_peak_knee_torque_b_Nm_kg", s.sit_stand.sit_to_stand_peak_b},
      {"sit_to_stand_peak_knee_torque_change_pct", s.sit_stand.sit_to_stand_change_pct()},
      {"stand_to_sit_peak_knee_torque_a_Nm_kg", s.sit_stand.stand_to_sit_peak_a},
      {"stand_to_sit_peak_knee_torque_b_Nm_kg", s.sit_stand.stand_to_sit_peak_b},
      {"stand_to_sit_peak_knee_torque_change_pct", s.sit_stand.stand_to_sit_change_pct()}};
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    nlohmann::json t;
    t["activity"] = to_string(a.tasks[i].task.activity);
    if (a.tasks[i].task.activity == Activity::kWalk) {
      t["speed_mps"] = a.tasks[i].task.speed_mps;
      t["incline_deg"] = a.tasks[i].task.incline_deg;
    }
    for (Joint jt : kProsthesisJoints) {
      const auto ji = static_cast<std::size_t>(prosthesis_index(jt));
      const Curve& ca = a.tasks[i].joints[ji].torque;
      const Curve& cb = b.tasks[i].joints[ji].torque;
      t[std::string(to_string(jt))] = {{"torque_a_Nm_kg", curve_json(ca, 1.0)},
                                       {"torque_b_Nm_kg", curve_json(cb, 1.0)},
                                       {"peak_abs_torque_a_Nm_kg", ca.cwiseAbs().maxCoeff()},
                                       {"peak_abs_torque_b_Nm_kg", cb.cwiseAbs().maxCoeff()}};
    }
    j["tasks"].push_back(t);
  }
  return j;
}

std::vector<std::filesystem::path> write_assessment_figures(const OpenLoopRun& a,
                                                            const OpenLoopRun& b,
                                                            const std::filesystem::path& dir,
                                                            const std::string& note) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  const auto idx = tasks_at_baseline_speed(a);
  const std::string suffix = note.empty() ? "" : " (" + note + ")";
  const double to_deg = rad_to_deg(1.0);
  std::vector<plot::LineChart> imp;
  for (std::size_t j : {kAnkle, kKnee}) {
    const std::string name = j == kAnkle ? "Ankle" : "Knee";
    imp.push_back(panel(a, b, idx, j, &OpenLoopJoint::stiffness, 1.0, name + " stiffness",
                        "K (N·m/(rad·kg))"));
    imp.push_back(panel(a, b, idx, j, &OpenLoopJoint::damping, 1.0, name + " damping",
                        "B (N·m·s/(rad·kg))"));
    imp.push_back(panel(a, b, idx, j, &OpenLoopJoint::equilibrium, to_deg, name + " equilibrium",
                        "θ_eq (deg)"));
  }
  write_figure(dir / "fig6_impedance.svg",
               plot::render_panels("Impedance over stance per incline, A solid, B dashed" + suffix,
                                   imp, 3),
               written);
  std::vector<plot::LineChart> torque = {
      panel(a, b, idx, kKnee, &OpenLoopJoint::torque, 1.0, "Knee torque", "torque (N·m/kg)"),
      panel(a, b, idx, kAnkle, &OpenLoopJoint::torque, 1.0, "Ankle torque", "torque (N·m/kg)")};
  write_figure(dir / "fig7_torque.svg",
               plot::render_panels("Commanded torque per incline, A solid, B dashed" + suffix,
                                   torque, 2, 620, 380),
               written);
  std::vector<plot::LineChart> angles = {
      panel(a, b, idx, kKnee, &OpenLoopJoint::swing_reference, to_deg, "Knee reference angle",
            "knee flexion (deg)"),
      panel(a, b, idx, kAnkle, &OpenLoopJoint::swing_reference, to_deg, "Ankle reference angle",
            "ankle dorsiflexion (deg)")};
  write_figure(dir / "fig8_reference_angles.svg",
               plot::render_panels("Kinematic model reference per incline, A solid, B dashed" + suffix,
                                   angles, 2, 620, 380),
               written);
  std::vector<plot::LineChart> sit;
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    const Activity act = a.tasks[i].task.activity;
    if (act == Activity::kWalk) continue;
    plot::LineChart c;
    c.title = act == Activity::kSitToStand ? "Sit-to-stand knee torque" : "Stand-to-sit knee torque";
    c.x_label = "time (% of motion)";
    c.y_label = "knee torque (N·m/kg)";
    c.zero_line = true;
    c.series.push_back({"A", percent_axis(), values(a.tasks[i].joints[kKnee].torque, 1.0),
                        plot::palette()[0], false});
    c.series.push_back({"B", percent_axis(), values(b.tasks[i].joints[kKnee].torque, 1.0),
                        plot::palette()[1], true});
    sit.push_back(c);
  }
  write_figure(dir / "fig9_sit_stand.svg",
               plot::render_panels("Sit-stand knee torque, A solid, B dashed" + suffix, sit, 2),
               written);
  return written;
}

}  // namespace legtune::assess
