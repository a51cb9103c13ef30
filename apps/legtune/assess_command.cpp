#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "legtune/assess/comparison.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/data/load.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/device_settings_file.hpp"

namespace legtune::cli {

using data::Dataset;
using data::kSyntheticLabel;
using data::load_dataset;
using data::LoadSettings;

namespace {

struct AssessOptions {
  std::string model_a, model_b;
  std::string data = "synthetic";
  std::string subject = "population";
  LoadSettings load;
  bool json = false;
  std::string out;
  double mass_kg = 75.0;
  std::string device;
};

std::optional<std::size_t> subject_of(const Dataset& data, const std::string& id) {
  if (id == "population") return std::nullopt;
  const auto s = data.subject_index(id);
  if (!s) throw Error("--subject: no subject '" + id + "' in " + data.source());
  return s;
}

void print_table(const assess::Assessment& s, bool synthetic) {
  if (synthetic) std::cout << "*** " << kSyntheticLabel << " ***\n";
  std::cout << "walking (B vs A)        push-off peak   knee K(heel strike)   swing flexion peak\n";
  for (const auto& w : s.walking) {
    std::cout << fmt::format("  {:.1f} m/s {:+5.0f} deg      {:+7.1f} %        {:+7.1f} %          {:+6.1f} deg\n",
                             w.speed_mps, w.incline_deg, w.ankle_peak_torque_change_pct(),
                             w.knee_heel_strike_stiffness_change_pct(),
                             w.swing_knee_flexion_peak_change_deg());
  }
  std::cout << fmt::format("sit-to-stand peak knee torque {:+.1f} %, stand-to-sit {:+.1f} %\n",
                           s.sit_stand.sit_to_stand_change_pct(),
                           s.sit_stand.stand_to_sit_change_pct());
}

void run_assess(const AssessOptions& o) {
  const io::ModelFile a = io::load_model_file(o.model_a);
  const io::ModelFile b = io::load_model_file(o.model_b);
  const Dataset data = load_dataset(o.data, o.load);
  // Only the activities both models hold are replayed; the others are named in the output.
  std::vector<assess::ReferenceTask> reference;
  std::vector<std::string> skipped;
  for (assess::ReferenceTask& ref : assess::reference_kinematics(data, subject_of(data, o.subject))) {
    const bool walk = ref.task.activity == Activity::kWalk;
    const auto held = [walk](const GaitModel& m) {
      return walk ? m.activities.walking : m.activities.sit_stand;
    };
    if (held(a.model) && held(b.model)) {
      reference.push_back(std::move(ref));
    } else {
      skipped.push_back(describe(ref.task) + " (model " + (held(a.model) ? "B" : "A") + " has no " +
                        (walk ? "walking" : "sit-stand") + " model)");
    }
  }
  for (const std::string& s : skipped) std::cerr << "legtune: note: not assessed: " << s << "\n";
  // The controller's own law at the package's mass and device settings (as `export` would).
  if (!(o.mass_kg >= control::kMinUserMassKg && o.mass_kg <= control::kMaxUserMassKg)) {
    throw_out_of_bounds("assess", "--mass", o.mass_kg, control::kMinUserMassKg,
                        control::kMaxUserMassKg);  // the package's bound
  }
  assess::AssessSettings settings;
  settings.user_mass_kg = o.mass_kg;
  const control::DeviceSettings& osl = package::open_source_leg_device_settings();
  settings.device = o.device.empty() ? osl : package::load_device_settings(o.device, osl);
  const assess::OpenLoopRun ra = assess::run_open_loop(a.model, reference, settings);
  const assess::OpenLoopRun rb = assess::run_open_loop(b.model, reference, settings);
  const assess::Assessment s = assess::compare(ra, rb);
  nlohmann::json j = assess::to_json(s, ra, rb);
  j["model_a"] = o.model_a;
  j["model_b"] = o.model_b;
  j["not_assessed"] = skipped;
  j["reference"] = {{"data", data.source()}, {"subject", o.subject}, {"synthetic", data.synthetic()}};
  if (data.synthetic()) j["label"] = kSyntheticLabel;
  if (!o.out.empty()) {
    const auto files =
        assess::write_assessment_figures(ra, rb, o.out, data.synthetic() ? "SYNTHETIC data" : "");
    write_file_atomically(std::filesystem::path(o.out) / "assessment.json", j.dump(2) + "\n");
    for (const auto& f : files) j["figures"].push_back(f.string());
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_table(s, data.synthetic());
  }
}

}  // namespace

void register_assess_command(CLI::App& app) {
  auto o = std::make_shared<AssessOptions>();
  auto* cmd = app.add_subcommand(
      "assess", "run reference kinematics through two models and compare what they command");
  cmd->add_option("--model-a", o->model_a, "model file A (e.g. the untuned baseline)")->required();
  cmd->add_option("--model-b", o->model_b, "model file B (e.g. the tuned model)")->required();
  add_data_option(cmd, o->data);
  add_load_options(cmd, o->load);
  cmd->add_option("--subject", o->subject, "reference: a subject id, or 'population' (default)");
  cmd->add_option("--mass", o->mass_kg,
                  "the user's mass in kg: the torques are the controller's at this mass and its "
                  "device limits, reported per kg (default 75, as export)");
  cmd->add_option("--device", o->device, "device settings JSON (as export --device)");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->add_option("--out", o->out, "folder for assessment.json and the SVG figures (Figs. 6-9)");
  cmd->callback([o] { run_assess(*o); });
}

}  // namespace legtune::cli
