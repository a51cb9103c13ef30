#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "golden_model.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/package/device_settings_file.hpp"
#include "support/temp_dir.hpp"

// One golden file per format version: the model file (JSON, version 1), the leg's binary model
// and its package (model.bin version 1, manifest.json, legtune_model.c) and the device settings
// file. Each is checked two ways:
//   - written from the golden model, it must equal the committed file byte for byte (a changed
//     layout, key, unit or number format shows here; if the change is intended, bump the format
//     version where readers need it and regenerate: LEGTUNE_UPDATE_GOLDEN=1, golden/README.md);
//   - read back, every field must equal the golden model's, compared field by field against the
//     source values (not against another encoding, which would share the writer's mistakes).

namespace legtune {
namespace {

namespace fs = std::filesystem;

const fs::path kGolden = fs::path(LEGTUNE_SOURCE_DIR) / "tests/unit/io/golden";

bool updating() {
  const char* v = std::getenv("LEGTUNE_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Compares `written` with the golden file `name` byte for byte (or rewrites it when updating).
void expect_golden(const std::string& name, const std::string& written) {
  const fs::path p = kGolden / name;
  if (updating()) {
    fs::create_directories(p.parent_path());
    write_file_atomically(p, written);
    GTEST_SKIP() << "rewrote " << p;
  }
  ASSERT_TRUE(fs::exists(p)) << p << " is missing (LEGTUNE_UPDATE_GOLDEN=1 writes it)";
  const std::string golden = file_text(p);
  ASSERT_EQ(golden.size(), written.size()) << name;
  for (std::size_t i = 0; i < golden.size(); ++i) {
    ASSERT_EQ(golden[i], written[i]) << name << ": first difference at byte " << i;
  }
}

// ---- Field-by-field comparisons, every field listed by hand ----

void expect_same(const StanceJointModel& a, const StanceJointModel& b) {
  EXPECT_EQ(a.joint, b.joint);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.speeds_mps, b.speeds_mps);
  EXPECT_EQ(a.inclines_deg, b.inclines_deg);
  EXPECT_EQ(a.toe_off_phase, b.toe_off_phase);
  EXPECT_EQ(a.stiffness, b.stiffness);
  EXPECT_EQ(a.equilibrium_torque, b.equilibrium_torque);
  EXPECT_EQ(a.damping, b.damping);
  EXPECT_EQ(a.stiffness_min, b.stiffness_min);
  EXPECT_EQ(a.damping_min, b.damping_min);
  EXPECT_EQ(a.damping_max, b.damping_max);
}

void expect_same(const SwingJointModel& a, const SwingJointModel& b) {
  EXPECT_EQ(a.joint, b.joint);
  EXPECT_EQ(a.speed_degree, b.speed_degree);
  EXPECT_EQ(a.incline_degree, b.incline_degree);
  EXPECT_EQ(a.speed_min_mps, b.speed_min_mps);
  EXPECT_EQ(a.speed_max_mps, b.speed_max_mps);
  EXPECT_EQ(a.incline_min_deg, b.incline_min_deg);
  EXPECT_EQ(a.incline_max_deg, b.incline_max_deg);
  EXPECT_EQ(a.weights, b.weights);
}

void expect_same(const SitStandJointModel& a, const SitStandJointModel& b) {
  EXPECT_EQ(a.joint, b.joint);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.stiffness, b.stiffness);
  EXPECT_EQ(a.damping, b.damping);
  EXPECT_EQ(a.equilibrium_torque_1, b.equilibrium_torque_1);
  EXPECT_EQ(a.equilibrium_torque_2, b.equilibrium_torque_2);
  EXPECT_EQ(a.saturation_velocity_rad_s, b.saturation_velocity_rad_s);
  EXPECT_EQ(a.velocity_direction, b.velocity_direction);
  EXPECT_EQ(a.velocity_dependent, b.velocity_dependent);
  EXPECT_EQ(a.stiffness_min, b.stiffness_min);
  EXPECT_EQ(a.damping_min, b.damping_min);
  EXPECT_EQ(a.damping_max, b.damping_max);
}

void expect_same(const GaitModel& a, const GaitModel& b) {
  EXPECT_EQ(a.activities.walking, b.activities.walking);
  EXPECT_EQ(a.activities.sit_stand, b.activities.sit_stand);
  for (std::size_t j = 0; j < 2; ++j) {
    SCOPED_TRACE(j == 0 ? "knee" : "ankle");
    expect_same(a.stance[j], b.stance[j]);
    expect_same(a.swing[j], b.swing[j]);
    expect_same(a.sit_stand[j], b.sit_stand[j]);
  }
  EXPECT_EQ(a.sit_stand_phase.thigh_seated_rad, b.sit_stand_phase.thigh_seated_rad);
  EXPECT_EQ(a.sit_stand_phase.thigh_standing_rad, b.sit_stand_phase.thigh_standing_rad);
}

/// Device settings; `tolerance` 0 for binary (bit-exact), small for files in degrees.
void expect_same(const control::DeviceSettings& a, const control::DeviceSettings& b,
                 double tolerance) {
  auto near = [&](double x, double y, const char* name) {
    EXPECT_NEAR(x, y, tolerance * std::abs(y)) << name;
  };
  for (std::size_t j = 0; j < 2; ++j) {
    SCOPED_TRACE(j == 0 ? "knee" : "ankle");
    const control::JointLimits &x = a.joints[j], &y = b.joints[j];
    near(x.torque_limit_Nm, y.torque_limit_Nm, "torque_limit_Nm");
    near(x.stiffness_limit_Nm_per_rad, y.stiffness_limit_Nm_per_rad, "stiffness_limit");
    near(x.damping_limit_Nms_per_rad, y.damping_limit_Nms_per_rad, "damping_limit");
    near(x.angle_min_rad, y.angle_min_rad, "angle_min_rad");
    near(x.angle_max_rad, y.angle_max_rad, "angle_max_rad");
    near(x.velocity_limit_rad_s, y.velocity_limit_rad_s, "velocity_limit_rad_s");
    near(x.swing_stiffness_Nm_per_rad, y.swing_stiffness_Nm_per_rad, "swing_stiffness");
    near(x.swing_damping_Nms_per_rad, y.swing_damping_Nms_per_rad, "swing_damping");
    near(x.safe_damping_Nms_per_rad, y.safe_damping_Nms_per_rad, "safe_damping");
  }
  near(a.stale_input_timeout_s, b.stale_input_timeout_s, "stale_input_timeout_s");
  near(a.model_ramp_time_s, b.model_ramp_time_s, "model_ramp_time_s");
  near(a.transition_blend_s, b.transition_blend_s, "transition_blend_s");
  near(a.load_on_N, b.load_on_N, "load_on_N");
  near(a.load_off_N, b.load_off_N, "load_off_N");
  near(a.load_min_N, b.load_min_N, "load_min_N");
  near(a.load_max_N, b.load_max_N, "load_max_N");
  near(a.thigh_angle_min_rad, b.thigh_angle_min_rad, "thigh_angle_min_rad");
  near(a.thigh_angle_max_rad, b.thigh_angle_max_rad, "thigh_angle_max_rad");
  near(a.thigh_velocity_limit_rad_s, b.thigh_velocity_limit_rad_s, "thigh_velocity_limit");
  near(a.min_swing_phase, b.min_swing_phase, "min_swing_phase");
  near(a.fault_recovery_hold_s, b.fault_recovery_hold_s, "fault_recovery_hold_s");
  near(a.consistency_window_s, b.consistency_window_s, "consistency_window_s");
  near(a.consistency_tolerance_rad, b.consistency_tolerance_rad, "consistency_tolerance_rad");
  near(a.consistency_tolerance_fraction, b.consistency_tolerance_fraction,
       "consistency_tolerance_fraction");
  near(a.quiet_velocity_rad_s, b.quiet_velocity_rad_s, "quiet_velocity_rad_s");
  near(a.quiet_time_s, b.quiet_time_s, "quiet_time_s");
  near(a.min_thigh_range_rad, b.min_thigh_range_rad, "min_thigh_range_rad");
  near(a.default_stride_period_s, b.default_stride_period_s, "default_stride_period_s");
  near(a.min_stride_period_s, b.min_stride_period_s, "min_stride_period_s");
  near(a.max_stride_period_s, b.max_stride_period_s, "max_stride_period_s");
}

template <int N>
void expect_same(const control::FixedVector<N>& a, const std::vector<double>& b, const char* name) {
  ASSERT_EQ(a.count, static_cast<int>(b.size())) << name;
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(a.values[i], b[i]) << name << "[" << i << "]";
}

/// A decoded ControllerModel against the source GaitModel, mass and settings it was built from.
void expect_same(const control::ControllerModel& m, const GaitModel& g, double mass,
                 const control::DeviceSettings& d) {
  EXPECT_EQ(m.user_mass_kg, mass);
  expect_same(m.device, d, 0.0);
  EXPECT_EQ(m.activities, g.activities);
  EXPECT_EQ(m.sit_stand_phase.thigh_seated_rad, g.sit_stand_phase.thigh_seated_rad);
  EXPECT_EQ(m.sit_stand_phase.thigh_standing_rad, g.sit_stand_phase.thigh_standing_rad);
  for (std::size_t j = 0; j < 2; ++j) {
    SCOPED_TRACE(j == 0 ? "knee" : "ankle");
    const control::CompiledStance& s = m.stance[j];
    EXPECT_EQ(s.order, g.stance[j].order);
    expect_same(s.speeds_mps, g.stance[j].speeds_mps, "speeds_mps");
    expect_same(s.inclines_deg, g.stance[j].inclines_deg, "inclines_deg");
    expect_same(s.toe_off_phase, g.stance[j].toe_off_phase, "toe_off_phase");
    expect_same(s.stiffness, g.stance[j].stiffness, "stiffness");
    expect_same(s.equilibrium_torque, g.stance[j].equilibrium_torque, "equilibrium_torque");
    expect_same(s.damping, g.stance[j].damping, "damping");
    expect_same(s.stiffness_min, g.stance[j].stiffness_min, "stiffness_min");
    expect_same(s.damping_min, g.stance[j].damping_min, "damping_min");
    expect_same(s.damping_max, g.stance[j].damping_max, "damping_max");
    const control::CompiledSwing& w = m.swing[j];
    EXPECT_EQ(w.speed_degree, g.swing[j].speed_degree);
    EXPECT_EQ(w.incline_degree, g.swing[j].incline_degree);
    EXPECT_EQ(w.speed_min_mps, g.swing[j].speed_min_mps);
    EXPECT_EQ(w.speed_max_mps, g.swing[j].speed_max_mps);
    EXPECT_EQ(w.incline_min_deg, g.swing[j].incline_min_deg);
    EXPECT_EQ(w.incline_max_deg, g.swing[j].incline_max_deg);
    expect_same(w.weights, g.swing[j].weights, "swing weights");
    const control::CompiledSitStand& t = m.sit_stand[j];
    EXPECT_EQ(t.order, g.sit_stand[j].order);
    expect_same(t.stiffness, g.sit_stand[j].stiffness, "sit-stand stiffness");
    expect_same(t.damping, g.sit_stand[j].damping, "sit-stand damping");
    expect_same(t.equilibrium_torque_1, g.sit_stand[j].equilibrium_torque_1, "P1");
    expect_same(t.equilibrium_torque_2, g.sit_stand[j].equilibrium_torque_2, "P2");
    EXPECT_EQ(t.saturation_velocity_rad_s, g.sit_stand[j].saturation_velocity_rad_s);
    EXPECT_EQ(t.velocity_direction, g.sit_stand[j].velocity_direction);
    EXPECT_EQ(t.velocity_dependent, g.sit_stand[j].velocity_dependent);
    EXPECT_EQ(t.stiffness_min, g.sit_stand[j].stiffness_min);
    EXPECT_EQ(t.damping_min, g.sit_stand[j].damping_min);
    EXPECT_EQ(t.damping_max, g.sit_stand[j].damping_max);
  }
}

io::ModelFile golden_model_file() {
  io::ModelFile f;
  f.model = test::golden_gait_model();
  f.settings = {{"stance", {{"order", 2}, {"acceptance_knee_pct", 15.0}}}, {"note", "golden"}};
  f.profile = {{"name", "golden"}, {"parameters", {{"push_off_pct", 12.5}}}};
  f.fit_summary = {{"ankle_vaf", 0.975}, {"excluded_tasks", {"walk 1.4 m/s 2.5 deg"}}};
  f.dataset = "synthetic:golden";
  f.created_utc = "2026-12-14T12:34:56Z";
  return f;
}

// Version 1 files (before "activities") are still read: they hold every piece, so both
// activities. The file is no longer written (version 2 is), so it is compared on reading only.
TEST(GoldenFiles, ModelFileVersion1IsReadAsHoldingBothActivities) {
  const io::ModelFile source = golden_model_file();
  const io::ModelFile back = io::parse_model_file(file_text(kGolden / "model_v1.json"), "golden");
  EXPECT_TRUE(back.model.activities.walking);
  EXPECT_TRUE(back.model.activities.sit_stand);
  expect_same(back.model, source.model);
  const nlohmann::json j = nlohmann::json::parse(file_text(kGolden / "model_v1.json"));
  EXPECT_EQ(j["version"], 1);
  EXPECT_FALSE(j["model"].contains("activities"));
}

TEST(GoldenFiles, ModelFileVersion2) {
  const io::ModelFile source = golden_model_file();
  const std::string text = io::model_file_text(source);
  expect_golden("model_v2.json", text);
  // Read the committed file, not the text just written.
  const io::ModelFile back = io::parse_model_file(file_text(kGolden / "model_v2.json"), "golden");
  expect_same(back.model, source.model);
  EXPECT_EQ(back.settings, source.settings);
  EXPECT_EQ(back.profile, source.profile);
  EXPECT_EQ(back.fit_summary, source.fit_summary);
  EXPECT_EQ(back.dataset, source.dataset);
  EXPECT_EQ(back.created_utc, source.created_utc);
  // The documented keys hold the documented quantities (not only "some field round-trips").
  const nlohmann::json j = nlohmann::json::parse(file_text(kGolden / "model_v2.json"));
  EXPECT_EQ(j["format"], "legtune-model");
  EXPECT_EQ(j["version"], 2);
  EXPECT_EQ(j["model"]["activities"]["walking"], true);
  EXPECT_EQ(j["model"]["activities"]["sit_stand"], true);
  const auto& knee = j["model"]["stance"]["knee"];
  EXPECT_EQ(knee["stiffness_Nm_per_rad_kg"].get<std::vector<double>>(), source.model.stance[0].stiffness);
  EXPECT_EQ(knee["equilibrium_torque_Nm_per_kg"].get<std::vector<double>>(),
            source.model.stance[0].equilibrium_torque);
  EXPECT_EQ(knee["damping_Nms_per_rad_kg"].get<std::vector<double>>(), source.model.stance[0].damping);
  const auto& sit = j["model"]["sit_stand"]["knee"];
  EXPECT_EQ(sit["equilibrium_torque_1_Nm_per_kg"].get<std::vector<double>>(),
            source.model.sit_stand[0].equilibrium_torque_1);
  EXPECT_EQ(sit["equilibrium_torque_2_Nm_per_kg"].get<std::vector<double>>(),
            source.model.sit_stand[0].equilibrium_torque_2);
  EXPECT_EQ(j["model"]["sit_stand_phase"]["thigh_standing_rad"], 0.0575);
}

TEST(GoldenFiles, BinaryModelVersion3) {
  const control::ControllerModel source = test::golden_controller_model();
  const std::vector<std::uint8_t> bytes = control::encode_model(source);
  expect_golden("model_v3.bin", std::string(bytes.begin(), bytes.end()));
  const std::string golden = file_text(kGolden / "model_v3.bin");
  const std::vector<std::uint8_t> stored(golden.begin(), golden.end());
  auto decoded = std::make_unique<control::ControllerModel>();
  const control::DecodeResult r = control::decode_model(stored, *decoded);
  ASSERT_TRUE(r.ok()) << control::describe(r.status);
  expect_same(*decoded, test::golden_gait_model(), test::kGoldenMassKg,
              test::golden_device_settings());
  // Header fields at their documented offsets: magic, version 3, header size 20, payload size.
  ASSERT_GE(stored.size(), 20u);
  EXPECT_EQ(std::string(golden.begin(), golden.begin() + 4), "LGTC");
  EXPECT_EQ(stored[4] | stored[5] << 8, 3);
  EXPECT_EQ(stored[6] | stored[7] << 8, 20);
  const std::uint32_t payload =
      stored[8] | stored[9] << 8 | stored[10] << 16 | static_cast<std::uint32_t>(stored[11]) << 24;
  EXPECT_EQ(payload, stored.size() - 20);
}

// Format version 1 (its CRC left the header's reserved bytes unchecked) and version 2 (no
// activity flags: the leg could not tell a walking-only model from a full one) are no longer read:
// the leg refuses them rather than guess (re-export).
TEST(GoldenFiles, BinaryModelVersions1And2AreRefused) {
  for (int version : {1, 2}) {
    const std::string golden = file_text(kGolden / ("model_v" + std::to_string(version) + ".bin"));
    ASSERT_GE(golden.size(), 20u);
    EXPECT_EQ(golden[4], version);
    const std::vector<std::uint8_t> stored(golden.begin(), golden.end());
    auto decoded = std::make_unique<control::ControllerModel>();
    EXPECT_EQ(control::decode_model(stored, *decoded).status,
              control::DecodeStatus::kUnsupportedVersion);
  }
}

TEST(GoldenFiles, ControllerPackageVersion3) {
  const control::ControllerModel source = test::golden_controller_model();
  const test::TempDir temp;
  const fs::path dir = temp / "package";
  const package::PackageInfo info{"golden-profile", "golden_model.json", "2026-12-14T12:34:56Z"};
  (void)package::write_controller_package(dir, source, info, true);
  expect_golden("package_v3/manifest.json", file_text(dir / package::kPackageManifestFile));
  expect_golden("package_v3/model.bin", file_text(dir / package::kPackageModelFile));
  expect_golden("package_v3/legtune_model.c", file_text(dir / package::kPackageCSourceFile));
  // The committed package loads, and what it states is what the model carries.
  const package::LoadedPackage p = package::read_controller_package(kGolden / "package_v3");
  expect_same(*p.model, test::golden_gait_model(), test::kGoldenMassKg,
              test::golden_device_settings());
  const nlohmann::json& m = p.summary.manifest;
  EXPECT_EQ(m["format"], "legtune-controller-package");
  EXPECT_EQ(m["format_version"], 3);
  EXPECT_EQ(m["activities"]["walking"], true);
  EXPECT_EQ(m["activities"]["sit_stand"], true);
  EXPECT_EQ(m["profile"], "golden-profile");
  EXPECT_EQ(m["source_model"], "golden_model.json");
  EXPECT_EQ(m["created_utc"], "2026-12-14T12:34:56Z");
  EXPECT_EQ(m["user_mass_kg"], test::kGoldenMassKg);
  EXPECT_EQ(m["ranges"]["speed_mps"]["min"], 0.71);  // the common range of both joints
  EXPECT_EQ(m["ranges"]["speed_mps"]["max"], 1.4);
  EXPECT_EQ(m["ranges"]["incline_deg"]["min"], -8.0);
  EXPECT_EQ(m["ranges"]["incline_deg"]["max"], 2.5);
  EXPECT_EQ(m["stance_grid"]["knee_nodes"], 6);
  EXPECT_EQ(m["stance_grid"]["ankle_order"], 2);
  EXPECT_EQ(m["device_limits"]["knee"]["torque_limit_Nm"], 137.5);
  EXPECT_NEAR(m["device_limits"]["quiet_velocity_deg_s"].get<double>(), 22.5, 1e-12);
  fs::remove_all(dir);
}

TEST(GoldenFiles, DeviceSettingsFile) {
  const control::DeviceSettings source = test::golden_device_settings();
  expect_golden("device_settings.json", package::device_settings_json(source).dump(2) + "\n");
  const control::DeviceSettings back =
      package::load_device_settings(kGolden / "device_settings.json");
  // Degrees at the file edge: equal to the source within the conversion's last bits.
  expect_same(back, source, 1e-15);
  // The keys say degrees and hold degrees (a round trip cannot tell: it converts both ways).
  const nlohmann::json j = nlohmann::json::parse(file_text(kGolden / "device_settings.json"));
  EXPECT_NEAR(j["quiet_velocity_deg_s"].get<double>(), 22.5, 1e-12);
  EXPECT_NEAR(j["consistency_tolerance_deg"].get<double>(), 6.5, 1e-12);
  EXPECT_NEAR(j["min_thigh_range_deg"].get<double>(), 11.5, 1e-12);
  EXPECT_NEAR(j["thigh_angle_min_deg"].get<double>(), -82.5, 1e-12);
  EXPECT_NEAR(j["knee"]["angle_max_deg"].get<double>(), 122.5, 1e-12);
  EXPECT_NEAR(j["ankle"]["velocity_limit_deg_s"].get<double>(), 1250.0 * 1.01, 1e-9);
  EXPECT_EQ(j["load_off_N"], 42.5);
  EXPECT_EQ(j["load_on_N"], 87.5);
}

}  // namespace
}  // namespace legtune
