// One validator: every loader refuses the same bad model with the same message (field, value,
// bound): the model file's loader (`eval`, `assess`, `export`), compilation for the leg, and the
// leg's binary loader (`controller check`, `replay`, liblegtune_controller.so).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "../../support/cli.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/model_check.hpp"
#include "legtune/io/model_file.hpp"
#include "support/temp_dir.hpp"
#include "support/test_models.hpp"

namespace legtune {
namespace {

namespace fs = std::filesystem;

/// A model file whose content breaks one bound but whose checksum is right (so only the validator
/// can refuse it): the good file's JSON, one value replaced, the checksum recomputed by hand.
fs::path bad_model_file(const fs::path& dir, const std::string& piece, const std::string& key,
                        double value) {
  io::ModelFile good;
  good.model = test::make_gait_model();
  good.created_utc = "2026-12-14T00:00:00Z";
  nlohmann::json j = nlohmann::json::parse(io::model_file_text(good));
  nlohmann::json& field = j["model"][piece]["knee"][key];
  (field.is_array() ? field[0] : field) = value;
  j.erase("checksum_fnv1a64");
  j["checksum_fnv1a64"] = fmt::format("{:016x}", io::fnv1a64(j.dump()));
  const fs::path path = dir / (key + ".json");
  write_file_atomically(path, j.dump(2));
  return path;
}

struct BadValue {
  std::string piece, key;
  double value;
  std::string message;  ///< what every loader must say
};

class OneValidator : public ::testing::TestWithParam<BadValue> {};

TEST_P(OneValidator, EvalAssessAndExportRefuseWithTheSameMessage) {
  const BadValue& bad = GetParam();
  const test::TempDir temp;
  const fs::path& dir = temp.path();
  const fs::path file = bad_model_file(dir, bad.piece, bad.key, bad.value);
  const std::string f = "'" + file.string() + "'";
  for (const std::string& args :
       {"eval --model " + f + " --phase 0.3", "assess --model-a " + f + " --model-b " + f,
        "export --model " + f + " --out '" + (dir / "pkg").string() + "'"}) {
    const test::CommandResult r = test::run_cli(args, true);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find(bad.message), std::string::npos) << args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "pkg" / "model.bin"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    BadModels, OneValidator,
    ::testing::Values(
        // The model file used to accept any toe-off in (0, 1), the controller only [0.2, 0.95].
        BadValue{"stance", "toe_off_phase", 0.97,
                 "stance.knee.toe_off_phase[0] = 0.97 is outside [0.2, 0.95]"},
        BadValue{"stance", "stiffness_Nm_per_rad_kg", 1e300,
                 "stance.knee.stiffness_Nm_per_rad_kg[0] = 1e+300 is outside [-10000, 10000]"},
        BadValue{"swing", "weights_rad", -250.0,
                 "swing.knee.weights_rad[0] = -250 is outside [-100, 100]"},
        BadValue{"sit_stand", "velocity_direction", 0.5,
                 "sit_stand.knee.|velocity_direction| = 0.5 is outside [1, 1]"}),
    [](const auto& info) { return info.param.piece + "_" + std::to_string(info.index); });

TEST(OneValidator, TheLegsLoaderGivesTheModelFilesMessage) {
  // The same bad value in the compiled model (what model.bin decodes to) and in the model file's
  // GaitModel: one validator, one message.
  GaitModel g = test::make_gait_model();
  auto compiled = std::make_unique<control::ControllerModel>(
      control::compile_controller_model(g, 75.0));
  g.stance[1].equilibrium_torque[3] = 2e4;
  compiled->stance[1].equilibrium_torque.values[3] = 2e4;
  const ValidationIssue from_file = validate(g);
  const ValidationIssue from_leg = control::validate(*compiled);
  EXPECT_EQ(describe(from_file),
            "stance.ankle.equilibrium_torque_Nm_per_kg[3] = 20000 is outside [-10000, 10000]");
  EXPECT_EQ(describe(from_leg), describe(from_file));
  // Compilation refuses it before copying; encoding refuses the compiled one.
  EXPECT_THROW(control::compile_controller_model(g, 75.0), Error);
  EXPECT_THROW(control::encode_model(*compiled), Error);
}

}  // namespace
}  // namespace legtune
