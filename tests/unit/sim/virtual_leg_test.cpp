// The virtual leg with the exported packages in the loop (through the leg's own library): the
// default device settings track the swing, tuning moves the simulated leg the way the clinician
// asked, and the simulation follows whatever package it is given.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/load.hpp"
#include "legtune/sim/simulation.hpp"
#include "sim_packages.hpp"

namespace legtune::sim {
namespace {

/// The synthetic population fitted once, its packages exported once for the whole program.
struct World {
  data::Dataset data = data::load_dataset("synthetic");
  std::vector<TaskStride> strides;
  std::filesystem::path dir = test::fresh_sim_dir("unit");
  std::map<std::string, std::filesystem::path> packages;
  GaitModel baseline_model;

  World() {
    for (const Task& t : data.walking_tasks()) strides.push_back(mean_task_stride(data, t));
    tuning::TuningSession session(data);
    baseline_model = session.model();
    packages["baseline"] = test::export_sim_package(session.model(), dir, "baseline");
    // The swing gains the leg shipped with before the simulator (the generic default's damping).
    control::DeviceSettings former = package::open_source_leg_device_settings();
    former.joints[0].swing_damping_Nms_per_rad = 3.0;
    packages["former_gains"] =
        test::export_sim_package(session.model(), dir, "former_gains", former);
    tuning::ClinicalParameters p;
    p.swing_knee_flexion_deg = 10.0;
    session.apply(p);
    packages["swing_plus10"] = test::export_sim_package(session.model(), dir, "swing_plus10");
    p = {};
    p.stance_flexion_resistance_pct = 50.0;
    session.apply(p);
    packages["resistance_plus50"] =
        test::export_sim_package(session.model(), dir, "resistance_plus50");
    // Another swing law: the knee's swing reference 20 % smaller everywhere.
    GaitModel other = baseline_model;
    for (double& w : other.swing[0].weights) w *= 0.8;
    packages["other_swing_law"] = test::export_sim_package(other, dir, "other_swing_law");
    // A knee 50 % stiffer in stance at the same equilibrium (K and P = K·θ_eq scaled).
    GaitModel stiffer = baseline_model;
    for (double& k : stiffer.stance[0].stiffness) k *= 1.5;
    for (double& p : stiffer.stance[0].equilibrium_torque) p *= 1.5;
    packages["stiffer_knee_stance"] = test::export_sim_package(stiffer, dir, "stiffer_knee_stance");
  }
  ~World() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
  VirtualLeg leg(const std::string& name) const {
    return VirtualLeg(LegPlant::open_source_leg(), packages.at(name));
  }
};

const World& world() {
  static const World w;
  return w;
}

// The Open-Source Leg's device settings file (devices/open_source_leg.json, what every export uses
// by default): its swing gains meet the simulator's criteria at every trained task.
TEST(VirtualLegSwing, TheOpenSourceLegsSettingsFileTracksThePeakWithin5DegWithoutTerminalImpact) {
  const SimulationReport r = simulate(world().leg("baseline"), world().strides, Bench::kSwing);
  ASSERT_EQ(r.tasks.size(), 15u);
  for (const TaskSimulation& t : r.tasks) {
    const SwingResult& s = *t.swing;
    EXPECT_NEAR(s.knee_peak_flexion_deg, s.knee_peak_flexion_reference_deg, 5.0)
        << describe(t.task);
    EXPECT_LT(s.knee_extension_impact_speed_rad_s, 1.0) << describe(t.task);
    EXPECT_EQ(s.scuffs, 0) << describe(t.task);
    EXPECT_GT(s.min_toe_clearance_m, 0.0) << describe(t.task);
    // A real swing: the reference peaks near 72 % of the stride at 53–65° (the data's mean).
    EXPECT_GT(s.knee_peak_flexion_reference_deg, 50.0);
    EXPECT_LT(s.knee_peak_flexion_reference_deg, 70.0);
  }
}

TEST(VirtualLegSwing, TheFormerGainsOvershootAndStrikeTheExtensionStop) {
  // What the simulator finds on its own with 3 N·m·s/rad (damping ratio ≈ 0.19 on the OSL knee).
  const SimulationReport r = simulate(world().leg("former_gains"), world().strides, Bench::kSwing);
  double worst_overshoot = -1e9, worst_impact = 0.0;
  for (const TaskSimulation& t : r.tasks) {
    worst_overshoot = std::max(
        worst_overshoot, t.swing->knee_peak_flexion_deg - t.swing->knee_peak_flexion_reference_deg);
    worst_impact = std::max(worst_impact, t.swing->knee_extension_impact_speed_rad_s);
  }
  EXPECT_GT(worst_overshoot, 5.0);
  EXPECT_GT(worst_impact, 5.0);  // rad/s: a terminal impact
}

TEST(VirtualLegSwing, SwingFlexionPlus10RaisesTheRealizedPeakBy8To12AndTheToeClearance) {
  const SimulationReport base = simulate(world().leg("baseline"), world().strides, Bench::kSwing);
  const SimulationReport tuned =
      simulate(world().leg("swing_plus10"), world().strides, Bench::kSwing);
  for (std::size_t i = 0; i < base.tasks.size(); ++i) {
    const SwingResult &b = *base.tasks[i].swing, &t = *tuned.tasks[i].swing;
    const double rise = t.knee_peak_flexion_deg - b.knee_peak_flexion_deg;
    EXPECT_GE(rise, 8.0) << describe(base.tasks[i].task);
    EXPECT_LE(rise, 12.0) << describe(base.tasks[i].task);
    EXPECT_GT(t.min_toe_clearance_m, b.min_toe_clearance_m) << describe(base.tasks[i].task);
  }
}

TEST(VirtualLegStance, AStifferKneeYieldsLessUnderPlus20Load) {
  // The bench measures resistance: a knee 50 % stiffer in stance (same equilibrium) yields less
  // under the same +20 % load, and more load yields more.
  const SimulationReport base = simulate(world().leg("baseline"), world().strides, Bench::kStance);
  const SimulationReport stiffer =
      simulate(world().leg("stiffer_knee_stance"), world().strides, Bench::kStance);
  for (std::size_t i = 0; i < base.tasks.size(); ++i) {
    const StanceResult &b = *base.tasks[i].stance, &t = *stiffer.tasks[i].stance;
    EXPECT_LT(t.knee_loading_yield_plus20_deg, b.knee_loading_yield_plus20_deg - 1.0)
        << describe(base.tasks[i].task);
    EXPECT_GT(b.knee_loading_yield_plus20_deg, b.knee_loading_yield_deg)
        << describe(base.tasks[i].task);
  }
}

TEST(VirtualLegStance, FlexionResistancePlus50ReducesTheYieldUnderPlus20Load) {
  // The check, measured by the stance bench: stance flexion resistance +50 % (the
  // knee's minimum stiffness over weight acceptance, docs/tuning.md) makes the knee
  // yield less under the same +20 % load at every trained task. Measured 1.4-4.4 deg less
  // (docs/simulation.md); 1 deg is the margin that a parameter which did not resist would miss.
  const SimulationReport base = simulate(world().leg("baseline"), world().strides, Bench::kStance);
  const SimulationReport tuned =
      simulate(world().leg("resistance_plus50"), world().strides, Bench::kStance);
  ASSERT_EQ(base.tasks.size(), 15u);
  for (std::size_t i = 0; i < base.tasks.size(); ++i) {
    const StanceResult &b = *base.tasks[i].stance, &t = *tuned.tasks[i].stance;
    EXPECT_LT(t.knee_loading_yield_plus20_deg, b.knee_loading_yield_plus20_deg - 1.0)
        << describe(base.tasks[i].task);
  }
}

TEST(VirtualLegStance, TheBaselineHoldsTheLoadingResponseNearTheData) {
  const SimulationReport r = simulate(world().leg("baseline"), world().strides, Bench::kStance);
  for (const TaskSimulation& t : r.tasks) {
    const StanceResult& s = *t.stance;
    EXPECT_NEAR(s.knee_loading_flexion_deg, s.knee_loading_flexion_reference_deg, 10.0)
        << describe(t.task);
    EXPECT_GT(s.peak_knee_torque_Nm, 10.0);
    EXPECT_GT(s.peak_ankle_torque_Nm, 30.0);
  }
}

TEST(VirtualLeg, TheSimulationFollowsThePackageItIsGiven) {
  // The leg's library runs whatever package the simulation names: a package whose knee swing
  // law is 20 % smaller (its reference peak 47° instead of 59°) gives a realized peak several
  // degrees lower (the swing starts from the recorded toe-off, above the smaller reference).
  const std::vector<TaskStride> one = {world().strides[7]};
  const SwingResult a = *simulate(world().leg("baseline"), one, Bench::kSwing).tasks[0].swing;
  const SwingResult b =
      *simulate(world().leg("other_swing_law"), one, Bench::kSwing).tasks[0].swing;
  EXPECT_NEAR(b.knee_peak_flexion_reference_deg, 0.8 * a.knee_peak_flexion_reference_deg, 0.5);
  EXPECT_LT(b.knee_peak_flexion_deg, a.knee_peak_flexion_deg - 5.0);
  // The same package twice: the same simulation (a fresh controller each run).
  const SwingResult again = *simulate(world().leg("baseline"), one, Bench::kSwing).tasks[0].swing;
  EXPECT_EQ(again.knee_peak_flexion_deg, a.knee_peak_flexion_deg);
  EXPECT_EQ(again.min_toe_clearance_m, a.min_toe_clearance_m);
}

TEST(VirtualLeg, TheSharedWarmUpGivesWhatAWarmUpOfItsOwnGives) {
  // Both benches of a task share one open-loop warm-up (saved in the leg's library at the stance
  // bench's start on the way to the swing's, restored after the swing's closed loop). The answer
  // to compare with: each bench simulated on its own, warmed up from rest. Bit for bit.
  const VirtualLeg leg = world().leg("baseline");
  const std::vector<TaskStride> three = {world().strides[0], world().strides[7],
                                         world().strides[14]};
  const nlohmann::json both = to_json(simulate(leg, three, Bench::kBoth), leg)["tasks"];
  for (std::size_t i = 0; i < three.size(); ++i) {
    const std::vector<TaskStride> one = {three[i]};
    const nlohmann::json swing = to_json(simulate(leg, one, Bench::kSwing), leg)["tasks"][0];
    const nlohmann::json stance = to_json(simulate(leg, one, Bench::kStance), leg)["tasks"][0];
    EXPECT_EQ(both[i]["swing"], swing["swing"]) << describe(three[i].task);
    EXPECT_EQ(both[i]["stance"], stance["stance"]) << describe(three[i].task);
  }
}

TEST(VirtualLeg, ABrokenPackageIsRefusedByTheLegsLibrary) {
  const std::filesystem::path bad = world().dir / "broken";
  std::filesystem::remove_all(bad);
  std::filesystem::copy(world().packages.at("baseline"), bad);
  {
    std::string bytes = read_file(bad / "model.bin", FileKind{"model", 1 << 20});
    bytes[bytes.size() / 2] ^= 0x40;
    write_file_atomically(bad / "model.bin", bytes);
  }
  EXPECT_THROW(VirtualLeg(LegPlant::open_source_leg(), bad), Error);
}

TEST(VirtualLeg, TraceHasThePinnedColumnsAndOneRowPerControlTick) {
  std::vector<LabelledTrace> traces;
  const std::vector<TaskStride> one = {world().strides[7]};
  simulate(world().leg("baseline"), one, Bench::kBoth, &traces);
  ASSERT_EQ(traces.size(), 2u);
  const std::string csv = trace_csv(traces);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time_s,thigh_angle_deg,knee_angle_deg,ankle_angle_deg,knee_torque_Nm,"
            "ankle_torque_Nm,toe_height_m,heel_height_m,phase,mode,speed_mps,incline_deg,bench,"
            "true_phase,knee_reference_deg,ankle_reference_deg,load_N,knee_stiffness_Nm_per_rad,"
            "knee_damping_Nms_per_rad");
  const TaskStride& st = one[0];
  const double swing_s = (1.0 - st.toe_off_phase) * st.period_s;
  EXPECT_NEAR(static_cast<double>(traces[0].rows.size()), swing_s / 0.005, 2.0);
  for (std::size_t i = 1; i < traces[0].rows.size(); ++i)
    EXPECT_NEAR(traces[0].rows[i].time_s - traces[0].rows[i - 1].time_s, 0.005, 1e-9);
  // The swing trace is in swing (knee mode 1) after the transition, and the stance one in stance.
  EXPECT_EQ(traces[0].rows[traces[0].rows.size() / 2].mode, 1);  // LEGTUNE_MODE_SWING
  EXPECT_EQ(traces[1].rows[traces[1].rows.size() / 2].mode, 0);  // LEGTUNE_MODE_STANCE
}

}  // namespace
}  // namespace legtune::sim
