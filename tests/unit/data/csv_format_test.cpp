#include "legtune/data/csv_format.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "loader_test_support.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"

namespace legtune::data {
namespace {

using test::expect_error;
using test::field_of;
using test::with_field;

enum Col : std::size_t {
  kSubject,
  kMass,
  kActivity,
  kSpeed,
  kIncline,
  kStride,
  kDuration,
  kPhase,
  kHipAngle,
  kKneeAngle,
  kAnkleAngle,
  kThighAngle,
  kHipMoment,
  kKneeMoment,
  kAnkleMoment,
  kGrf
};

void expect_same_data(const Dataset& a, const Dataset& b, double rel_tol) {
  ASSERT_EQ(a.subjects().size(), b.subjects().size());
  for (std::size_t s = 0; s < a.subjects().size(); ++s) {
    EXPECT_EQ(a.subjects()[s].id, b.subjects()[s].id);
    EXPECT_EQ(a.subjects()[s].mass_kg, b.subjects()[s].mass_kg);
  }
  ASSERT_EQ(a.tasks(), b.tasks());
  for (std::size_t s = 0; s < a.subjects().size(); ++s) {
    for (const Task& task : a.tasks()) {
      const Trial* ta = a.find(s, task);
      const Trial* tb = b.find(s, task);
      ASSERT_EQ(ta == nullptr, tb == nullptr);
      if (ta == nullptr) continue;
      ASSERT_EQ(ta->stride_count(), tb->stride_count()) << describe(task);
      for (Channel c : kAllChannels) {
        ASSERT_EQ(ta->has(c), tb->has(c)) << to_string(c);
        if (!ta->has(c)) continue;
        const auto& x = ta->channel(c);
        const auto& y = tb->channel(c);
        const double worst = ((x - y).array().abs() / x.array().abs().max(1e-300)).maxCoeff();
        EXPECT_LE(worst, rel_tol) << to_string(c) << " " << describe(task);
      }
    }
  }
}

class CsvTest : public test::ScratchDir {};

TEST_F(CsvTest, RoundTripPreservesValuesDurationsAndToeOff) {
  const Dataset original = test::small_population();
  const auto file = path("population.csv");
  write_csv(original, file);
  const Dataset back = read_csv(file);
  expect_same_data(original, back, 1e-12);
  for (std::size_t i = 0; i < original.trials().size(); ++i) {
    const Trial& a = original.trials()[i];
    const Trial* b = back.find(a.subject, a.task);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(a.stride_duration_s, b->stride_duration_s) << describe(a.task);
    for (Eigen::Index j = 0; j < a.toe_off_phase.size(); ++j) {
      if (std::isnan(a.toe_off_phase[j])) {
        EXPECT_TRUE(std::isnan(b->toe_off_phase[j]));
      } else {
        EXPECT_EQ(a.toe_off_phase[j], b->toe_off_phase[j]) << describe(a.task);
      }
    }
  }
  EXPECT_TRUE(back.missing_channels().empty());
  EXPECT_FALSE(back.synthetic());
  EXPECT_EQ(back.source(), file.string());
}

TEST_F(CsvTest, WritesDegreesAndEmptySpeedForSitStand) {
  const Dataset d = test::tiny_population();
  const std::string text = to_csv(d);
  EXPECT_EQ(test::split_lines(text).front(), csv_header());
  const Trial& walk = d.trials().front();
  EXPECT_DOUBLE_EQ(std::stod(field_of(text, 2, kKneeAngle)),
                   rad_to_deg(walk.channel(Channel::kKneeAngle)(0, 0)));
  const std::size_t sit_line = 2 + kPhasePoints * walk.stride_count();
  EXPECT_EQ(field_of(text, sit_line, kActivity), "sit_to_stand");
  EXPECT_EQ(field_of(text, sit_line, kSpeed), "");
  EXPECT_EQ(field_of(text, sit_line, kIncline), "");
}

TEST_F(CsvTest, WholeEmptyColumnIsAMissingChannel) {
  std::string text = to_csv(test::tiny_population());
  const auto lines = test::split_lines(text).size();
  for (std::size_t l = 2; l <= lines; ++l) text = with_field(text, l, kThighAngle, "");
  const Dataset d = parse_csv(text, "nothigh.csv");
  ASSERT_EQ(d.missing_channels().size(), 1u);
  EXPECT_EQ(d.missing_channels()[0], Channel::kThighAngle);
  EXPECT_FALSE(d.trials()[0].has(Channel::kThighAngle));
  EXPECT_TRUE(d.trials()[0].has(Channel::kKneeAngle));
}

TEST_F(CsvTest, EmptyDurationAndForceAreEstimatedWithNotes) {
  const Dataset tiny = test::tiny_population();
  std::string text = to_csv(tiny);
  const std::size_t walk_rows = kPhasePoints * tiny.trials()[0].stride_count();
  for (std::size_t l = 2; l < 2 + walk_rows; ++l) {
    text = with_field(with_field(text, l, kDuration, ""), l, kGrf, "");
  }
  const Dataset d = parse_csv(text, "noforce.csv");
  const Trial& walk = *d.find(0, walking_task(1.0, 0.0));
  EXPECT_FALSE(walk.has(Channel::kVerticalGrf));
  for (Eigen::Index j = 0; j < walk.toe_off_phase.size(); ++j) {
    EXPECT_DOUBLE_EQ(walk.stride_duration_s[j], estimated_stride_duration_s(1.0));
    EXPECT_DOUBLE_EQ(walk.toe_off_phase[j], estimated_toe_off_phase(1.0));
  }
  // The sit-stand trials kept their force and durations.
  EXPECT_TRUE(d.find(0, sit_stand_task(Activity::kSitToStand))->has(Channel::kVerticalGrf));
  EXPECT_EQ(d.partially_missing_channels(), std::vector<Channel>{Channel::kVerticalGrf});
  std::string notes;
  for (const auto& n : d.notes()) notes += n + "\n";
  EXPECT_NE(notes.find("stride durations were empty"), std::string::npos) << notes;
  EXPECT_NE(notes.find("toe-off phase estimated"), std::string::npos) << notes;
}

/// A CSV of one walking stride of an analytic knee curve at the given phases.
std::string analytic_stride_csv(const std::vector<double>& phases, double (*knee_deg)(double),
                                const std::string& activity = "walk") {
  std::string text = csv_header() + "\n";
  const bool walk = activity == "walk";
  for (double s : phases) {
    text += "AB01,70," + activity + (walk ? ",1,0" : ",,") + ",1,1.1," + format_number(s) + ",10," +
            format_number(knee_deg(s)) + ",5,20,0.1,0.2,0.3,1\n";
  }
  return text;
}

double smooth_knee_deg(double s) {
  return 30 + 25 * std::sin(2 * kPi * s) + 8 * std::cos(4 * kPi * s - 0.3);
}

TEST_F(CsvTest, OffGridStrideIsResampledToTheAnalyticCurve) {
  std::vector<double> phases;
  for (int i = 0; i < 47; ++i) phases.push_back(0.013 + i / 47.0 + 0.004 * std::sin(i));
  const Dataset d = parse_csv(analytic_stride_csv(phases, smooth_knee_deg), "analytic.csv");
  const auto& knee = d.trials()[0].channel(Channel::kKneeAngle);
  double worst = 0;
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    worst = std::max(worst, std::abs(knee(static_cast<Eigen::Index>(k), 0) -
                                     deg_to_rad(smooth_knee_deg(phase_at(k)))));
  }
  EXPECT_LT(worst, deg_to_rad(0.002));  // measured 3e-4 deg; linear interpolation: 0.15 deg
  bool noted = false;
  for (const auto& n : d.notes()) noted = noted || n.find("resampled") != std::string::npos;
  EXPECT_TRUE(noted);
}

double cubic_knee_deg(double s) {
  return 90 - 120 * s * s + 40 * s * s * s;
}

TEST_F(CsvTest, OffGridSitStandUsesTheNonPeriodicSpline) {
  std::vector<double> phases;
  for (int i = 0; i < 60; ++i) phases.push_back(i / 60.0 + (i > 0 ? 0.002 * std::cos(i) : 0.0));
  phases.push_back(0.9995);
  const Dataset d =
      parse_csv(analytic_stride_csv(phases, cubic_knee_deg, "sit_to_stand"), "rise.csv");
  const auto& knee = d.trials()[0].channel(Channel::kKneeAngle);
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    // Not-a-knot reproduces a cubic exactly (to rounding): the ends are not bent towards zero
    // curvature as a natural spline would, nor wrapped as a periodic one would.
    EXPECT_NEAR(knee(static_cast<Eigen::Index>(k), 0), deg_to_rad(cubic_knee_deg(phase_at(k))),
                1e-10);
  }
}

