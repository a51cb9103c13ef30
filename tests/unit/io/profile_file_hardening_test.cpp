// Profile files under hostile conditions: read-only files, values a double cannot hold, names
// that would corrupt a terminal.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/profile_file.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace legtune {
namespace {

namespace fs = std::filesystem;
using test::shell_quoted;
using test::TempDir;

TEST(ProfileFileHardening, ReadOnlyProfileIsNotReplaced) {
  TempDir dir;
  const fs::path file = dir / "p.json";
  ASSERT_EQ(test::run_cli("profile new " + shell_quoted(file.string())).exit_code, 0);
  ASSERT_EQ(::chmod(file.c_str(), 0444), 0);
  const std::string before = read_file(file);
  const auto r = test::run_cli("profile set " + shell_quoted(file.string()) + " push_off_pct=10", true);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("read-only (mode 0444)"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(file), before);
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0444u);  // still read-only
  // A writable file keeps its mode when replaced.
  ASSERT_EQ(::chmod(file.c_str(), 0640), 0);
  ASSERT_EQ(test::run_cli("profile set " + shell_quoted(file.string()) + " push_off_pct=10").exit_code,
            0);
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
}

TEST(ProfileFileHardening, TinyAndHugeValuesAreRefusedNotRounded) {
  TempDir dir;
  const fs::path file = dir / "p.json";
  ASSERT_EQ(test::run_cli("profile new " + shell_quoted(file.string())).exit_code, 0);
  std::string text = read_file(file);
  const auto at = text.find("\"push_off_pct\": 0");
  ASSERT_NE(at, std::string::npos) << text;
  for (const char* value : {"1e-400", "1e309"}) {
    std::string bad = text;
    bad.replace(at, std::string("\"push_off_pct\": 0").size(), std::string("\"push_off_pct\": ") + value);
    write_file_atomically(file, bad);
    const auto r = test::run_cli("profile validate " + shell_quoted(file.string()), true);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(file.string() + ": parameters.push_off_pct = " + value), std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("json.exception"), std::string::npos) << r.output;
  }
}

TEST(ProfileFileHardening, NamesMustBeShortPrintableText) {
  TempDir dir;
  const fs::path file = dir / "p.json";
  const std::string f = shell_quoted(file.string());
  ASSERT_EQ(test::run_cli("profile new " + f).exit_code, 0);
  const std::string before = read_file(file);
  const auto empty = test::run_cli("profile set " + f + " name=", true);
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.output.find("name = '' has 0 characters, outside [1, 100]"), std::string::npos)
      << empty.output;
  const auto huge = test::run_cli("profile set " + f + " name=" + std::string(100000, 'x'), true);
  EXPECT_EQ(huge.exit_code, 1);
  EXPECT_NE(huge.output.find("has 100000 characters, outside [1, 100]"), std::string::npos);
  EXPECT_LT(huge.output.size(), 1000u);  // the message quotes a short excerpt only
  const auto escape = test::run_cli("profile set " + f + " \"name=$(printf 'ok\\033[31mred')\"", true);
  EXPECT_EQ(escape.exit_code, 1);
  EXPECT_NE(escape.output.find("control character \\x1b"), std::string::npos) << escape.output;
  EXPECT_EQ(escape.output.find('\x1b'), std::string::npos);  // never printed raw
  EXPECT_EQ(read_file(file), before);
  // The same rules hold for a file written by something else.
  std::string text = before;
  const auto at = text.find("\"name\": \"");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 9, "\\u0007");
  write_file_atomically(file, text);
  const auto bell = test::run_cli("profile show " + f, true);
  EXPECT_EQ(bell.exit_code, 1);
  EXPECT_NE(bell.output.find("\\x07"), std::string::npos) << bell.output;
  EXPECT_EQ(bell.output.find('\x07'), std::string::npos);
}

}  // namespace
}  // namespace legtune
