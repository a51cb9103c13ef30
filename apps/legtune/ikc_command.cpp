#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "legtune/analysis/ikc_figures.hpp"
#include "legtune/analysis/ikc_report.hpp"
#include "legtune/core/error.hpp"
#include "legtune/data/load.hpp"

namespace legtune::cli {

using data::Dataset;
using data::load_dataset;
using data::LoadSettings;
using data::Subject;

namespace {

struct IkcOptions {
  std::string spec = "synthetic";
  std::string kind = "kinetic";
  double baseline_speed_mps = kBaselineSpeedMps;
  double baseline_incline_deg = kBaselineInclineDeg;
  bool json = false;
  std::string out_dir;
  std::string figure_subject;  ///< empty: the first subject
  LoadSettings load;
};

std::size_t figure_subject_index(const Dataset& data, const std::string& id) {
  if (id.empty()) return 0;
  if (const auto i = data.subject_index(id)) return *i;
  std::string known;
  for (const Subject& s : data.subjects()) known += (known.empty() ? "" : ", ") + s.id;
  throw_unexpected("ikc", "--subject", "one of " + known, id);
}

void run(const IkcOptions& o) {
  analysis::IkcSettings settings;
  const auto kind = analysis::parse_ikc_kind(o.kind);
  if (!kind) throw_unexpected("ikc", "--kind", "kinetic or kinematic", o.kind);
  settings.kind = *kind;
  settings.baseline_speed_mps = o.baseline_speed_mps;
  settings.baseline_incline_deg = o.baseline_incline_deg;
  const Dataset data = load_dataset(o.spec, o.load);
  const std::size_t figure_subject = figure_subject_index(data, o.figure_subject);
  const analysis::IkcMeans means(data, settings);
  const analysis::IkcReport report = analysis::analyse_ikc(data, means, settings);
  std::vector<std::filesystem::path> figures;
  if (!o.out_dir.empty()) figures = analysis::write_ikc_figures(report, means, o.out_dir, figure_subject);
  if (o.json) {
    nlohmann::json j = analysis::ikc_report_json(report);
    j["figures"] = nlohmann::json::array();
    for (const auto& f : figures) j["figures"].push_back(f.string());
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << analysis::ikc_report_text(report);
  for (const auto& f : figures) std::cout << "wrote " << f.string() << "\n";
}

}  // namespace

void register_ikc_command(CLI::App& app) {
  auto opts = std::make_shared<IkcOptions>();
  auto* cmd = app.add_subcommand(
      "ikc", "individuality (IKC) validation study of the paper's Appendix, with statistics");
  add_data_option(cmd, opts->spec);
  add_load_options(cmd, opts->load);
  cmd->add_option("--kind", opts->kind,
                  "kinetic (joint moments, N*m/kg) or kinematic (angles, deg)")
      ->check(CLI::IsMember({"kinetic", "kinematic"}));
  cmd->add_option("--baseline-speed", opts->baseline_speed_mps, "baseline task speed, m/s")
      ->capture_default_str();
  cmd->add_option("--baseline-incline", opts->baseline_incline_deg, "baseline task incline, deg")
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "print the report as JSON");
  cmd->add_option("--out", opts->out_dir, "also write SVG figures (Fig. 2 and Fig. 3) to DIR");
  cmd->add_option("--subject", opts->figure_subject,
                  "subject whose IKC trajectories --out draws (default: the first)");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace legtune::cli
