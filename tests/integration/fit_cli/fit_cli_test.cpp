#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "legtune/fit/stance_settings.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CliRun {
  int code;
  std::string out;  ///< stdout and stderr together
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(LEGTUNE_CLI_PATH) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

json json_of(const std::string& text) {
  // The JSON starts at the first '{' (a note on stderr may precede it).
  return json::parse(text.substr(text.find('{')));
}

class FitCli : public ::testing::Test {
 protected:
  static fs::path dir() {
    static const fs::path d = [] {
      fs::path p = fs::temp_directory_path() / ("legtune_fit_cli_" + std::to_string(::getpid()));
      fs::create_directories(p);
      return p;
    }();
    return d;
  }
  static fs::path model() {
    static const fs::path m = [] {
      const fs::path out = dir() / "model.json";
      const fs::path profile = dir() / "profile.json";
      // A real profile: the fit applies it through a tuning session.
      const CliRun made = run("profile new " + profile.string() + " --preset baseline --name \"clinic A\"");
      EXPECT_EQ(made.code, 0) << made.out;
      // +10 %: a change every ankle task still meets within its limit (from +15 %, realized at
      // level, the −10° ankle fits leave out three subjects and are bridged; docs/tuning.md).
      EXPECT_EQ(run("profile set " + profile.string() + " push_off_pct=10").code, 0);
      const CliRun r = run("fit --data synthetic --profile " + profile.string() + " --out " +
                           out.string() + " --report " + (dir() / "report.json").string());
      EXPECT_EQ(r.code, 0) << r.out;
      return out;
    }();
    return m;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), {}};
  }
};

TEST_F(FitCli, FitWritesModelAndReportWithTheIssueFields) {
  (void)model();  // runs the fit once
  const json report = json::parse(read(dir() / "report.json"));
  ASSERT_EQ(report["stance"].size(), 30u);
  for (const auto& row : report["stance"]) {
    for (const char* k : {"joint", "speed_mps", "incline_deg", "status", "excluded", "vaf",
                          "rmse_Nm_kg", "normalized_error_pct", "iterations"}) {
      EXPECT_TRUE(row.contains(k)) << k;
    }
    EXPECT_FALSE(row["excluded"].get<bool>());
  }
  for (const char* j : {"knee", "ankle"}) {
    // Sample VAF over all pooled strides includes the subject-to-subject scatter no shared model
    // follows (the synthetic knee moment carries large task-specific individuality); the
    // reference VAF is what acceptance uses (docs/fitting.md).
    EXPECT_GT(report["vaf"][j].get<double>(), 0.75);
    EXPECT_GT(report["reference_vaf"][j].get<double>(), 0.98);
    EXPECT_LT(report["kinematic"][j]["loto_rmse_deg"].get<double>(), 3.0);
    EXPECT_TRUE(report["kinematic"][j].contains("rmse_deg"));
    EXPECT_TRUE(report["kinematic"][j].contains("vaf"));
    EXPECT_GT(report["sit_stand"]["vaf"][j].get<double>(), 0.9);
  }
  EXPECT_GT(report["fit_ms"].get<double>(), 0.0);
  const json m = json::parse(read(model()));
  EXPECT_EQ(m["format"], "legtune-model");
  EXPECT_EQ(m["version"], 2);
  EXPECT_EQ(m["model"]["activities"], json({{"walking", true}, {"sit_stand", true}}));
  EXPECT_EQ(m["profile"]["name"], "clinic A");
  EXPECT_EQ(m["profile"]["parameters"]["push_off_pct"], 10.0);
  // What the push-off realized at level, from the model itself (tuning/realized.hpp).
  EXPECT_NEAR(report["realized"]["level"]["push_off_pct"].get<double>(), 10.0, 2.0);
  EXPECT_EQ(report["realized"]["walking"].size(), 15u);
  EXPECT_EQ(report["tuning"]["regenerated"], json::array({"ankle stance"}));
  EXPECT_EQ(report["tuning"]["carried"].size(), 15u);
  EXPECT_EQ(m["model"]["stance"]["knee"]["basis"], "shifted_legendre_on_stance_fraction");
  EXPECT_TRUE(m.contains("checksum_fnv1a64"));
  EXPECT_TRUE(m.contains("created_utc"));
  EXPECT_TRUE(m["settings"]["stance"].contains("knee"));
}

