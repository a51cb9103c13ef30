#include "legtune/data/synthetic.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/landmarks.hpp"
#include "legtune/data/sign_check.hpp"
#include "support/cli.hpp"
#include "support/population.hpp"
#include "support/temp_dir.hpp"

// Plausibility of the embedded synthetic population against ranges from published
// normative gait (Winter 1991; Schwartz et al. 2008) and slope studies (McIntosh et al. 2006).

namespace legtune::data {
namespace {

using test::population;

double knee_at_heel_strike_deg(const Task& task) {
  return rad_to_deg(population_mean(population(), task, Channel::kKneeAngle)[0]);
}

TEST(Synthetic, ShapeOfReznick2021) {
  const Dataset& d = population();
  EXPECT_TRUE(d.synthetic());
  ASSERT_EQ(d.subjects().size(), 10u);
  EXPECT_EQ(d.subjects().front().id, "AB01");
  EXPECT_EQ(d.subjects().back().id, "AB10");
  for (const Subject& s : d.subjects()) {
    EXPECT_GE(s.mass_kg, 55.0);
    EXPECT_LE(s.mass_kg, 95.0);
  }
  EXPECT_EQ(d.walking_tasks().size(), 15u);
  EXPECT_EQ(d.tasks().size(), 17u);
  for (std::size_t s = 0; s < 10; ++s) {
    for (const Task& t : d.walking_tasks()) {
      ASSERT_NE(d.find(s, t), nullptr);
      EXPECT_GE(d.find(s, t)->stride_count(), 25u);
    }
    EXPECT_EQ(d.find(s, sit_stand_task(Activity::kSitToStand))->stride_count(), 15u);
    EXPECT_EQ(d.find(s, sit_stand_task(Activity::kStandToSit))->stride_count(), 15u);
  }
  EXPECT_TRUE(d.missing_channels().empty());
  EXPECT_TRUE(d.partially_missing_channels().empty());
}

TEST(Synthetic, DeterministicInSeed) {
  const Dataset a = generate_synthetic_population();
  const Dataset& b = population();
  SyntheticSettings other;
  other.seed = 7;
  const Dataset c = generate_synthetic_population(other);
  const auto& ka = a.trials()[3].channel(Channel::kKneeMoment);
  EXPECT_EQ(ka, b.trials()[3].channel(Channel::kKneeMoment));
  EXPECT_NE(ka, c.trials()[3].channel(Channel::kKneeMoment));
}

TEST(Synthetic, LevelWalkingMatchesNormativeRanges) {
  const auto l = walking_landmarks(population(), walking_task(1.0, 0.0));
  EXPECT_GE(l.knee_loading_flexion_deg, 15.0);
  EXPECT_LE(l.knee_loading_flexion_deg, 20.0);
  EXPECT_NEAR(l.knee_peak_swing_flexion_deg, 60.0, 4.0);
  EXPECT_NEAR(l.knee_peak_swing_phase, 0.72, 0.02);
  EXPECT_NEAR(l.ankle_peak_dorsiflexion_deg, 10.0, 2.5);
  EXPECT_GE(-l.ankle_peak_plantarflexion_deg, 15.0);
  EXPECT_LE(-l.ankle_peak_plantarflexion_deg, 20.0);
  EXPECT_GE(l.ankle_peak_plantarflexor_moment_Nm_kg, 1.3);
  EXPECT_LE(l.ankle_peak_plantarflexor_moment_Nm_kg, 1.6);
  EXPECT_NEAR(l.ankle_peak_plantarflexor_phase, 0.50, 0.04);
  EXPECT_GE(l.knee_peak_extensor_moment_Nm_kg, 0.4);
  EXPECT_LE(l.knee_peak_extensor_moment_Nm_kg, 0.7);
  EXPECT_GE(l.toe_off_phase, 0.60);
  EXPECT_LE(l.toe_off_phase, 0.62);
}

TEST(Synthetic, SpeedScalesPeaksAndShortensStrides) {
  const auto slow = walking_landmarks(population(), walking_task(0.8, 0.0));
  const auto fast = walking_landmarks(population(), walking_task(1.2, 0.0));
  EXPECT_GT(fast.knee_peak_swing_flexion_deg, slow.knee_peak_swing_flexion_deg);
  EXPECT_GT(fast.ankle_peak_plantarflexor_moment_Nm_kg, slow.ankle_peak_plantarflexor_moment_Nm_kg);
  EXPECT_LT(fast.stride_duration_s, slow.stride_duration_s);
  EXPECT_LT(fast.toe_off_phase, slow.toe_off_phase);
}

TEST(Synthetic, SlopesChangeGaitAsReported) {
  const Dataset& d = population();
  const auto down = walking_landmarks(d, walking_task(1.0, -10.0));
  const auto level = walking_landmarks(d, walking_task(1.0, 0.0));
  const auto up = walking_landmarks(d, walking_task(1.0, 10.0));
  // Uphill: more hip and knee flexion at heel strike, larger hip extensor and plantarflexor moments.
  EXPECT_GT(up.hip_flexion_at_heel_strike_deg, level.hip_flexion_at_heel_strike_deg + 5.0);
  EXPECT_GT(knee_at_heel_strike_deg(walking_task(1.0, 10.0)),
            knee_at_heel_strike_deg(walking_task(1.0, 0.0)) + 5.0);
  EXPECT_GT(up.hip_peak_extensor_moment_Nm_kg, level.hip_peak_extensor_moment_Nm_kg * 1.2);
  EXPECT_GT(up.ankle_peak_plantarflexor_moment_Nm_kg, level.ankle_peak_plantarflexor_moment_Nm_kg);
  // Downhill: more stance knee flexion, larger knee extensor moment.
  EXPECT_GT(down.knee_loading_flexion_deg, level.knee_loading_flexion_deg + 5.0);
  EXPECT_GT(down.knee_peak_extensor_moment_Nm_kg, level.knee_peak_extensor_moment_Nm_kg * 1.3);
}

TEST(Synthetic, SitStandMatchesPublishedRanges) {
  for (Activity a : {Activity::kSitToStand, Activity::kStandToSit}) {
    const auto l = sit_stand_landmarks(population(), a);
    const bool rising = a == Activity::kSitToStand;
    const double seated_knee = rising ? l.knee_start_deg : l.knee_end_deg;
    const double standing_knee = rising ? l.knee_end_deg : l.knee_start_deg;
    const double seated_thigh = rising ? l.thigh_start_deg : l.thigh_end_deg;
    const double standing_thigh = rising ? l.thigh_end_deg : l.thigh_start_deg;
    EXPECT_NEAR(seated_knee, 90.0, 6.0);
    EXPECT_GE(standing_knee, 0.0);
    EXPECT_LE(standing_knee, 5.0);
    EXPECT_NEAR(seated_thigh, 90.0, 5.0);
    EXPECT_NEAR(standing_thigh, 0.0, 5.0);
    EXPECT_GE(l.duration_s, 1.5);
    EXPECT_LE(l.duration_s, 3.0);
    EXPECT_LE(l.knee_peak_extensor_moment_Nm_kg, 1.1);
    EXPECT_GE(l.knee_peak_extensor_moment_Nm_kg, rising ? 0.8 : 0.6);
  }
  // Seat-off (sit-to-stand) happens in the first half of the rise.
  EXPECT_LT(sit_stand_landmarks(population(), Activity::kSitToStand).knee_peak_extensor_moment_phase,
            0.5);
}

// Every trial of the default population passes the loaders' plausibility checks, as recorded gait
// would: extensor knee moment in loading response, plantarflexor ankle moment at push-off, swing
// knee flexion positive (the generator's individual deviations stay physically plausible).
TEST(Synthetic, LoadersSignCheckFindsNothing) {
  const SignCheck c = check_signs(population());
  EXPECT_EQ(c.walking_trials, 150u);
  EXPECT_EQ(c.knee_angle_flipped, 0u);
  EXPECT_EQ(c.ankle_moment_flipped, 0u);
  EXPECT_EQ(c.knee_moment_flipped, 0u);
  EXPECT_EQ(c.moment_scale_implausible, 0u);
}

/// Mean over subjects and walking tasks of the un-tuned kinetic IKC RMSE (observed IKC of the
/// validation half against zero), the quantity the paper's LOO rows report.
double untuned_kinetic_rmse(Joint joint) {
  const Dataset& d = population();
  const Channel c = moment_channel(joint);
  double sum = 0;
  int n = 0;
  for (std::size_t s = 0; s < d.subjects().size(); ++s) {
    for (const Task& t : d.walking_tasks()) {
      const auto& block = d.find(s, t)->channel(c);
      const Curve obs = mean_of_strides(block, split_halves(block.cols()).validation) -
                        leave_one_out_mean(d, t, c, s);
      sum += std::sqrt(obs.squaredNorm() / kPhasePoints);
      ++n;
    }
  }
  return sum / n;
}

TEST(Synthetic, IndividualityOfTheOrderThePaperReports) {
  for (Joint j : kAllJoints) {
    const double rmse = untuned_kinetic_rmse(j);
    EXPECT_GE(rmse, 0.08) << to_string(j);
    EXPECT_LE(rmse, 0.3) << to_string(j);
  }
}

// Measured over the ten subjects (the printout): K estimate / K from 0.944 to 1.165 (default
// seed). Bound ±25 %: the worst deviation, 17 %, and half again (it was ±35 % on one subject).
constexpr double kStiffnessTolerance = 0.25;

TEST(Synthetic, StanceTorqueFollowsTheGeneratorsImpedanceLaw) {
  // Stride-to-stride torque changes in stance follow −K·δθ − B·δθ̇ plus the ankle's own small
  // torque noise: the regression slope of ankle moment on ankle angle across one subject's strides
  // at mid-stance estimates −K of the generator. The estimate scatters from subject to subject
  // (few strides, the damping term and the noise are not in the regressor); the tolerance is from
  // that measured scatter, printed below for every subject.
  const Dataset& d = population();
  const int k = 45;  // s = 0.3, mid-stance
  double lo = 1e9, hi = -1e9;
  for (std::size_t subject = 0; subject < d.subjects().size(); ++subject) {
    const Trial& t = *d.find(subject, walking_task(1.0, 0.0));
    const double toe_off = t.toe_off_phase.mean();
    const auto th = t.channel(Channel::kAnkleAngle).row(k).array();
    const auto tau = t.channel(Channel::kAnkleMoment).row(k).array();
    const double cov = ((th - th.mean()) * (tau - tau.mean())).sum();
    const double var = (th - th.mean()).square().sum();
    const double k_true =
        synthetic_stance_impedance(Joint::kAnkle, 0.3 / toe_off).stiffness_Nm_per_rad_kg;
    const double ratio = -cov / var / k_true;
    std::printf("%s: K estimate / K = %.3f\n", d.subjects()[subject].id.c_str(), ratio);
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
    EXPECT_NEAR(ratio, 1.0, kStiffnessTolerance) << d.subjects()[subject].id;
  }
  std::printf("K estimate / K over subjects: %.3f to %.3f\n", lo, hi);
}

TEST(DataInfoCli, SyntheticJsonListsEverything) {
  const auto r = test::run_cli("data info --data synthetic --json");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["synthetic"].get<bool>());
  EXPECT_EQ(j["subjects"].size(), 10u);
  EXPECT_EQ(j["walking_task_count"].get<int>(), 15);
  EXPECT_EQ(j["tasks"].size(), 17u);
  for (const auto& t : j["tasks"]) {
    if (t["activity"] == "walk") {
      EXPECT_GE(t["min_strides"].get<int>(), 25);
    }
  }
  EXPECT_TRUE(j["missing_channels"].empty());
}

TEST(DataInfoCli, TextSaysSyntheticAndBadSpecFails) {
  const auto r = test::run_cli("data info");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("SYNTHETIC"), std::string::npos);
  const auto bad = test::run_cli("data info --data /nonexistent/file.mat", true);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("/nonexistent/file.mat"), std::string::npos);
  const auto seed = test::run_cli("data info --data synthetic:abc", true);
  EXPECT_NE(seed.exit_code, 0);
}

TEST(DemoCli, WritesReportLabelledSynthetic) {
  const test::TempDir temp;
  const auto dir = temp / "demo";
  const auto r = test::run_cli("demo --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0);
  const auto report = nlohmann::json::parse(read_file(dir / "report.json"));
  EXPECT_NE(report["label"].get<std::string>().find("SYNTHETIC"), std::string::npos);
  EXPECT_EQ(report["walking_landmarks"].size(), 15u);
}

}  // namespace
}  // namespace legtune::data
