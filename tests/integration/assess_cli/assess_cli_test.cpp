#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "legtune/core/atomic_file.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/tuning/presets.hpp"
#include "legtune/tuning/session.hpp"
#include "support/cli.hpp"

namespace legtune {

using data::Dataset;
using data::generate_synthetic_population;

namespace {

namespace fs = std::filesystem;

/// Baseline and case-study-TF01 model files made through a tuning session.
fs::path make_models() {
  const fs::path dir = fs::temp_directory_path() / ("legtune-assess-cli-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Dataset data = generate_synthetic_population();
  tuning::TuningSession session(data);
  io::ModelFile base{session.model(), {}, nullptr, {}, data.source(), io::utc_now_iso8601()};
  io::save_model_file(dir / "baseline.json", base);
  session.apply(tuning::find_preset("case-study-TF01")->parameters);
  io::ModelFile tuned{session.model(), {}, nullptr, {}, data.source(), io::utc_now_iso8601()};
  io::save_model_file(dir / "tf01.json", tuned);
  return dir;
}

TEST(AssessCli, CaseStudyAgainstBaselineWithFigures) {
  const fs::path dir = make_models();
  const auto r = test::run_cli("assess --model-a " + (dir / "baseline.json").string() +
                               " --model-b " + (dir / "tf01.json").string() + " --json --out " +
                               (dir / "report").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["walking"].size(), 15u);
  for (const auto& w : j["walking"]) {
    EXPECT_GE(w["ankle_peak_torque_change_pct"].get<double>(), 20.0);
    EXPECT_NEAR(w["swing_knee_flexion_peak_change_deg"].get<double>(), 0.0, 1e-6);
  }
  EXPECT_GT(j["sit_stand"]["sit_to_stand_peak_knee_torque_change_pct"].get<double>(), 0.0);
  EXPECT_TRUE(j["reference"]["synthetic"].get<bool>());
  for (const char* f : {"fig6_impedance.svg", "fig7_torque.svg", "fig8_reference_angles.svg",
                        "fig9_sit_stand.svg", "assessment.json"}) {
    EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
  }
  const auto text = test::run_cli("assess --model-a " + (dir / "baseline.json").string() +
                                  " --model-b " + (dir / "tf01.json").string() + " --subject AB03");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.output.find("SYNTHETIC"), std::string::npos);
}

TEST(AssessCli, BadInputFailsClearly) {
  const fs::path dir = make_models();
  const std::string a = (dir / "baseline.json").string();
  auto r = test::run_cli("assess --model-a " + a + " --model-b /nonexistent.json", true);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent.json"), std::string::npos);
  r = test::run_cli("assess --model-a " + a + " --model-b " + a + " --subject AB99", true);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("AB99"), std::string::npos);
  // A tampered model file fails its checksum.
  std::string text = read_file(dir / "baseline.json");
  text.replace(text.find("\"order\""), 7, "\"Order\"");
  write_file_atomically(dir / "tampered.json", text);
  r = test::run_cli("assess --model-a " + a + " --model-b " + (dir / "tampered.json").string(), true);
  EXPECT_NE(r.exit_code, 0);
}

}  // namespace
}  // namespace legtune
