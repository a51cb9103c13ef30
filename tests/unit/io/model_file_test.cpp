#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/model_fit.hpp"
#include "legtune/io/fit_json.hpp"
#include "legtune/io/model_file.hpp"

namespace legtune::io {

using data::generate_synthetic_population;

namespace {

const GaitModel& model() {
  static const GaitModel m = fit::fit_gait_model(generate_synthetic_population());
  return m;
}

ModelFile file() {
  ModelFile f;
  f.model = model();
  f.settings = settings_json(fit::ModelFitSettings{});
  f.profile = {{"format", "legtune-profile"}, {"name", "test"}};
  f.fit_summary = {{"note", "unit test"}};
  f.dataset = "synthetic";
  f.created_utc = "2026-12-12T08:00:00Z";
  return f;
}

std::filesystem::path temp_dir() {
  auto d =
      std::filesystem::temp_directory_path() / ("legtune_model_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

TEST(ModelFile, RoundTripIsExactAndEvaluatesIdentically) {
  const std::string text = model_file_text(file());
  const ModelFile back = parse_model_file(text, "test");
  EXPECT_EQ(model_file_text(back), text);  // canonical: same bytes again
  const GaitModel& a = model();
  const GaitModel& b = back.model;
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(a.stance[j].stiffness, b.stance[j].stiffness);
    EXPECT_EQ(a.stance[j].damping, b.stance[j].damping);
    EXPECT_EQ(a.swing[j].weights, b.swing[j].weights);
    EXPECT_EQ(a.sit_stand[j].equilibrium_torque_2, b.sit_stand[j].equilibrium_torque_2);
    for (double s : {0.0, 0.31, 0.77}) {
      EXPECT_EQ(evaluate_stance(a.stance[j], s, 0.93, 3.3).stiffness,
                evaluate_stance(b.stance[j], s, 0.93, 3.3).stiffness);
      EXPECT_EQ(evaluate_swing(a.swing[j], s, 0.93, 3.3), evaluate_swing(b.swing[j], s, 0.93, 3.3));
    }
  }
  EXPECT_EQ(back.profile["name"], "test");
  EXPECT_EQ(back.created_utc, "2026-12-12T08:00:00Z");
  EXPECT_NE(text.find("\"basis\": \"shifted_legendre_on_stance_fraction\""), std::string::npos);
}

void expect_error_containing(const std::string& text, const std::string& needle) {
  try {
    (void)parse_model_file(text, "test.json");
    FAIL() << "no error for: " << needle;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ModelFile, BadInputIsAnErrorNamingTheProblem) {
  const std::string good = model_file_text(file());
  expect_error_containing(good.substr(0, good.size() / 2), "test.json: not valid JSON at byte");
  expect_error_containing("[1, 2]", "top level");
  // Altered content: checksum mismatch.
  nlohmann::json j = nlohmann::json::parse(good);
  j["model"]["stance"]["knee"]["stiffness_Nm_per_rad_kg"][0] = 99.0;
  expect_error_containing(j.dump(2), "checksum mismatch");
  // Future version (checked before the checksum: a newer file needs a newer program).
  j = nlohmann::json::parse(good);
  j["version"] = 3;
  expect_error_containing(j.dump(2), "version = 3 is not supported");
  j = nlohmann::json::parse(good);
  j["format"] = "something-else";
  expect_error_containing(j.dump(2), "format");
  // A missing field with a valid checksum (a hand-made file) is still an error.
  j = nlohmann::json::parse(good);
  j["model"]["swing"]["ankle"].erase("weights_rad");
  j.erase("checksum_fnv1a64");
  j["checksum_fnv1a64"] = fmt::format("{:016x}", fnv1a64(j.dump()));
  expect_error_containing(j.dump(2), "weights_rad");
  const auto dir = temp_dir();
  EXPECT_THROW((void)load_model_file(dir / "does-not-exist.json"), Error);
}

TEST(ModelFile, SaveIsAtomicAndLeavesNoTemporaries) {
  const auto dir = temp_dir();
  const auto path = dir / "model.json";
  save_model_file(path, file());
  const ModelFile back = load_model_file(path);
  EXPECT_EQ(back.dataset, "synthetic");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  EXPECT_THROW(save_model_file(dir / "no-such-dir" / "m.json", file()), Error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legtune::io