TEST_F(FitCli, EvalRoundTripPrintsTheImpedanceAndSwingAngle) {
  const CliRun r = run("eval --model " + model().string() + " --speed 1.0 --incline 0 --phase 0.2");
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json_of(r.out);
  EXPECT_FALSE(j["task_clamped"].get<bool>());
  for (const char* joint : {"knee", "ankle"}) {
    for (const char* k : {"stiffness_Nm_per_rad_kg", "damping_Nms_per_rad_kg", "equilibrium_deg",
                          "swing_angle_deg"}) {
      EXPECT_TRUE(j[joint].contains(k)) << joint << " " << k;
    }
    EXPECT_GT(j[joint]["stiffness_Nm_per_rad_kg"].get<double>(), 0.0);
  }
  // Knee stiffness at heel strike holds the default heel-strike floor (level 1.0; the floor acts
  // over loading response, so the fit need not sit on it at x = 0 itself).
  const CliRun hs = run("eval --model " + model().string() + " --speed 1.0 --incline 0 --phase 0");
  EXPECT_GE(
      json_of(hs.out)["knee"]["stiffness_Nm_per_rad_kg"].get<double>(),
      legtune::fit::default_knee_stance_bounds().stiffness_min_heel_strike_Nm_per_rad_kg - 1e-6);
  // Peak swing flexion of the level task is a knee swing angle of ~60°.
  const CliRun sw =
      run("eval --model " + model().string() + " --speed 1.0 --incline 0 --phase 0.72");
  EXPECT_NEAR(json_of(sw.out)["knee"]["swing_angle_deg"].get<double>(), 60.0, 8.0);
  const CliRun ss = run("eval --model " + model().string() +
                        " --activity sit_stand --phase 0.5 --knee-velocity 40");
  ASSERT_EQ(ss.code, 0) << ss.out;
  EXPECT_GT(json_of(ss.out)["knee"]["stiffness_Nm_per_rad_kg"].get<double>(), 0.0);
}

TEST_F(FitCli, TaskOutsideTheRangeIsClampedAndSaidSo) {
  const CliRun r =
      run("eval --model " + model().string() + " --speed 2.0 --incline -15 --phase 0.3");
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json_of(r.out);
  EXPECT_TRUE(j["task_clamped"].get<bool>());
  EXPECT_DOUBLE_EQ(j["evaluated_speed_mps"].get<double>(), 1.2);
  EXPECT_DOUBLE_EQ(j["evaluated_incline_deg"].get<double>(), -10.0);
  EXPECT_NE(r.out.find("outside the trained range"), std::string::npos);
  const CliRun edge =
      run("eval --model " + model().string() + " --speed 1.2 --incline -10 --phase 0.3");
  EXPECT_EQ(json_of(edge.out)["knee"], j["knee"]);
}

TEST_F(FitCli, BadInputsFailWithClearErrors) {
  const std::string m = model().string();
  auto expect_fail = [](const CliRun& r, const std::string& needle) {
    EXPECT_NE(r.code, 0) << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
  };
  expect_fail(run("eval --model " + m + " --phase 1.0"), "--phase = 1 is outside [0, 1)");
  expect_fail(run("eval --model " + m + " --phase -0.1"), "outside [0, 1)");
  expect_fail(run("eval --model " + (dir() / "missing.json").string() + " --phase 0.1"),
              "missing.json: cannot read model file: No such file or directory");
  const std::string text = read(model());
  auto write = [](const fs::path& p, const std::string& s) { std::ofstream(p) << s; };
  write(dir() / "corrupt.json", text.substr(0, text.size() / 3));
  expect_fail(run("eval --model " + (dir() / "corrupt.json").string() + " --phase 0.1"),
              "corrupt.json: not valid JSON at byte");
  json j = json::parse(text);
  j["model"]["stance"]["ankle"]["damping_Nms_per_rad_kg"][3] = 0.5;
  write(dir() / "altered.json", j.dump(2));
  expect_fail(run("eval --model " + (dir() / "altered.json").string() + " --phase 0.1"),
              "checksum mismatch");
  j = json::parse(text);
  j["version"] = 7;
  write(dir() / "future.json", j.dump(2));
  expect_fail(run("eval --model " + (dir() / "future.json").string() + " --phase 0.1"),
              "version = 7 is not supported");
  expect_fail(run("eval --model " + m + " --phase 0.1 --activity run"), "walk or sit_stand");
  // A failed fit writes nothing.
  const fs::path out = dir() / "never.json";
  expect_fail(run("fit --data " + (dir() / "no-such-data.mat").string() + " --out " + out.string()),
              "error");
  EXPECT_FALSE(fs::exists(out));
  write(dir() / "bad-profile.json", "{not json");
  expect_fail(
      run("fit --profile " + (dir() / "bad-profile.json").string() + " --out " + out.string()),
      "not valid JSON");
  EXPECT_FALSE(fs::exists(out));
  expect_fail(run("fit --training one_subject --out " + out.string()), "needs --subject");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
