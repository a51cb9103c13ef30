#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>

#include "legtune/control/model_binary.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/package/builtin_device_settings.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/package/device_settings_file.hpp"
#include "support/test_models.hpp"

namespace legtune::package {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("legtune_pkg_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

int run(const std::string& command) {
  return std::system(command.c_str());
}

TEST(ControllerPackage, RoundTripThroughTheDirectory) {
  const fs::path dir = fresh_dir("roundtrip");
  const control::ControllerModel model = test::make_controller_model(1.2, 68.0);
  PackageInfo info;
  info.profile = "test-profile";
  const PackageSummary written = write_controller_package(dir, model, info, true);
  const LoadedPackage loaded = read_controller_package(dir);
  EXPECT_EQ(loaded.summary.model_crc32, written.model_crc32);
  EXPECT_EQ(control::encode_model(*loaded.model), control::encode_model(model));
  const nlohmann::json& m = loaded.summary.manifest;
  EXPECT_EQ(m["profile"], "test-profile");
  EXPECT_EQ(m["user_mass_kg"], 68.0);
  EXPECT_EQ(m["ranges"]["speed_mps"]["min"], 0.8);
  EXPECT_EQ(m["ranges"]["incline_deg"]["max"], 10.0);
  EXPECT_EQ(m["device_limits"]["knee"]["torque_limit_Nm"], model.device.joints[0].torque_limit_Nm);
  EXPECT_TRUE(std::regex_match(m["created_utc"].get<std::string>(),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  EXPECT_NE(describe_package(loaded).find("CRC-32 " + crc32_hex(written.model_crc32)),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(ControllerPackage, CSourceCarriesTheSameBytesAndCompiles) {
  const fs::path dir = fresh_dir("csource");
  write_controller_package(dir, test::make_controller_model(), {}, true);
  const std::string bin = read_file(dir / kPackageModelFile);
  const std::string c = read_file(dir / kPackageCSourceFile);
  std::string baked;
  const std::regex hex("0x([0-9a-f]{2}),");
  for (auto it = std::sregex_iterator(c.begin(), c.end(), hex); it != std::sregex_iterator();
       ++it) {
    baked.push_back(static_cast<char>(std::stoi((*it)[1].str(), nullptr, 16)));
  }
  EXPECT_EQ(baked, bin);
  if (run("command -v cc > /dev/null 2>&1") == 0) {
    EXPECT_EQ(run("cc -std=c11 -Wall -Werror -c " + (dir / kPackageCSourceFile).string() + " -o " +
                  (dir / "model.o").string()),
              0);
  }
  fs::remove_all(dir);
}

TEST(ControllerPackage, InvalidModelIsNeverWritten) {
  const fs::path dir = fresh_dir("invalid");
  control::ControllerModel model = test::make_controller_model();
  model.device.joints[1].torque_limit_Nm = -5.0;
  try {
    write_controller_package(dir, model, {}, true);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("device.ankle.torque_limit_Nm"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
}

TEST(ControllerPackage, CorruptionAndMismatchAreDetected) {
  const fs::path dir = fresh_dir("corrupt");
  write_controller_package(dir, test::make_controller_model(), {}, false);
  std::string bin = read_file(dir / kPackageModelFile);
  const std::string manifest = read_file(dir / kPackageManifestFile);
  // One flipped payload bit: CRC mismatch.
  bin[100] = static_cast<char>(bin[100] ^ 0x01);
  write_file_atomically(dir / kPackageModelFile, bin);
  EXPECT_THROW(read_controller_package(dir), Error);
  // A valid model of another package with this manifest: checksum mismatch with the manifest.
  write_controller_package(dir, test::make_controller_model(2.0), {}, false);
  write_file_atomically(dir / kPackageManifestFile, manifest);
  try {
    read_controller_package(dir);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model_crc32"), std::string::npos) << e.what();
  }
  // The CLI check says so too, with a non-zero exit status.
  EXPECT_NE(run(std::string(LEGTUNE_CLI_PATH) + " controller check " + dir.string() +
                " > /dev/null 2>&1"),
            0);
  write_controller_package(dir, test::make_controller_model(2.0), {}, false);
  EXPECT_EQ(
      run(std::string(LEGTUNE_CLI_PATH) + " controller check " + dir.string() + " > /dev/null"), 0);
  fs::remove_all(dir);
}

// Run by the ctest `abi_example_package` (abi/CMakeLists.txt) with LEGTUNE_ABI_EXAMPLE_DIR set:
// all through the CLI: fits the model on the synthetic population (`legtune fit`), exports the
// package (`legtune export`) and writes the replay trace (`legtune replay`) the Python ctypes
// example checks.
TEST(AbiExample, WritesPackageAndReplayTrace) {
  const char* out = std::getenv("LEGTUNE_ABI_EXAMPLE_DIR");
  if (out == nullptr) GTEST_SKIP() << "LEGTUNE_ABI_EXAMPLE_DIR not set (run through ctest)";
  const fs::path dir = out;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cli = LEGTUNE_CLI_PATH;
  auto quoted = [](const fs::path& p) { return "'" + p.string() + "'"; };
  ASSERT_EQ(run(cli + " fit --data synthetic --out " + quoted(dir / "model.json") + " > /dev/null"),
            0);
  ASSERT_EQ(run(cli + " export --model " + quoted(dir / "model.json") + " --out " +
                quoted(dir / "package") + " --mass 75 --c-source > /dev/null"),
            0);
  // Another user mass: a different package, for the check that the Python comparison can fail.
  ASSERT_EQ(run(cli + " export --model " + quoted(dir / "model.json") + " --out " +
                quoted(dir / "package_other") + " --mass 90 > /dev/null"),
            0);
  EXPECT_EQ(run(cli + " controller check " + quoted(dir / "package") + " > /dev/null"), 0);
  const std::string cmd = cli + " replay --package " + quoted(dir / "package") +
                          " --data synthetic --subject AB01 --trace-task 1.0,0 --trace-out " +
                          quoted(dir / "trace.csv") + " --json > " + quoted(dir / "replay.json");
  ASSERT_EQ(run(cmd), 0) << cmd;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "replay.json"));
  EXPECT_GT(j["trace"]["ticks"].get<int>(), 1000);
  EXPECT_LT(j["phase_rmse_pct"].get<double>(), 5.0);
  EXPECT_EQ(j["safety_events"].get<int>(), 0);
}

}  // namespace
}  // namespace legtune::package

namespace legtune::package {
namespace {

TEST(ExportCli, WritesAPackageFromAModelFileAndRefusesInvalidOnes) {
  const fs::path dir = fresh_dir("export");
  fs::create_directories(dir);
  io::ModelFile file;
  file.model = test::make_gait_model();
  file.profile = {{"name", "stiffer-knee"}};
  file.created_utc = io::utc_now_iso8601();
  io::save_model_file(dir / "model.json", file);
  const std::string cli = LEGTUNE_CLI_PATH;
  const std::string model = (dir / "model.json").string();
  ASSERT_EQ(run(cli + " export --model " + model + " --out " + (dir / "pkg").string() +
                " --mass 82 --c-source > /dev/null"),
            0);
  const LoadedPackage p = read_controller_package(dir / "pkg");
  EXPECT_EQ(p.model->user_mass_kg, 82.0);
  EXPECT_EQ(p.summary.manifest["profile"], "stiffer-knee");
  EXPECT_EQ(p.summary.manifest["source_model"], model);
  EXPECT_TRUE(fs::exists(dir / "pkg" / kPackageCSourceFile));
  // An implausible mass: an error naming the field, and no package.
  const fs::path log = dir / "err.txt";
  EXPECT_NE(run(cli + " export --model " + model + " --out " + (dir / "bad").string() +
                " --mass 400 2> " + log.string()),
            0);
  EXPECT_NE(read_file(log).find("user_mass_kg = 400"), std::string::npos) << read_file(log);
  EXPECT_FALSE(fs::exists(dir / "bad"));
  // A tampered model file: the model file's checksum refuses it.
  std::string text = read_file(dir / "model.json");
  text.replace(text.find("stiffer-knee"), 12, "softer-knee!");
  write_file_atomically(dir / "tampered.json", text);
  EXPECT_NE(run(cli + " export --model " + (dir / "tampered.json").string() + " --out " +
                (dir / "bad").string() + " 2> /dev/null"),
            0);
  EXPECT_FALSE(fs::exists(dir / "bad"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace legtune::package

namespace legtune::package {
namespace {

TEST(DeviceSettingsFile, ManifestSectionRoundTripsAndPartialFilesKeepDefaults) {
  control::DeviceSettings d;
  d.joints[0].torque_limit_Nm = 95.0;
  d.joints[1].angle_min_rad = deg_to_rad(-30.0);
  d.load_on_N = 120.0;
  const nlohmann::json j = device_settings_json(d);
  EXPECT_DOUBLE_EQ(j["ankle"]["angle_min_deg"].get<double>(), -30.0);
  const control::DeviceSettings back = device_settings_from_json(j, "test");
  EXPECT_EQ(back.joints[0].torque_limit_Nm, 95.0);
  EXPECT_NEAR(back.joints[1].angle_min_rad, d.joints[1].angle_min_rad, 1e-15);
  EXPECT_EQ(back.load_on_N, 120.0);
  const control::DeviceSettings partial =
      device_settings_from_json(nlohmann::json{{"knee", {{"torque_limit_Nm", 60}}}}, "test");
  EXPECT_EQ(partial.joints[0].torque_limit_Nm, 60.0);
  EXPECT_EQ(partial.joints[1].torque_limit_Nm, control::default_ankle_limits().torque_limit_Nm);
  EXPECT_EQ(partial.load_off_N, control::DeviceSettings{}.load_off_N);
}

TEST(DeviceSettingsFile, UnknownKeysAndNonNumbersAreErrorsNamingThem) {
  auto message = [](const nlohmann::json& j) {
    try {
      (void)device_settings_from_json(j, "dev.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"knee", {{"torque_limit", 60}}}}).find("knee.torque_limit"),
            std::string::npos);
  EXPECT_NE(message({{"load_on", 60}}).find("load_on"), std::string::npos);
  EXPECT_NE(message({{"load_on_N", "many"}}).find("load_on_N: expected a number"),
            std::string::npos);
}

/// Every key of `j` (nested), as "joint.key" or "key".
std::vector<std::string> keys_of(const nlohmann::json& j, const std::string& prefix = "") {
  std::vector<std::string> out;
  for (const auto& [key, value] : j.items()) {
    if (value.is_object()) {
      for (const std::string& k : keys_of(value, prefix + key + ".")) out.push_back(k);
    } else {
      out.push_back(prefix + key);
    }
  }
  return out;
}

const fs::path kOslSettingsFile = fs::path(LEGTUNE_SOURCE_DIR) / "devices/open_source_leg.json";

TEST(DeviceSettingsFile, TheOpenSourceLegsFileSetsEveryKeyAndIsTheBuiltInOne) {
  // Every setting of the default leg comes from its file, none from the generic defaults in code.
  const nlohmann::json file = nlohmann::json::parse(read_file(kOslSettingsFile));
  EXPECT_EQ(keys_of(file), keys_of(device_settings_json(control::DeviceSettings{})));
  // The program's built-in copy is that file, as read from disk now.
  EXPECT_EQ(device_settings_json(open_source_leg_device_settings()),
            device_settings_json(load_device_settings(kOslSettingsFile)));
}

TEST(ExportCli, WithoutADeviceFileThePackageCarriesTheOpenSourceLegsSettings) {
  const fs::path dir = fresh_dir("export_osl");
  fs::create_directories(dir);
  io::ModelFile file;
  file.model = test::make_gait_model();
  file.created_utc = io::utc_now_iso8601();
  io::save_model_file(dir / "model.json", file);
  write_file_atomically(dir / "device.json", R"({"knee": {"torque_limit_Nm": 90}})");
  const std::string base =
      std::string(LEGTUNE_CLI_PATH) + " export --model " + (dir / "model.json").string();
  ASSERT_EQ(run(base + " --out " + (dir / "pkg").string() + " > /dev/null"), 0);
  ASSERT_EQ(run(base + " --out " + (dir / "partial").string() + " --device " +
                (dir / "device.json").string() + " > /dev/null"),
            0);
  // The manifest's device_limits are the file's numbers (degrees round-trip within 1e-12).
  const nlohmann::json osl = nlohmann::json::parse(read_file(kOslSettingsFile));
  const nlohmann::json written =
      read_controller_package(dir / "pkg").summary.manifest["device_limits"];
  for (const std::string& key : keys_of(osl)) {
    std::string pointer = "/" + key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    const nlohmann::json::json_pointer at(pointer);
    EXPECT_NEAR(written[at].get<double>(), osl[at].get<double>(), 1e-12) << key;
  }
  // A partial file is read over the Open-Source Leg's settings: the knee's swing damping stays
  // the file's, not the generic default's.
  const LoadedPackage partial = read_controller_package(dir / "partial");
  EXPECT_EQ(partial.model->device.joints[0].torque_limit_Nm, 90.0);
  EXPECT_EQ(partial.model->device.joints[0].swing_damping_Nms_per_rad,
            osl["knee"]["swing_damping_Nms_per_rad"].get<double>());
  EXPECT_NE(osl["knee"]["swing_damping_Nms_per_rad"].get<double>(),
            control::DeviceSettings{}.joints[0].swing_damping_Nms_per_rad);
  fs::remove_all(dir);
}

TEST(ExportCli, DeviceSettingsFileSetsTheLimitsAndIsValidated) {
  const fs::path dir = fresh_dir("export_device");
  fs::create_directories(dir);
  io::ModelFile file;
  file.model = test::make_gait_model();
  file.created_utc = io::utc_now_iso8601();
  io::save_model_file(dir / "model.json", file);
  write_file_atomically(dir / "device.json",
                        R"({"knee": {"torque_limit_Nm": 90}, "load_on_N": 100})");
  const std::string cli = LEGTUNE_CLI_PATH;
  const std::string base = cli + " export --model " + (dir / "model.json").string();
  ASSERT_EQ(run(base + " --out " + (dir / "pkg").string() + " --device " +
                (dir / "device.json").string() + " > /dev/null"),
            0);
  const LoadedPackage p = read_controller_package(dir / "pkg");
  EXPECT_EQ(p.model->device.joints[0].torque_limit_Nm, 90.0);
  EXPECT_EQ(p.model->device.load_on_N, 100.0);
  EXPECT_EQ(p.summary.manifest["device_limits"]["knee"]["torque_limit_Nm"], 90.0);
  // Out of range (load_on below load_off): refused by validation, nothing written.
  write_file_atomically(dir / "bad.json", R"({"load_on_N": 10})");
  const fs::path log = dir / "err.txt";
  EXPECT_NE(run(base + " --out " + (dir / "bad").string() + " --device " +
                (dir / "bad.json").string() + " 2> " + log.string()),
            0);
  EXPECT_NE(read_file(log).find("device.load_on_N"), std::string::npos) << read_file(log);
  EXPECT_FALSE(fs::exists(dir / "bad"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace legtune::package
