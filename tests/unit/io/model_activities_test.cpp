// A model that holds one activity: the model file and the leg's package say so ("activities", and
// only the pieces held), read back exactly, and `controller check` text names what is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "golden_model.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/package/controller_package.hpp"
#include "support/temp_dir.hpp"

namespace legtune {
namespace {

GaitModel holding(bool walking, bool sit_stand) {
  GaitModel g = test::golden_gait_model();
  g.activities = {walking, sit_stand};
  clear_unheld_pieces(g);
  return g;
}

TEST(ModelActivities, TheModelFileHoldsTheFlagsAndOnlyThePiecesOfTheActivitiesHeld) {
  for (const auto& [walking, sit_stand] : {std::pair{true, false}, std::pair{false, true}}) {
    io::ModelFile f;
    f.model = holding(walking, sit_stand);
    f.created_utc = "2026-12-15T00:00:00Z";
    const std::string text = io::model_file_text(f);
    const nlohmann::json j = nlohmann::json::parse(text);
    EXPECT_EQ(j["version"], 2);
    EXPECT_EQ(j["model"]["activities"]["walking"], walking);
    EXPECT_EQ(j["model"]["activities"]["sit_stand"], sit_stand);
    EXPECT_EQ(j["model"].contains("stance"), walking);
    EXPECT_EQ(j["model"].contains("swing"), walking);
    EXPECT_EQ(j["model"].contains("sit_stand"), sit_stand);
    EXPECT_EQ(j["model"].contains("sit_stand_phase"), sit_stand);
    const io::ModelFile back = io::parse_model_file(text, "m.json");
    EXPECT_EQ(back.model.activities, f.model.activities);
    EXPECT_EQ(back.model.stance[0].stiffness, f.model.stance[0].stiffness);
    EXPECT_EQ(back.model.sit_stand[1].equilibrium_torque_1,
              f.model.sit_stand[1].equilibrium_torque_1);
  }
}

TEST(ModelActivities, AFileClaimingNoActivityIsRefusedNamingTheField) {
  io::ModelFile f;
  f.model = holding(true, false);
  nlohmann::json j = nlohmann::json::parse(io::model_file_text(f));
  j["model"]["activities"]["walking"] = false;
  try {
    (void)io::gait_model_from_json(j["model"], "m.json");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("activities"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
  }
}

TEST(ModelActivities, ThePackageManifestAndItsDescriptionSayWhatIsNotAvailable) {
  test::TempDir dir;
  const control::ControllerModel m = control::compile_controller_model(holding(true, false), 80.0);
  (void)package::write_controller_package(dir / "pkg", m, {}, false);
  const package::LoadedPackage p = package::read_controller_package(dir / "pkg");
  EXPECT_EQ(p.summary.manifest["activities"]["walking"], true);
  EXPECT_EQ(p.summary.manifest["activities"]["sit_stand"], false);
  EXPECT_FALSE(p.model->activities.sit_stand);
  const std::string text = package::describe_package(p);
  EXPECT_NE(text.find("sit-stand not available"), std::string::npos) << text;
  // A manifest that claims sit-stand for a walking-only model.bin is refused.
  nlohmann::json manifest = p.summary.manifest;
  manifest["activities"]["sit_stand"] = true;
  EXPECT_THROW(package::verify_package_manifest(manifest, *p.model, p.summary.model_crc32,
                                                p.summary.model_bytes, "manifest.json"),
               Error);
}

}  // namespace
}  // namespace legtune