// ---- Bad input: every error names the file, the line and the column ---------------------------

class CsvBadInput : public ::testing::Test {
 protected:
  std::size_t walk_rows() const { return kPhasePoints * tiny_.trials()[0].stride_count(); }
  Dataset tiny_ = test::tiny_population();
  std::string good_ = to_csv(tiny_);
};

void expect_csv_error(const std::string& text, std::initializer_list<std::string_view> parts) {
  expect_error([&] { parse_csv(text, "bad.csv"); }, parts);
}

/// A hostile file's text reaches the terminal only escaped and cut: a terminal escape in a field
/// or the header, and a megabyte header line, give a short message without control characters.
TEST_F(CsvBadInput, MessagesEscapeControlCharactersAndAreCapped) {
  const std::string escape = "\x1b]0;pwned\x07\x1b[2J";
  for (const std::string& text :
       {with_field(good_, 2, kKneeAngle, escape),
        escape + good_.substr(good_.find('\n')),
        std::string(1 << 20, 'h') + good_.substr(good_.find('\n'))}) {
    std::string message;
    try {
      parse_csv(text, "bad.csv");
    } catch (const Error& e) {
      message = e.what();
    }
    ASSERT_FALSE(message.empty());
    EXPECT_EQ(message.find('\x1b'), std::string::npos) << message;
    EXPECT_EQ(message.find('\x07'), std::string::npos) << message;
    EXPECT_LT(message.size(), 1000u) << message.substr(0, 200);
  }
}

