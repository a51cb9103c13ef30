// End-to-end: the built `legtune` program on files written by the library.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "loader_test_support.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/data/csv_format.hpp"
#include "legtune/data/reznick_mat.hpp"

namespace legtune::data {
namespace {

class DataCli : public test::ScratchDir {
 protected:
  /// Runs `legtune ARGS`, stdout to out.txt and stderr to err.txt; returns the exit status.
  int run(const std::string& args) {
    const std::string cmd = std::string(LEGTUNE_CLI_PATH) + " " + args + " >" +
                            path("out.txt").string() + " 2>" + path("err.txt").string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out() { return read_file(path("out.txt")); }
  std::string err() { return read_file(path("err.txt")); }
};

TEST_F(DataCli, InfoJsonOnACsvFile) {
  const auto csv = path("small.csv");
  write_csv(test::small_population(2, 3), csv);
  ASSERT_EQ(run("data info --json --data " + csv.string()), 0) << err();
  const auto j = nlohmann::json::parse(out());
  EXPECT_EQ(j["source"], csv.string());
  EXPECT_FALSE(j["synthetic"].get<bool>());
  EXPECT_EQ(j["subjects"].size(), 2u);
  EXPECT_EQ(j["walking_task_count"], 15);
  EXPECT_EQ(j["tasks"].size(), 17u);
  EXPECT_TRUE(j["missing_channels"].empty());
}

TEST_F(DataCli, InfoReportsMissingChannelsOfAMatFile) {
  Dataset d = test::small_population(1, 2);
  std::vector<Trial> trials = d.trials();
  for (Trial& t : trials) t.channels[index_of(Channel::kVerticalGrf)].resize(150, 0);
  const Dataset no_force(d.subjects(), std::move(trials), "test", false);
  const auto mat = path("noforce.mat");
  write_reznick_mat(no_force, mat, MatVersion::kV73);
  ASSERT_EQ(run("data info --json --data " + mat.string()), 0) << err();
  const auto j = nlohmann::json::parse(out());
  EXPECT_EQ(j["missing_channels"], nlohmann::json::array({"vertical_grf"}));
}

TEST_F(DataCli, ExportCsvFromMatEqualsTheLibraryConversion) {
  const auto mat = path("Normalized.mat");
  write_reznick_mat(test::small_population(1, 2), mat, MatVersion::kV5);
  const auto csv = path("out.csv");
  ASSERT_EQ(run("data export-csv --data " + mat.string() + " --out " + csv.string()), 0) << err();
  EXPECT_TRUE(read_file(csv) == to_csv(read_reznick_mat(mat)));  // (no 100 kB diff on failure)
}

TEST_F(DataCli, ExportCsvRoundTripsACsv) {
  const auto in = path("in.csv");
  write_csv(test::small_population(1, 2), in);
  const auto out_csv = path("again.csv");
  ASSERT_EQ(run("data export-csv --data " + in.string() + " --out " + out_csv.string()), 0)
      << err();
  // Degrees → radians → degrees may move the last digit: compare numbers, not text.
  const auto a = test::split_lines(read_file(in)), b = test::split_lines(read_file(out_csv));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t l = 0; l < a.size(); ++l) {
    const auto fa = test::split_fields(a[l]), fb = test::split_fields(b[l]);
    ASSERT_EQ(fa.size(), fb.size());
    for (std::size_t c = 0; c < fa.size(); ++c) {
      if (fa[c] == fb[c]) continue;
      const double x = std::stod(fa[c]), y = std::stod(fb[c]);
      ASSERT_LE(std::abs(x - y), 1e-14 * std::abs(x)) << "line " << l + 1 << " column " << c;
    }
  }
}

TEST_F(DataCli, BadInputExitsNonZeroAndWritesNothing) {
  const std::string good = to_csv(test::tiny_population());
  const auto bad = path("bad.csv");
  write_file_atomically(bad, test::with_field(good, 7, 9, "nan"));
  const auto target = path("target.csv");
  EXPECT_NE(run("data export-csv --data " + bad.string() + " --out " + target.string()), 0);
  EXPECT_FALSE(std::filesystem::exists(target));
  EXPECT_NE(err().find(bad.string() + ":7"), std::string::npos) << err();
  EXPECT_NE(err().find("knee_angle_deg"), std::string::npos) << err();
  // An existing target survives a failed export untouched, and no temporary is left behind.
  write_file_atomically(target, "previous content\n");
  EXPECT_NE(run("data export-csv --data " + bad.string() + " --out " + target.string()), 0);
  EXPECT_EQ(read_file(target), "previous content\n");
  EXPECT_NE(run("data info --data " + path("missing.mat").string()), 0);
  EXPECT_NE(err().find("no such file"), std::string::npos) << err();
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 4u);  // bad.csv, target.csv, out.txt, err.txt
}

TEST_F(DataCli, UnwritableTargetFails) {
  const auto in = path("in.csv");
  write_csv(test::tiny_population(), in);
  EXPECT_NE(run("data export-csv --data " + in.string() + " --out /nonexistent/dir/x.csv"), 0);
  EXPECT_NE(err().find("/nonexistent/dir/x.csv"), std::string::npos) << err();
}

TEST_F(DataCli, MatSignsOptionIsApplied) {
  const auto mat = path("n.mat");
  write_reznick_mat(test::small_population(1, 2), mat, MatVersion::kV5,
                    MatSignConvention::kNegateKneeAngleAndMoment);
  ASSERT_EQ(run("data info --json --data " + mat.string()), 0) << err();
  EXPECT_NE(out().find("peak swing knee flexion is negative"), std::string::npos);
  ASSERT_EQ(run("data info --json --mat-signs negate-knee-angle-moment --data " + mat.string()), 0)
      << err();
  EXPECT_EQ(out().find("look flipped"), std::string::npos) << out();
  EXPECT_NE(run("data info --mat-signs sideways --data " + mat.string()), 0);
}

}  // namespace
}  // namespace legtune::data
