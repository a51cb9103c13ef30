#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/data/load.hpp"
#include "legtune/sim/simulation.hpp"

namespace legtune::cli {

namespace {

struct SimulateOptions {
  std::string package, data = "synthetic", task, thigh, bench = "both", trace_out, device_model;
  bool json = false;
};

std::vector<sim::TaskStride> strides_for(const SimulateOptions& o, const data::Dataset& data) {
  std::vector<Task> tasks;
  if (!o.task.empty()) {
    tasks.push_back(parse_task_option("--task", o.task));
  } else if (!o.thigh.empty()) {
    tasks.push_back(walking_task(kBaselineSpeedMps, kBaselineInclineDeg));
  } else {
    tasks = data.walking_tasks();
  }
  std::vector<sim::TaskStride> strides;
  for (const Task& t : tasks) {
    sim::TaskStride st = sim::mean_task_stride(data, t);
    if (!o.thigh.empty()) sim::apply_thigh_file(st, o.thigh);
    strides.push_back(std::move(st));
  }
  return strides;
}

void print_report(const sim::SimulationReport& r) {
  for (const sim::TaskSimulation& t : r.tasks) {
    std::printf("%s\n", describe(t.task).c_str());
    if (t.swing) {
      const sim::SwingResult& s = *t.swing;
      std::printf(
          "  swing:  peak knee flexion %.1f° (reference %.1f°) at %.0f %% (reference %.0f %%), "
          "knee RMSE %.1f°, ankle RMSE %.1f°, toe clearance %.0f mm, %d scuff(s), knee at heel "
          "strike %.1f°, extension impact %.2f rad/s, peak knee torque %.0f N·m\n",
          s.knee_peak_flexion_deg, s.knee_peak_flexion_reference_deg, s.knee_peak_timing_pct,
          s.knee_peak_reference_timing_pct, s.knee_rmse_deg, s.ankle_rmse_deg,
          1e3 * s.min_toe_clearance_m, s.scuffs, s.knee_at_heel_strike_deg,
          s.knee_extension_impact_speed_rad_s, s.peak_knee_torque_Nm);
    }
    if (t.stance) {
      const sim::StanceResult& s = *t.stance;
      std::printf(
          "  stance: loading-response knee flexion %.1f° (data %.1f°), yield %.1f° (data %.1f°), "
          "at +20 %% load %.1f°; knee at toe-off %.1f° (data %.1f°), peak torques knee %.0f, "
          "ankle %.0f N·m\n",
          s.knee_loading_flexion_deg, s.knee_loading_flexion_reference_deg,
          s.knee_loading_yield_deg, s.knee_loading_yield_reference_deg,
          s.knee_loading_yield_plus20_deg, s.knee_at_toe_off_deg, s.knee_at_toe_off_reference_deg,
          s.peak_knee_torque_Nm, s.peak_ankle_torque_Nm);
    }
    for (const std::string& f : t.flags) std::printf("  flag: %s\n", f.c_str());
  }
  std::printf("simulated in %.1f ms\n", r.sim_ms);
}

void run_simulate(const SimulateOptions& o) {
  const sim::Bench bench = sim::parse_bench(o.bench);
  const data::Dataset data = data::load_dataset(o.data);
  const std::vector<sim::TaskStride> strides = strides_for(o, data);
  sim::LegPlant plant = o.device_model.empty() ? sim::LegPlant::open_source_leg()
                                               : sim::LegPlant::from_file(o.device_model);
  const sim::VirtualLeg leg(std::move(plant), o.package);
  std::vector<sim::LabelledTrace> traces;
  const sim::SimulationReport report =
      sim::simulate(leg, strides, bench, o.trace_out.empty() ? nullptr : &traces);
  if (!o.trace_out.empty()) write_file_atomically(o.trace_out, sim::trace_csv(traces));
  if (o.json) {
    nlohmann::json j = sim::to_json(report, leg);
    j["package"] = o.package;
    j["data"] = data.source();
    std::cout << j.dump(2) << "\n";
  } else {
    print_report(report);
  }
}

}  // namespace

void register_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand(
      "simulate", "run the exported package on the virtual leg (MuJoCo model of the device)");
  cmd->add_option("--package", o->package, "controller package directory")->required();
  add_data_option(cmd, o->data);
  cmd->add_option("--task", o->task, "only this task: SPEED_MPS,INCLINE_DEG (e.g. 1.0,0)");
  cmd->add_option("--thigh", o->thigh,
                  "thigh trajectory CSV: time_s,thigh_angle_deg[,hip_height_m][,heel_strike]");
  cmd->add_option("--bench", o->bench, "swing, stance or both (default both)");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->add_option("--trace-out", o->trace_out, "write every control tick of every run as CSV");
  cmd->add_option("--device-model", o->device_model,
                  "MJCF device file (default: the built-in Open-Source Leg, "
                  "devices/open_source_leg.xml)");
  cmd->callback([o] { run_simulate(*o); });
}

}  // namespace legtune::cli