TEST_F(CsvBadInput, MissingFile) {
  expect_error([] { read_csv("/nonexistent/legtune/data.csv"); },
               {"/nonexistent/legtune/data.csv", "No such file or directory"});
}

TEST_F(CsvBadInput, WrongHeader) {
  auto lines = test::split_lines(good_);
  lines[0].replace(lines[0].find(",phase,"), 7, ",phi,");
  expect_csv_error(test::join_lines(lines),
                   {"bad.csv:1", "header", "column 8", "'phase'", "'phi'"});
  expect_csv_error("", {"bad.csv:1", "header", "empty file"});
}

TEST_F(CsvBadInput, WrongColumnCount) {
  auto lines = test::split_lines(good_);
  lines[4] += ",7";
  expect_csv_error(test::join_lines(lines), {"bad.csv:5", "row", "16 comma-separated", "got 17"});
}

TEST_F(CsvBadInput, NotANumber) {
  expect_csv_error(with_field(good_, 10, kKneeAngle, "abc"),
                   {"bad.csv:10", "knee_angle_deg", "expected a number", "'abc'"});
}

TEST_F(CsvBadInput, NanAndInf) {
  expect_csv_error(with_field(good_, 11, kAnkleMoment, "nan"),
                   {"bad.csv:11", "ankle_moment_Nm_kg", "finite"});
  expect_csv_error(with_field(good_, 12, kGrf, "-inf"),
                   {"bad.csv:12", "vertical_grf_bw", "finite"});
}

TEST_F(CsvBadInput, UnknownActivity) {
  expect_csv_error(with_field(good_, 2, kActivity, "run"),
                   {"bad.csv:2", "activity", "walk, sit_to_stand or stand_to_sit", "'run'"});
}

TEST_F(CsvBadInput, NonIncreasingPhase) {
  const double prev = std::stod(field_of(good_, 9, kPhase));
  expect_csv_error(with_field(good_, 10, kPhase, format_number(prev - 0.001)),
                   {"bad.csv:10", "phase", "strictly increasing"});
  // A repeated phase is not increasing either.
  expect_csv_error(with_field(good_, 10, kPhase, field_of(good_, 9, kPhase)),
                   {"bad.csv:10", "phase", "strictly increasing"});
}

TEST_F(CsvBadInput, PhaseOutsideUnitInterval) {
  expect_csv_error(with_field(good_, 151, kPhase, "1"), {"bad.csv:151", "phase", "[0, 1)"});
  expect_csv_error(with_field(good_, 2, kPhase, "-0.01"), {"bad.csv:2", "phase", "[0, 1)"});
}

TEST_F(CsvBadInput, DuplicateStride) {
  auto lines = test::split_lines(good_);
  const std::size_t first_row = lines.size() + 1;
  for (std::size_t l = 2; l < 2 + kPhasePoints; ++l) lines.push_back(lines[l - 1]);
  expect_csv_error(test::join_lines(lines),
                   {"bad.csv:" + std::to_string(first_row), "stride", "duplicate", "lines 2"});
}

