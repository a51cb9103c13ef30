// The leg's package appears whole or not at all, carries no unchecked bytes, and its manifest
// promises only what model.bin holds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "legtune/control/model_binary.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/package/json_input.hpp"
#include "support/cli.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"
#include "support/test_models.hpp"

namespace legtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::TempDir;

using test::error_of;

void write_package(const fs::path& dir, double mass_kg = 80.0) {
  control::ControllerModel m = test::make_controller_model();
  m.user_mass_kg = mass_kg;
  package::write_controller_package(dir, m, {}, false);
}

json manifest_of(const fs::path& dir) {
  return package::load_json_file(dir / package::kPackageManifestFile,
                                 package::kPackageManifestFileKind);
}

void set_manifest(const fs::path& dir, const json& j) {
  write_file_atomically(dir / package::kPackageManifestFile, j.dump(2));
}

std::string cli_check(const fs::path& dir, int& exit_code) {
  const auto r = test::run_cli("controller check --json " + test::shell_quoted(dir.string()), true);
  exit_code = r.exit_code;
  return r.output;
}

TEST(PackageIntegrity, ManifestMustPromiseWhatModelBinHolds) {
  TempDir tmp;
  const fs::path dir = tmp / "pkg";
  write_package(dir);
  ASSERT_NO_THROW(package::read_controller_package(dir));
  const json good = manifest_of(dir);
  struct Case {
    const char* path;
    json value;
    const char* message;
  } cases[] = {
      {"/user_mass_kg", 9999.0, "user_mass_kg: expected 80.0 (what model.bin holds), got 9999.0"},
      {"/device_limits/knee/torque_limit_Nm", 1e9, "device_limits.knee.torque_limit_Nm: expected"},
      {"/model_bytes", good["model_bytes"].get<double>() + 0.5, "model_bytes: expected"},
      {"/model_bytes", good["model_bytes"].get<double>(), "model_bytes: expected"},  // 9902.0
      {"/format", 7, "format: expected \"legtune-controller-package\""},
      {"/profile", 7, "profile: expected a string, got 7"},
      {"/stance_grid/knee_order", 3, "stance_grid.knee_order"},
  };
  for (const Case& c : cases) {
    json bad = good;
    bad[json::json_pointer(c.path)] = c.value;
    set_manifest(dir, bad);
    const std::string e = error_of([&] { package::read_controller_package(dir); });
    EXPECT_NE(e.find(c.message), std::string::npos) << c.path << ": " << e;
    EXPECT_NE(e.find("manifest.json"), std::string::npos) << e;
    int code = 0;
    const std::string out = cli_check(dir, code);
    EXPECT_EQ(code, 1) << c.path << ": " << out;
    EXPECT_NE(out.find(c.message), std::string::npos) << out;
    EXPECT_EQ(out.find("type must be"), std::string::npos) << out;  // nlohmann's bare message
  }
  set_manifest(dir, good);
  int code = 0;
  const std::string out = cli_check(dir, code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_EQ(json::parse(out)["user_mass_kg"], 80.0);
}

TEST(PackageIntegrity, EveryHeaderByteIsChecked) {
  TempDir tmp;
  const fs::path dir = tmp / "pkg";
  write_package(dir);
  const std::string original = read_file(dir / package::kPackageModelFile);
  for (std::size_t i : {4u, 6u, 8u, 16u, 17u, 18u, 19u}) {  // version, header size, size, reserved
    std::string bin = original;
    bin[i] = static_cast<char>(bin[i] ^ 0x01);
    write_file_atomically(dir / package::kPackageModelFile, bin);
    EXPECT_THROW(package::read_controller_package(dir), Error) << "byte " << i;
    int code = 0;
    cli_check(dir, code);
    EXPECT_EQ(code, 1) << "byte " << i;
  }
}

TEST(PackageIntegrity, ExportReplacesTheWholeDirectoryOrNothing) {
  TempDir tmp;
  const fs::path dir = tmp / "pkg";
  write_package(dir, 70.0);
  // A leftover of an old version's export and one of a killed writer (pid 0x7fffffff is unused).
  write_file_atomically(dir / "model.bin.tmp-2147483646-1", "junk");
  fs::create_directories(tmp / ".pkg.tmp-2147483646-7");
  write_package(dir, 80.0);
  EXPECT_EQ(package::read_controller_package(dir).model->user_mass_kg, 80.0);
  EXPECT_FALSE(fs::exists(dir / "model.bin.tmp-2147483646-1"));
  EXPECT_FALSE(fs::exists(tmp / ".pkg.tmp-2147483646-7"));  // the stale directory is cleaned up
  const auto entries = std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator());
  EXPECT_EQ(entries, 1);  // only pkg: no temporaries beside it
  // With --c-source and then without: the C file does not survive from the older export.
  package::write_controller_package(dir, test::make_controller_model(), {}, true);
  EXPECT_TRUE(fs::exists(dir / package::kPackageCSourceFile));
  write_package(dir, 80.0);
  EXPECT_FALSE(fs::exists(dir / package::kPackageCSourceFile));
}

/// The probe's reproduction: during back-to-back exports, readers opened model.bin and
/// manifest.json by path one after the other and 35 of 482 read the two from different exports
/// (refused as a manifest of another model). A writer loops exports of two models (70 and 90 kg)
/// while this thread loops reads: every read must succeed and be one export (mass and manifest
/// agree, which read_controller_package checks).
TEST(PackageIntegrity, ReadersNeverSeeTwoExportsMixedDuringBackToBackExports) {
  TempDir tmp;
  const fs::path dir = tmp / "pkg";
  write_package(dir, 70.0);
  std::atomic<bool> done{false};
  std::atomic<int> exports{0};
  std::thread writer([&] {
    for (int i = 0; i < 2000 && !done; ++i) {
      write_package(dir, i % 2 == 0 ? 90.0 : 70.0);
      ++exports;
    }
  });
  int reads = 0;
  std::vector<std::string> failures;
  // Reads are much quicker than exports (which flush to disk): read on until 300 exports have
  // overlapped them (bounded in time and count).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (exports < 300 && reads < 1000000 && std::chrono::steady_clock::now() < until) {
    try {
      const package::LoadedPackage p = package::read_controller_package(dir);
      const double mass = p.model->user_mass_kg;
      if (mass != 70.0 && mass != 90.0) failures.push_back("mass " + std::to_string(mass));
    } catch (const std::exception& e) {
      failures.push_back(e.what());
    }
    ++reads;
  }
  done = true;
  writer.join();
  EXPECT_GE(exports.load(), 20) << "too few exports overlapped the reads to test anything";
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << reads
                                << " reads failed, first: " << failures.front();
}

TEST(PackageIntegrity, ADirectoryThatIsNotAPackageIsNeverReplaced) {
  TempDir tmp;
  const fs::path dir = tmp / "thesis";
  fs::create_directories(dir);
  write_file_atomically(dir / "chapter1.tex", "precious");
  const std::string e = error_of([&] { write_package(dir); });
  EXPECT_NE(e.find("chapter1.tex"), std::string::npos) << e;
  EXPECT_EQ(read_file(dir / "chapter1.tex"), "precious");
  EXPECT_FALSE(fs::exists(dir / package::kPackageModelFile));
  write_file_atomically(tmp / "file", "x");
  EXPECT_NE(error_of([&] { write_package(tmp / "file"); }).find("expected a directory"),
            std::string::npos);
}

}  // namespace
}  // namespace legtune
