#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "http/http_error.hpp"
#include "http/request_json.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/sim/simulation.hpp"
#include "routes/routes.hpp"

// The tuning screen's "Virtual leg" panel: the patient's last generated model and the baseline,
// each exported as a package for the patient's mass and run on the virtual leg (src/sim), with
// the result in clinical words. docs/api.md, docs/simulation.md.

namespace legtune::server {

using nlohmann::json;

namespace {

/// The three tasks the panel shows by default (slow downhill, level, fast uphill); all trained
/// tasks with {"all_tasks": true}.
std::vector<sim::TaskStride> panel_strides(const data::Dataset& data, bool all_tasks) {
  std::vector<sim::TaskStride> out;
  for (const Task& t : data.walking_tasks()) {
    const bool shown = (t.speed_mps == 0.8 && t.incline_deg == -10.0) ||
                       (t.speed_mps == 1.0 && t.incline_deg == 0.0) ||
                       (t.speed_mps == 1.2 && t.incline_deg == 10.0);
    if (all_tasks || shown) out.push_back(sim::mean_task_stride(data, t));
  }
  return out;
}

std::filesystem::path write_scratch_package(const std::filesystem::path& dir,
                                            const GaitModel& model, double mass_kg,
                                            const std::string& name) {
  const auto compiled =
      std::make_unique<control::ControllerModel>(control::compile_controller_model(
          model, mass_kg, package::open_source_leg_device_settings()));
  package::PackageInfo info;
  info.profile = name;
  package::write_controller_package(dir / name, *compiled, info, /*with_c_source=*/false);
  return dir / name;
}

/// The level-walking swing, realized against reference, baseline and tuned (plot-ready).
json swing_curves(const std::vector<sim::LabelledTrace>& base,
                  const std::vector<sim::LabelledTrace>& tuned) {
  json out = json::object();
  for (std::size_t i = 0; i < base.size() && i < tuned.size(); ++i) {
    if (base[i].bench != "swing" || base[i].task != walking_task(1.0, 0.0)) continue;
    json phase = json::array(), bk = json::array(), br = json::array(), tk = json::array(),
         tr = json::array();
    const std::size_t n = std::min(base[i].rows.size(), tuned[i].rows.size());
    for (std::size_t k = 0; k < n; ++k) {
      phase.push_back(std::round(1000.0 * base[i].rows[k].true_phase) / 10.0);
      bk.push_back(std::round(10.0 * base[i].rows[k].knee_angle_deg) / 10.0);
      br.push_back(std::round(10.0 * base[i].rows[k].knee_reference_deg) / 10.0);
      tk.push_back(std::round(10.0 * tuned[i].rows[k].knee_angle_deg) / 10.0);
      tr.push_back(std::round(10.0 * tuned[i].rows[k].knee_reference_deg) / 10.0);
    }
    out = {{"task", describe(base[i].task)}, {"phase_pct", phase},   {"baseline_knee_deg", bk},
           {"baseline_reference_deg", br},   {"tuned_knee_deg", tk}, {"tuned_reference_deg", tr}};
  }
  return out;
}

json virtual_leg(ApiContext& ctx, const httplib::Request& req) {
  const PatientRecord patient = require_patient(ctx, req);
  const json body = parse_body(req.body);
  require_known_keys(body, {"all_tasks"});
  return virtual_leg_json(ctx, patient, bool_field(body, "all_tasks").value_or(false));
}

}  // namespace

json virtual_leg_json(ApiContext& ctx, const PatientRecord& patient, bool all_tasks) {
  ctx.baseline.require_ready();
  GaitModel tuned_model;
  {
    auto tuning = ctx.sessions.get(patient.id);
    std::lock_guard lock(tuning->mutex);
    tuning->apply_recorded();  // the last generated model, not a preview
    tuned_model = tuning->session.model();
  }
  // Scratch packages, not exports: outside the export directory (which holds only what was sent
  // to the leg), under the system's temporary directory; the name comes from the patient's id.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("legtune-virtual-leg-" + std::to_string(::getpid())) /
                                    ("patient-" + std::to_string(patient.id));
  const auto base_pkg =
      write_scratch_package(dir, ctx.baseline.session().model(), patient.mass_kg, "baseline");
  const auto tuned_pkg = write_scratch_package(dir, tuned_model, patient.mass_kg, "tuned");
  const std::vector<sim::TaskStride> strides = panel_strides(ctx.baseline.data(), all_tasks);
  const sim::LegPlant plant = sim::LegPlant::open_source_leg();
  const sim::VirtualLeg base_leg(plant, base_pkg), tuned_leg(plant, tuned_pkg);
  std::vector<sim::LabelledTrace> base_trace, tuned_trace;
  const sim::SimulationReport b = sim::simulate(base_leg, strides, sim::Bench::kBoth, &base_trace);
  const sim::SimulationReport t =
      sim::simulate(tuned_leg, strides, sim::Bench::kBoth, &tuned_trace);
  return {{"baseline", sim::to_json(b, base_leg)},
          {"tuned", sim::to_json(t, tuned_leg)},
          {"summary", sim::clinical_comparison(b, t)},
          {"swing_curves", swing_curves(base_trace, tuned_trace)},
          {"user_mass_kg", patient.mass_kg},
          {"sim_ms", b.sim_ms + t.sim_ms}};
}

void register_virtual_leg_routes(httplib::Server& http, ApiContext& ctx) {
  post_json(http, R"(/api/patients/([^/]+)/virtual-leg)",
            [&ctx](const auto& req, auto&) { return virtual_leg(ctx, req); });
}

}  // namespace legtune::server
