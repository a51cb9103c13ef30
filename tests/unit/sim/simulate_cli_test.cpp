// `legtune simulate` as pinned: options, the --json keys, the --trace-out columns, --thigh files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/load.hpp"
#include "legtune/sim/simulation.hpp"
#include "sim_packages.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace legtune::sim {
namespace {

struct CliWorld {
  std::filesystem::path dir = test::fresh_sim_dir("cli");
  std::filesystem::path package;
  data::Dataset data = data::load_dataset("synthetic");
  CliWorld() {
    tuning::TuningSession session(data);
    package = test::export_sim_package(session.model(), dir, "baseline");
  }
  ~CliWorld() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
};

const CliWorld& cli_world() {
  static const CliWorld w;
  return w;
}

TEST(SimulateCli, JsonHasThePinnedKeysAndTheTraceThePinnedColumns) {
  test::TempDir tmp;
  const std::string trace = (tmp.path() / "trace.csv").string();
  const test::CommandResult r =
      test::run_cli("simulate --package " + cli_world().package.string() +
                    " --task 1.0,0 --bench both --json --trace-out " + trace);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["tasks"].size(), 1u);
  const nlohmann::json& t = j["tasks"][0];
  EXPECT_EQ(t["speed_mps"], 1.0);
  EXPECT_EQ(t["incline_deg"], 0.0);
  for (const char* key : {"knee_peak_flexion_deg", "knee_peak_flexion_reference_deg",
                          "knee_peak_timing_pct", "knee_rmse_deg", "ankle_rmse_deg",
                          "min_toe_clearance_m", "scuffs", "knee_extension_impact_speed_rad_s",
                          "peak_knee_torque_Nm", "peak_ankle_torque_Nm", "peak_knee_speed_rad_s"})
    EXPECT_TRUE(t["swing"].contains(key)) << key;
  for (const char* key :
       {"knee_loading_flexion_deg", "knee_loading_flexion_reference_deg",
        "knee_loading_flexion_plus20_deg", "peak_knee_torque_Nm", "peak_ankle_torque_Nm"})
    EXPECT_TRUE(t["stance"].contains(key)) << key;
  EXPECT_TRUE(t["flags"].is_array());
  EXPECT_TRUE(j["device"].is_object());
  EXPECT_TRUE(j["sim_ms"].is_number());
  const std::string csv = read_file(trace, FileKind{"trace", 1 << 24});
  EXPECT_EQ(csv.rfind("time_s,thigh_angle_deg,knee_angle_deg,ankle_angle_deg,knee_torque_Nm,"
                      "ankle_torque_Nm,toe_height_m,heel_height_m,phase,mode",
                      0),
            0u);
}

TEST(SimulateCli, AThighFileOfTheMeanStrideGivesTheDataSetsAnswer) {
  // Two strides of the data set's own mean thigh, written as a recording with heel strikes.
  test::TempDir tmp;
  const TaskStride st = mean_task_stride(cli_world().data, walking_task(1.0, 0.0));
  std::string csv = "time_s,thigh_angle_deg,heel_strike\n";
  char line[128];
  const int per_stride = 300;
  for (int i = 0; i <= 2 * per_stride; ++i) {
    const double s = static_cast<double>(i) / per_stride;
    std::snprintf(line, sizeof line, "%.6f,%.6f,%d\n", s * st.period_s,
                  rad_to_deg(st.thigh.value(s)), i % per_stride == 0 ? 1 : 0);
    csv += line;
  }
  const auto file = tmp.path() / "thigh.csv";
  write_file_atomically(file, csv);
  const std::string pkg = cli_world().package.string();
  const test::CommandResult from_file = test::run_cli("simulate --package " + pkg + " --thigh " +
                                                      file.string() + " --bench swing --json");
  const test::CommandResult from_data =
      test::run_cli("simulate --package " + pkg + " --task 1.0,0 --bench swing --json");
  ASSERT_EQ(from_file.exit_code, 0) << from_file.output;
  ASSERT_EQ(from_data.exit_code, 0) << from_data.output;
  const auto a = nlohmann::json::parse(from_file.output)["tasks"][0]["swing"];
  const auto b = nlohmann::json::parse(from_data.output)["tasks"][0]["swing"];
  EXPECT_NEAR(a["knee_peak_flexion_deg"].get<double>(), b["knee_peak_flexion_deg"].get<double>(),
              1.0);
  EXPECT_NEAR(a["min_toe_clearance_m"].get<double>(), b["min_toe_clearance_m"].get<double>(),
              0.003);

  // With a hip_height_m column the hip follows the file: a hip 20 mm higher, held where the foot
  // cannot reach the ground (0.95 m: at toe-off the pitched foot's toe is ~0.9 m below the hip),
  // lifts the toe by exactly 20 mm and changes nothing else (the controller never sees the hip
  // height).
  double clearance[2];
  for (int k = 0; k < 2; ++k) {
    std::string with_hip = "time_s,thigh_angle_deg,hip_height_m,heel_strike\n";
    for (int i = 0; i <= per_stride; ++i) {
      const double s = static_cast<double>(i) / per_stride;
      std::snprintf(line, sizeof line, "%.6f,%.6f,%.4f,%d\n", s * st.period_s,
                    rad_to_deg(st.thigh.value(s)), 0.95 + 0.02 * k, i % per_stride == 0 ? 1 : 0);
      with_hip += line;
    }
    write_file_atomically(file, with_hip);
    const test::CommandResult r = test::run_cli("simulate --package " + pkg + " --thigh " +
                                                file.string() + " --bench swing --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto swing = nlohmann::json::parse(r.output)["tasks"][0]["swing"];
    EXPECT_EQ(swing["scuffs"], 0);
    clearance[k] = swing["min_toe_clearance_m"].get<double>();
  }
  EXPECT_NEAR(clearance[1] - clearance[0], 0.02, 1e-4);
}

TEST(SimulateCli, BadInputIsRefusedNamingTheFieldAndValue) {
  test::TempDir tmp;
  const std::string pkg = cli_world().package.string();
  const test::CommandResult bench =
      test::run_cli("simulate --package " + pkg + " --bench walk", true);
  EXPECT_NE(bench.exit_code, 0);
  EXPECT_NE(bench.output.find("--bench"), std::string::npos) << bench.output;
  EXPECT_NE(bench.output.find("walk"), std::string::npos) << bench.output;
  const auto file = tmp.path() / "thigh.csv";
  write_file_atomically(file, "time_s,thigh_angle_deg\n0,10\n0.1,nan\n");
  const test::CommandResult thigh =
      test::run_cli("simulate --package " + pkg + " --thigh " + file.string(), true);
  EXPECT_NE(thigh.exit_code, 0);
  EXPECT_NE(thigh.output.find("thigh.csv:3"), std::string::npos) << thigh.output;
  const test::CommandResult missing = test::run_cli("simulate --package /nonexistent/pkg", true);
  EXPECT_NE(missing.exit_code, 0);
}

}  // namespace
}  // namespace legtune::sim
