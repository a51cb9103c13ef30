#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/data/landmarks.hpp"
#include "legtune/data/summary.hpp"
#include "legtune/data/synthetic.hpp"

namespace legtune::cli {

using data::Dataset;
using data::dataset_summary_json;
using data::dataset_summary_text;
using data::generate_synthetic_population;
using data::kSyntheticLabel;
using data::sit_stand_landmarks;
using data::walking_landmarks;

void register_demo_command(CLI::App& app) {
  struct Options {
    std::string out = "legtune-demo";
  };
  auto opts = std::make_shared<Options>();
  auto* demo = app.add_subcommand(
      "demo", "generate the embedded synthetic population, print a summary, write a report");
  demo->add_option("--out", opts->out, "folder for report.json")->capture_default_str();
  demo->callback([opts] {
    const Dataset data = generate_synthetic_population();
    std::cout << dataset_summary_text(data);
    nlohmann::json report;
    report["label"] = kSyntheticLabel;
    report["dataset"] = dataset_summary_json(data);
    for (const Task& task : data.walking_tasks()) {
      auto row = to_json(walking_landmarks(data, task));
      row["speed_mps"] = task.speed_mps;
      row["incline_deg"] = task.incline_deg;
      report["walking_landmarks"].push_back(row);
    }
    for (Activity a : {Activity::kSitToStand, Activity::kStandToSit}) {
      report["sit_stand_landmarks"][std::string(to_string(a))] = to_json(sit_stand_landmarks(data, a));
    }
    const auto level = walking_landmarks(data, walking_task(1.0, 0.0));
    std::cout << fmt::format(
        "level walking at 1.0 m/s (population mean): knee loading flexion {:.1f} deg, peak swing "
        "flexion {:.1f} deg at {:.0f} %, ankle peak plantarflexor moment {:.2f} N*m/kg at {:.0f} "
        "%, toe-off {:.1f} %\n",
        level.knee_loading_flexion_deg, level.knee_peak_swing_flexion_deg,
        100 * level.knee_peak_swing_phase, level.ankle_peak_plantarflexor_moment_Nm_kg,
        100 * level.ankle_peak_plantarflexor_phase, 100 * level.toe_off_phase);
    std::filesystem::create_directories(opts->out);
    const auto path = std::filesystem::path(opts->out) / "report.json";
    write_file_atomically(path, report.dump(2) + "\n");
    std::cout << "wrote " << path.string() << "\n";
  });
}

}  // namespace legtune::cli
