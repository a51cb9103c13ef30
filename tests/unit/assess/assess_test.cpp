#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "legtune/assess/comparison.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/synthetic.hpp"
#include "support/population.hpp"
#include "support/temp_dir.hpp"

namespace legtune::assess {

using data::Dataset;
using data::generate_synthetic_population;

namespace {

/// A model constant in task: K = k, P = p, B = b over stance, toe-off 0.6, swing reference a
/// constant angle, sit-stand K = k, P₁ = p.
GaitModel constant_model(double k, double p, double b, double swing_deg) {
  GaitModel m;
  for (int i = 0; i < 2; ++i) {
    auto& st = m.stance[static_cast<std::size_t>(i)];
    st.order = 0;
    st.speeds_mps = {1.0};
    st.inclines_deg = {0.0};
    st.toe_off_phase = {0.6};
    st.stiffness = {k};
    st.equilibrium_torque = {p};
    st.damping = {b};
    auto& sw = m.swing[static_cast<std::size_t>(i)];
    sw.weights.assign(static_cast<std::size_t>(kFourierFunctions * 3 * 4), 0.0);
    for (int n = 0; n < 12; ++n) sw.weights[static_cast<std::size_t>(n)] = deg_to_rad(swing_deg);
    auto& ss = m.sit_stand[static_cast<std::size_t>(i)];
    ss.order = 0;
    ss.stiffness = {k};
    ss.damping = {b};
    ss.equilibrium_torque_1 = {p};
    ss.equilibrium_torque_2 = {0.0};
  }
  m.sit_stand_phase = {deg_to_rad(90), deg_to_rad(0)};
  return m;
}

using test::population;

TEST(Replay, StanceTorqueIsTheImpedanceLawOnTheReference) {
  const auto ref = reference_kinematics(population(), std::nullopt);
  ASSERT_EQ(ref.size(), 17u);
  const GaitModel m = constant_model(3.0, 0.3, 0.05, 20.0);
  const OpenLoopRun r = run_open_loop(m, ref);
  const auto& knee = r.tasks[7].joints[0];  // walk 1.0 m/s level
  const auto& in = ref[7].joints[0];
  EXPECT_EQ(r.tasks[7].task, walking_task(1.0, 0.0));
  EXPECT_NEAR(knee.torque[10], -3.0 * (in.angle[10] - 0.1) - 0.05 * in.velocity[10], 1e-12);
  EXPECT_TRUE(std::isnan(knee.stiffness[120]));  // swing
  EXPECT_NEAR(rad_to_deg(knee.swing_reference[120]), 20.0, 1e-9);
}

TEST(Replay, TorquesAreTheControllersLimitedCommand) {
  // A constant K = 3 N·m/(rad·kg) at a 90° knee asks for ~4.7 N·m/kg while sitting: the leg's
  // torque limit (150 N·m at 75 kg = 2 N·m/kg) clamps it, and the assessment shows the clamp.
  const auto ref = reference_kinematics(population(), std::nullopt);
  const AssessSettings settings;
  const OpenLoopRun r = run_open_loop(constant_model(3.0, 0.0, 0.05, 20.0), ref, settings);
  const double limit = settings.device.joints[0].torque_limit_Nm / settings.user_mass_kg;
  double largest = 0.0;
  for (const OpenLoopTask& t : r.tasks) largest = std::max(largest, t.joints[0].torque.cwiseAbs().maxCoeff());
  EXPECT_NEAR(largest, limit, 1e-12);
}

TEST(Compare, ReportsTheChangesBetweenModels) {
  const auto ref = reference_kinematics(population(), std::nullopt);
  AssessSettings settings;  // limits out of the way: this tests the comparison
  for (auto& joint : settings.device.joints) joint.torque_limit_Nm = 1000.0;
  const OpenLoopRun a = run_open_loop(constant_model(3.0, 0.0, 0.05, 20.0), ref, settings);
  const OpenLoopRun b = run_open_loop(constant_model(3.75, 0.0, 0.05, 30.0), ref, settings);
  const Assessment s = compare(a, b);
  ASSERT_EQ(s.walking.size(), 15u);
  for (const auto& w : s.walking) {
    EXPECT_NEAR(w.knee_heel_strike_stiffness_change_pct(), 25.0, 1e-9);
    EXPECT_NEAR(w.swing_knee_flexion_peak_change_deg(), 10.0, 1e-9);
    EXPECT_GT(w.ankle_peak_torque_b, w.ankle_peak_torque_a);
  }
  EXPECT_GT(s.sit_stand.sit_to_stand_change_pct(), 0.0);
  const auto j = to_json(s, a, b);
  EXPECT_EQ(j["walking"].size(), 15u);
  EXPECT_TRUE(j["walking"][0].contains("ankle_peak_torque_change_pct"));
  EXPECT_TRUE(j["sit_stand"].contains("stand_to_sit_peak_knee_torque_change_pct"));
  EXPECT_EQ(j["tasks"][0]["knee"]["torque_a_Nm_kg"].size(), 150u);
}

TEST(Compare, RejectsDifferentReferences) {
  const auto ref = reference_kinematics(population(), std::nullopt);
  const auto one = reference_kinematics(population(), 0);
  OpenLoopRun a = run_open_loop(constant_model(3, 0, 0.05, 0), ref);
  OpenLoopRun b = run_open_loop(constant_model(3, 0, 0.05, 0), one);
  b.tasks.pop_back();
  EXPECT_THROW(compare(a, b), Error);
}

TEST(Figures, FourReadableSvgFiles) {
  const auto ref = reference_kinematics(population(), 2);
  const OpenLoopRun a = run_open_loop(constant_model(3.0, 0.0, 0.05, 20.0), ref);
  const OpenLoopRun b = run_open_loop(constant_model(3.5, 0.1, 0.05, 25.0), ref);
  const test::TempDir temp;
  const auto dir = temp / "figures";
  const auto files = write_assessment_figures(a, b, dir, "SYNTHETIC data");
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) {
    const std::string svg = read_file(f);
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << f;
    EXPECT_NE(svg.find("SYNTHETIC"), std::string::npos) << f;
  }
  EXPECT_NE(read_file(dir / "fig7_torque.svg").find("torque (N·m/kg)"), std::string::npos);
  EXPECT_NE(read_file(dir / "fig6_impedance.svg").find("K (N·m/(rad·kg))"), std::string::npos);
}

}  // namespace
}  // namespace legtune::assess
