// Files a user hands us are untrusted: only regular files within a size limit are read, JSON is
// parsed with a depth limit and without silent rounding, and every error names the file, the
// field, the value and the bound.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/package/device_settings_file.hpp"
#include "legtune/package/json_input.hpp"
#include "support/cli.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

namespace legtune {
namespace {

using test::TempDir;

using test::error_of;

std::string deep_array(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

std::string q(const std::filesystem::path& p) {
  return test::shell_quoted(p.string());
}

TEST(UntrustedFiles, OnlyRegularFilesAreRead) {
  TempDir dir;
  const FileKind kind{"profile file", 1000};
  EXPECT_NE(error_of([&] { read_file(dir.path(), kind); }).find("is a directory"),
            std::string::npos);
  const auto fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  const std::string fifo_error = error_of([&] { read_file(fifo, kind); });
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));  // no blocking
  EXPECT_NE(fifo_error.find("FIFO"), std::string::npos) << fifo_error;
  const std::string zero = error_of([&] { read_file("/dev/zero", kind); });
  EXPECT_NE(zero.find("/dev/zero"), std::string::npos) << zero;
  EXPECT_NE(zero.find("character device"), std::string::npos) << zero;
  EXPECT_NE(error_of([&] { read_file(dir / "missing", kind); }).find("No such file"),
            std::string::npos);
}

TEST(UntrustedFiles, SizeLimitPerKind) {
  TempDir dir;
  const auto big = dir / "big.json";
  write_file_atomically(big, std::string(1001, ' '));
  const std::string e = error_of([&] { read_file(big, FileKind{"profile file", 1000}); });
  EXPECT_NE(e.find("1001"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 1000]"), std::string::npos) << e;
  EXPECT_NE(e.find("profile file"), std::string::npos) << e;
  EXPECT_EQ(read_file(big, FileKind{"profile file", 1001}).size(), 1001u);
  // The kinds' limits are the ones documented: 1 MiB for a profile.
  write_file_atomically(big, std::string((std::size_t{1} << 20) + 1, ' '));
  EXPECT_NE(error_of([&] { io::load_profile(big); }).find("1048577"), std::string::npos);
}

TEST(UntrustedFiles, CliRefusesDirectoriesFifosAndDevicesQuickly) {
  TempDir dir;
  const auto fifo = dir / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {dir.path().string(), fifo.string(), std::string("/dev/zero")}) {
    const auto r = test::run_cli("profile validate " + q(path), true);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("expected a regular file"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("unexpected end of input"), std::string::npos) << r.output;
  }
}

TEST(JsonInput, HugeVersionNumbersDoNotWrap) {
  TempDir dir;
  const auto p = dir / "p.json";
  write_file_atomically(p, R"({"format": "legtune-profile", "version": 18446744073709551615})");
  const std::string e = error_of([&] { io::load_profile(p); });
  EXPECT_NE(e.find("version = 18446744073709551615 is newer"), std::string::npos) << e;
  EXPECT_EQ(e.find("version = -1"), std::string::npos) << e;
  const std::string m = error_of([] {
    io::parse_model_file(R"({"format": "legtune-model", "version": 18446744073709551615})", "m");
  });
  EXPECT_NE(m.find("version = 18446744073709551615 is not supported"), std::string::npos) << m;
}

// Every command that reads a JSON file survives a 60,000-deep value with a clear error (it used
// to die of a stack overflow while serializing it).
TEST(JsonInput, EveryCommandRefusesDeepJsonWithAClearError) {
  TempDir dir;
  const auto deep = dir / "deep.json";
  write_file_atomically(deep, deep_array(60000));
  const std::string d = q(deep);
  const std::string model = q(dir / "model.json");
  // A valid model file (for the commands that take a model plus the deep file).
  ASSERT_EQ(test::run_cli("fit --out " + model, true).exit_code, 0);
  const std::string pkg = q(dir / "pkg");
  std::filesystem::create_directories(dir / "pkg");
  write_file_atomically(dir / "pkg" / "model.bin", "x");
  write_file_atomically(dir / "pkg" / "manifest.json", deep_array(60000));
  const std::string commands[] = {
      "profile validate " + d,
      "profile show " + d,
      "fit --profile " + d + " --out " + q(dir / "out.json"),
      "eval --model " + d + " --phase 0.3",
      "export --model " + d + " --out " + q(dir / "p1"),
      "export --model " + model + " --device " + d + " --out " + q(dir / "p2"),
      "assess --model-a " + d + " --model-b " + model + " --out " + q(dir / "a"),
  };
  for (const std::string& c : commands) {
    const auto r = test::run_cli(c, true);
    EXPECT_EQ(r.exit_code, 1) << c << "\n" << r.output;
    EXPECT_NE(r.output.find("nesting depth = 65 is outside [1, 64]"), std::string::npos)
        << c << "\n" << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p1"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p2"));
}

}  // namespace
}  // namespace legtune
