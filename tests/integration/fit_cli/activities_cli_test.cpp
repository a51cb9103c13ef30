// A user's walking-only recording (one subject, level walking, no sit-stand trials) through the
// command line: `fit` fits the walking model and says sit-stand is not available, `eval` refuses a
// sit-stand evaluation saying why and what to do, and the exported package says so too.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "legtune/data/csv_format.hpp"
#include "legtune/data/synthetic.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace legtune {

using data::Dataset;
using data::generate_synthetic_population;
using data::Trial;
using data::write_csv;

namespace {

namespace fs = std::filesystem;

/// The program's exit code and its stdout and stderr together.
test::CommandResult run(const std::string& args) { return test::run_cli(args, true); }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ActivitiesCli, WalkingOnlyRecordingFitsWalkingAndRefusesSitStandEverywhere) {
  test::TempDir dir;
  const Dataset all = generate_synthetic_population();
  std::vector<Trial> trials;
  for (const Trial& t : all.trials()) {
    if (t.subject == 0 && t.task == walking_task(1.0, 0.0)) trials.push_back(t);
  }
  const fs::path csv = dir / "ab01-level.csv";
  write_csv(Dataset({all.subjects()[0]}, std::move(trials), "ab01", false), csv);
  const fs::path model = dir / "m.json", report = dir / "r.json";
  const auto fit = run("fit --data " + csv.string() + " --out " + model.string() + " --report " +
                         report.string());
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  EXPECT_TRUE(contains(fit.output, "fitted the walking model")) << fit.output;
  EXPECT_TRUE(contains(fit.output, "sit-stand: not available")) << fit.output;
  EXPECT_TRUE(contains(fit.output, "add sit_to_stand and stand_to_sit trials")) << fit.output;
  const auto eval = run("eval --model " + model.string() + " --phase 0.2");
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  const nlohmann::json r = nlohmann::json::parse(eval.output.substr(eval.output.find('{')));
  EXPECT_EQ(r["activities"]["sit_stand"], false);
  EXPECT_GT(r["knee"]["stiffness_Nm_per_rad_kg"].get<double>(), 0.0);
  const auto sit = run("eval --model " + model.string() + " --activity sit_stand --phase 0.5");
  EXPECT_NE(sit.exit_code, 0);
  EXPECT_TRUE(contains(sit.output, model.string())) << sit.output;  // the file
  EXPECT_TRUE(contains(sit.output, "has no sit-stand model")) << sit.output;
  EXPECT_TRUE(contains(sit.output, "refit with sit_to_stand and stand_to_sit trials")) << sit.output;
  // The report says so; the model file's fit summary keeps the note.
  std::ifstream report_file(report);
  const nlohmann::json rep = nlohmann::json::parse(report_file);
  EXPECT_EQ(rep["activities"]["sit_stand"], false);
  EXPECT_EQ(rep["sit_stand"]["available"], false);
  // One task of about thirty strides: the stance fit still follows the strides it was given
  // (the acceptance the method asks of such a fit: VAF at least 0.90 knee, 0.95 ankle), and the
  // leave-one-task-out error, with no task to hold out, is said to be undefined, not 0.
  EXPECT_GE(rep["vaf"]["knee"].get<double>(), 0.90);
  EXPECT_GE(rep["vaf"]["ankle"].get<double>(), 0.95);
  EXPECT_TRUE(rep["kinematic"]["knee"]["loto_rmse_deg"].is_null()) << rep["kinematic"]["knee"];
  EXPECT_TRUE(contains(fit.output, "LOTO RMSE knee n/a (one task) ankle n/a (one task)")) << fit.output;
  // The package.
  const fs::path pkg = dir / "pkg";
  const auto exp = run("export --model " + model.string() + " --out " + pkg.string());
  ASSERT_EQ(exp.exit_code, 0) << exp.output;
  const auto check = run("controller check " + pkg.string());
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_TRUE(contains(check.output, "sit-stand not available")) << check.output;
  // assess: the walking-only model against itself on data that hold sit-stand too (the embedded
  // population): walking is compared; each sit-stand task is named as not assessed, and why.
  const auto assessed = test::run_cli("assess --model-a " + model.string() + " --model-b " +
                                      model.string() + " --json");  // stdout only: the JSON
  ASSERT_EQ(assessed.exit_code, 0) << assessed.output;
  const nlohmann::json as = nlohmann::json::parse(assessed.output);
  EXPECT_FALSE(as["walking"].empty());
  ASSERT_EQ(as["not_assessed"].size(), 2u) << as["not_assessed"];  // sit-to-stand, stand-to-sit
  for (const auto& s : as["not_assessed"]) {
    EXPECT_TRUE(contains(s.get<std::string>(), "has no sit-stand model")) << s;
  }
}

}  // namespace
}  // namespace legtune