TEST_F(CsvBadInput, TooFewSamples) {
  std::vector<double> phases;
  for (int i = 0; i < 12; ++i) phases.push_back(i / 12.0);
  expect_csv_error(analytic_stride_csv(phases, smooth_knee_deg),
                   {"bad.csv:2-13", "phase", "at least 20", "got 12"});
}

TEST_F(CsvBadInput, InconsistentMass) {
  expect_csv_error(with_field(good_, 200, kMass, "80"),
                   {"bad.csv:200", "mass_kg", "one mass per subject", "'80'"});
}

TEST_F(CsvBadInput, SpeedGivenForSitStand) {
  const std::size_t sit = 2 + walk_rows();
  expect_csv_error(with_field(good_, sit, kSpeed, "1"),
                   {"bad.csv:" + std::to_string(sit), "speed_mps", "empty"});
}

TEST_F(CsvBadInput, MissingSpeedForWalking) {
  expect_csv_error(with_field(good_, 2, kSpeed, ""), {"bad.csv:2", "speed_mps", "a number"});
}

TEST_F(CsvBadInput, ColumnEmptyInPartOfAStride) {
  expect_csv_error(
      with_field(good_, 30, kThighAngle, ""),
      {"bad.csv:30", "thigh_angle_deg", "a number like the stride's first row (line 2"});
}

TEST_F(CsvBadInput, DurationChangesWithinAStride) {
  expect_csv_error(with_field(good_, 40, kDuration, "1.5"),
                   {"bad.csv:40", "stride_duration_s", "same value as the stride's first row"});
}

TEST_F(CsvBadInput, SitStandMustCoverThePhaseRange) {
  std::vector<double> phases;
  for (int i = 0; i < 30; ++i) phases.push_back(0.02 + i / 31.0);
  expect_csv_error(analytic_stride_csv(phases, smooth_knee_deg, "sit_to_stand"),
                   {"bad.csv:2-31", "phase", "covering [0, 149/150]"});
}

TEST_F(CsvBadInput, BlankLineInTheMiddle) {
  auto lines = test::split_lines(good_);
  lines.insert(lines.begin() + 5, "");
  expect_csv_error(test::join_lines(lines), {"bad.csv:6", "row", "empty line"});
  // ... but trailing blank lines are fine: the same data as without them.
  expect_same_data(parse_csv(good_ + "\n\n", "ok.csv"), tiny_, 1e-12);
}

TEST_F(CsvBadInput, AcceptsWindowsLineEndings) {
  std::string crlf;
  for (const auto& l : test::split_lines(good_)) crlf += l + "\r\n";
  // The same data as the LF file, every channel, duration and toe-off.
  const Dataset lf = parse_csv(good_, "lf.csv"), windows = parse_csv(crlf, "crlf.csv");
  expect_same_data(windows, lf, 0.0);
  ASSERT_EQ(windows.trials().size(), lf.trials().size());
  for (std::size_t i = 0; i < lf.trials().size(); ++i) {
    EXPECT_EQ(windows.trials()[i].stride_duration_s, lf.trials()[i].stride_duration_s);
    const auto& a = windows.trials()[i].toe_off_phase;
    const auto& b = lf.trials()[i].toe_off_phase;
    ASSERT_EQ(a.size(), b.size());
    for (Eigen::Index j = 0; j < a.size(); ++j) {
      EXPECT_TRUE(a[j] == b[j] || (std::isnan(a[j]) && std::isnan(b[j]))) << i << " " << j;
    }
  }
}


// A file that is not this format is refused at its first line, before the rest is read: a large
// file of NUL bytes used to be read whole (a 900 MB one took 24 s and 3.8 GB).
TEST_F(CsvTest, AFileOfNulBytesIsRefusedAtItsFirstLine) {
  const auto file = path("zeros.csv");
  write_file_atomically(file, std::string(std::size_t{16} << 20, '\0'));
  expect_error([&] { (void)read_csv(file, LoadSettings{}); },
               {file.string() + ":1: header", "a first line longer than 4096 bytes", "\\x00"});
  const auto other = path("other.csv");
  write_file_atomically(other, "time,value\n" + std::string(std::size_t{4} << 20, 'x'));
  expect_error([&] { (void)read_csv(other, LoadSettings{}); },
               {other.string() + ":1: header: column 1", "got 'time'"});
}

}  // namespace
}  // namespace legtune::data
