// Command-line arguments are untrusted input too: every malformed number is an error naming the
// option and the value, before anything runs.
#include <gtest/gtest.h>

#include <string>

#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace legtune {
namespace {

using test::shell_quoted;
using test::TempDir;

struct Fixture {
  TempDir dir;
  std::string model = shell_quoted((dir / "model.json").string());
  std::string pkg = shell_quoted((dir / "pkg").string());
  Fixture() {
    EXPECT_EQ(test::run_cli("fit --out " + model, true).exit_code, 0);
    EXPECT_EQ(test::run_cli("export --model " + model + " --out " + pkg, true).exit_code, 0);
  }
};

void expect_refused(const std::string& args, const std::string& message) {
  const auto r = test::run_cli(args, true);
  EXPECT_NE(r.exit_code, 0) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
}

TEST(CliArguments, MalformedNumbersAreRefusedNamingOptionAndValue) {
  Fixture f;
  expect_refused("replay --package " + f.pkg + " --warmup-strides -1",
                 "--warmup-strides: expected a count (0, 1, 2, ...), got '-1'");
  expect_refused("eval --model " + f.model + " --phase 0.3 --speed ''",
                 "--speed: expected a finite number, got ''");
  expect_refused("eval --model " + f.model + " --phase 0.3 --activity sit_stand --knee-velocity nan",
                 "--knee-velocity: expected a finite number, got 'nan'");
  expect_refused("eval --model " + f.model + " --phase 0.3 --incline inf",
                 "--incline: expected a finite number, got 'inf'");
  expect_refused("eval --model " + f.model + " --phase 1e-400",
                 "--phase: expected a number a double can hold");
  expect_refused("export --model " + f.model + " --out " + f.pkg + " --mass 1e999",
                 "--mass: expected a number a double can hold");
  expect_refused("replay --package " + f.pkg + " --trace-out x.csv --trace-task 1.0,0,5",
                 "--trace-task: value: expected SPEED_MPS,INCLINE_DEG (e.g. 1.0,0), got '1.0,0,5'");
  expect_refused("replay --package " + f.pkg + " --trace-out x.csv --trace-task 1.0,",
                 "got '1.0,'");
  // Well-formed values still work.
  EXPECT_EQ(test::run_cli("eval --model " + f.model + " --phase 0.3 --speed 1.2 --incline -5").exit_code,
            0);
}

// What `profile set` prints when the sit-stand link moves a value, word for word as a clinician
// reads it (the command line's output is kept byte for byte across refactorings).
TEST(CliArguments, ProfileSetSaysWhatTheSitStandLinkDid) {
  TempDir dir;
  const std::string path = (dir / "p.json").string(), file = shell_quoted(path);
  const std::string wrote = "wrote " + path + "\n";
  ASSERT_EQ(test::run_cli("profile new " + file, true).exit_code, 0);
  EXPECT_EQ(
      test::run_cli("profile set " + file + " sit_to_stand_pct=20").output,
      "sit_to_stand_pct = 20 (stand_to_sit_pct follows it: split_sit_stand is off)\n" + wrote);
  EXPECT_EQ(test::run_cli("profile set " + file + " push_off_pct=5").output,
            "push_off_pct = 5\n" + wrote);
  ASSERT_EQ(test::run_cli("profile set " + file + " split_sit_stand=on stand_to_sit_pct=-5", true)
                .exit_code,
            0);
  EXPECT_EQ(test::run_cli("profile set " + file + " split_sit_stand=off").output,
            "split_sit_stand = off (stand_to_sit_pct now follows sit_to_stand_pct = 20)\n" + wrote);
  expect_refused("profile set " + file + " stand_to_sit_pct=7.5",
                 "set: stand_to_sit_pct = 7.5 differs from sit_to_stand_pct = 20 while "
                 "split_sit_stand is off: set split_sit_stand=on first");
}

}  // namespace
}  // namespace legtune
