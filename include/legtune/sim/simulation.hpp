#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "legtune/sim/virtual_leg.hpp"

// The virtual leg over a set of tasks: both benches per task, the report (`legtune simulate
// --json`, the tuning screen's "Virtual leg" panel), the trace CSV, baseline-against-tuned in
// clinical words, and the swing-gain suggestion for a device.

namespace legtune::sim {

enum class Bench { kSwing, kStance, kBoth };
/// "swing", "stance", "both"; throws legtune::Error naming the value otherwise.
Bench parse_bench(std::string_view text);

struct TaskSimulation {
  Task task;
  std::optional<SwingResult> swing;
  std::optional<StanceResult> stance;
  std::vector<std::string> flags;  ///< both benches' flags, prefixed "swing." / "stance."
};

/// A run's trace rows, labelled with the task and bench they belong to.
struct LabelledTrace {
  Task task;
  std::string bench;
  std::vector<TraceRow> rows;
};

struct SimulationReport {
  std::vector<TaskSimulation> tasks;
  double sim_ms = 0.0;  ///< wall time of the simulation
};

SimulationReport simulate(const VirtualLeg& leg, const std::vector<TaskStride>& strides,
                          Bench bench, std::vector<LabelledTrace>* traces = nullptr);

/// Swing gains for a joint: the stiffness kept, the damping for a damping ratio ζ on the joint's
/// inertia about its axis (link + reflected armature), less the joint's own (motor) damping:
/// B = 2ζ·√(K·I) − b_joint (never below 0).
struct SwingGainSuggestion {
  double inertia_kgm2 = 0.0, stiffness_Nm_per_rad = 0.0, damping_ratio = 0.0;
  double damping_Nms_per_rad = 0.0;
  double natural_frequency_rad_s = 0.0;
};
SwingGainSuggestion suggest_swing_gains(double inertia_kgm2, double joint_damping_Nms_per_rad,
                                        double stiffness_Nm_per_rad, double damping_ratio);
/// The damping ratio the knee's swing gains of `model` give on `device`.
double knee_swing_damping_ratio(const DeviceFigures& device, const control::DeviceSettings& gains);

/// The report as the pinned JSON: {"tasks": [...], "device": {...}, "sim_ms"} (units in keys).
nlohmann::json to_json(const SimulationReport& report, const VirtualLeg& leg);
/// One line per control tick: time_s, thigh_angle_deg, knee_angle_deg, ankle_angle_deg,
/// knee_torque_Nm, ankle_torque_Nm, toe_height_m, heel_height_m, phase, mode, then speed_mps,
/// incline_deg, bench, true_phase, knee_reference_deg, ankle_reference_deg, load_N,
/// knee_stiffness_Nm_per_rad, knee_damping_Nms_per_rad.
std::string trace_csv(const std::vector<LabelledTrace>& traces);

/// Baseline against tuned in clinical words, one sentence per task present in both, e.g.
/// "walk 1.0 m/s +0 deg: peak swing flexion 58° → 66°, toe clearance 14 → 22 mm; knee yields
/// 9° → 6° at loading".
std::vector<std::string> clinical_comparison(const SimulationReport& baseline,
                                             const SimulationReport& tuned);

}  // namespace legtune::sim
