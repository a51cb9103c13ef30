// The loaders refuse physiologically impossible data (a corrupt or mis-scaled file) with the file,
// trial, channel, stride, value and bound; the ranges are settable.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <random>
#include <string>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/csv_format.hpp"
#include "legtune/data/reznick_mat.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"
#include "unit/data/loader_test_support.hpp"

namespace legtune::data {
namespace {

using test::TempDir;

using test::error_of;

/// The tiny population with one sample of `channel` (stride 2, phase point 10) set to `value`
/// (SI), or subject 0's mass set to `mass_kg`.
Dataset with_value(Channel channel, double value, double mass_kg = 0.0) {
  const Dataset base = test::tiny_population();
  std::vector<Subject> subjects = base.subjects();
  std::vector<Trial> trials = base.trials();
  trials[0].channels[index_of(channel)](10, 1) = value;
  if (mass_kg > 0) subjects[0].mass_kg = mass_kg;
  return Dataset(subjects, trials, "edited", false);
}

TEST(Plausibility, CsvValuesOutsideThePhysiologicalRangesAreRefused) {
  TempDir dir;
  const auto file = dir / "data.csv";
  write_csv(with_value(Channel::kHipAngle, 1e300), file);
  const std::string e = error_of([&] { read_csv(file); });
  EXPECT_NE(e.find(file.string() + ": AB01"), std::string::npos) << e;
  EXPECT_NE(e.find("hip_angle = "), std::string::npos) << e;
  EXPECT_NE(e.find("at stride 2, phase point 10 is outside [-180, 180] deg"), std::string::npos)
      << e;
  EXPECT_NE(e.find("plausibility.angle_abs_max_deg"), std::string::npos) << e;

  write_csv(with_value(Channel::kAnkleMoment, -25.0), file);
  EXPECT_NE(error_of([&] { read_csv(file); })
                .find("ankle_moment = -25 N*m/kg at stride 2, phase point 10 is outside [-10, 10]"),
            std::string::npos);
  write_csv(with_value(Channel::kVerticalGrf, 7.0), file);
  EXPECT_NE(error_of([&] { read_csv(file); }).find("vertical_grf = 7 BW"), std::string::npos);
  write_csv(with_value(Channel::kKneeAngle, 0.5, 400.0), file);
  const std::string mass = error_of([&] { read_csv(file); });
  EXPECT_NE(mass.find("mass_kg: expected a body mass in [20, 300] kg"), std::string::npos) << mass;
  EXPECT_NE(mass.find("plausibility.mass_max_kg"), std::string::npos) << mass;
  EXPECT_NE(mass.find("'400'"), std::string::npos) << mass;
}

// The CSV's mass column has no bound of its own: the plausibility setting is the only one.
TEST(Plausibility, CsvMassRangeIsTheSetting) {
  TempDir dir;
  const auto file = dir / "data.csv";
  write_csv(with_value(Channel::kKneeAngle, 0.5, 550.0), file);
  EXPECT_THROW(read_csv(file), Error);
  LoadSettings heavy;
  heavy.plausibility.mass_max_kg = 600.0;
  EXPECT_DOUBLE_EQ(read_csv(file, heavy).subjects()[0].mass_kg, 550.0);
  write_csv(with_value(Channel::kKneeAngle, 0.5, 25.0), file);
  EXPECT_NO_THROW(read_csv(file));
  LoadSettings light;
  light.plausibility.mass_min_kg = 30.0;
  EXPECT_NE(error_of([&] { read_csv(file, light); }).find("[30, 300] kg"), std::string::npos);
}

TEST(Plausibility, TheRangesAreSettings) {
  TempDir dir;
  const auto file = dir / "data.csv";
  write_csv(with_value(Channel::kKneeMoment, 12.0), file);
  EXPECT_THROW(read_csv(file), Error);
  LoadSettings wide;
  wide.plausibility.moment_abs_max_Nm_per_kg = 20.0;
  EXPECT_NO_THROW(read_csv(file, wide));
  LoadSettings narrow;
  narrow.plausibility.angle_abs_max_deg = 5.0;  // the tiny population's knee flexes past 5 deg
  EXPECT_NE(error_of([&] { read_csv(file, narrow); }).find("outside [-5, 5] deg"),
            std::string::npos);
  LoadSettings empty;
  empty.plausibility.mass_min_kg = 400.0;
  EXPECT_NE(error_of([&] { validate(empty); }).find("plausibility.mass_min_kg"), std::string::npos);
}

TEST(Plausibility, MatValuesOutsideTheRangesAreRefused) {
  TempDir dir;
  const auto file = dir / "Normalized.mat";
  write_reznick_mat(with_value(Channel::kHipAngle, deg_to_rad(2e64)), file, MatVersion::kV5);
  const std::string e = error_of([&] { read_reznick_mat(file); });
  EXPECT_NE(e.find("hip_angle = 2e+64 deg"), std::string::npos) << e;
  EXPECT_NE(e.find("is outside [-180, 180] deg"), std::string::npos) << e;
}

/// Loads `file` in a child process so that a hang inside matio cannot hang the test: 0 loaded
/// with plausible angles, 1 refused with an Error, 2 loaded implausible values, -1 killed after
/// `seconds` (or crashed).
int load_in_child(const std::filesystem::path& file, int seconds) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::alarm(static_cast<unsigned>(seconds));
    try {
      const Dataset d = read_reznick_mat(file);
      for (const Trial& t : d.trials()) {
        for (Channel c : kAllChannels) {
          if (t.has(c) && is_angle(c) && !(t.channels[index_of(c)].cwiseAbs().maxCoeff() <= kPi))
            ::_exit(2);
        }
      }
      ::_exit(0);
    } catch (const Error&) {
      ::_exit(1);
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Flipped bytes in a MAT file's compressed data: every load that ends either fails with an Error
// or gives only plausible values (the file that once loaded with hip angles of 2e64 deg can no
// longer). Each load runs in a child cut off after 5 s: matio once allocated without bound on a
// corrupted struct element count (now refused by the structure check, data/mat_v5_check), and a
// regression of that must fail here, not hang the test.
TEST(Plausibility, CorruptedMatFilesNeverLoadImplausibleValues) {
  TempDir dir;
  const auto clean = dir / "clean.mat";
  write_reznick_mat(test::tiny_population(), clean, MatVersion::kV5);
  const std::string bytes = read_file(clean);
  std::mt19937 rng(2026);
  int outcomes[4] = {0, 0, 0, 0};  // loaded, refused, implausible, cut off
  for (int trial = 0; trial < 40; ++trial) {
    std::string bad = bytes;
    std::uniform_int_distribution<std::size_t> at(200, bad.size() - 1);
    for (int k = 0; k < 100; ++k) bad[at(rng)] = static_cast<char>(rng());
    const auto file = dir / "bad.mat";
    write_file_atomically(file, bad);
    const int r = load_in_child(file, 5);
    outcomes[r < 0 ? 3 : r] += 1;
    EXPECT_NE(r, 2) << "trial " << trial << " loaded implausible angles";
  }
  std::printf("[ corrupted MAT ] 40 files: %d loaded plausibly, %d refused, %d cut off in matio\n",
              outcomes[0], outcomes[1], outcomes[3]);
  EXPECT_GT(outcomes[1], 0);
  EXPECT_EQ(outcomes[3], 0) << "a load was cut off (hang or unbounded allocation in matio)";
}

}  // namespace
}  // namespace legtune::data
