// Walking-only and sit-stand-only data through to the leg: fitted by the library, exported as a
// package, loaded by liblegtune_controller.so through its C header. The library says which
// activities the model holds, and a request for the missing one is refused: the leg stays in the
// activity it is in and raises LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE.
#include <gtest/gtest.h>

#include <filesystem>

#include "legtune/control/controller_model.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/model_fit.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune_controller.h"
#include "support/temp_dir.hpp"

namespace legtune {

using data::Dataset;
using data::generate_synthetic_population;
using data::Trial;

namespace {

/// The synthetic population with only the trials of the activities kept.
Dataset keep(bool walking, bool sit_stand) {
  const Dataset all = generate_synthetic_population();
  std::vector<Trial> trials;
  for (const Trial& t : all.trials()) {
    const bool walk = t.task.activity == Activity::kWalk;
    if (walk ? walking : sit_stand) trials.push_back(t);
  }
  return Dataset(all.subjects(), std::move(trials), "synthetic, part", true);
}

/// Quiet standing, loaded: what lets a full model switch activity after quiet_time_s.
LegtuneInputs standing(int32_t request) {
  LegtuneInputs in{};
  in.knee_angle_deg = 3.0;
  in.thigh_angle_deg = 1.0;
  in.load_N = 700.0;
  in.speed_mps = 1.0;
  in.dt_s = 0.005;
  in.mode_request = request;
  return in;
}

struct Package {
  test::TempDir dir;
  std::filesystem::path path = dir / "pkg";
  explicit Package(const GaitModel& g) {
    package::write_controller_package(path, control::compile_controller_model(g, 80.0), {}, false);
  }
};

TEST(AbiActivities, WalkingOnlyDataGiveALegThatRefusesSitStand) {
  const GaitModel walking = fit::fit_gait_model(keep(true, false));
  ASSERT_TRUE(walking.activities.walking);
  ASSERT_FALSE(walking.activities.sit_stand);
  Package pkg(walking);
  ASSERT_EQ(legtune_load_model(pkg.path.c_str()), LEGTUNE_OK) << legtune_last_error();
  EXPECT_EQ(legtune_model_activities(), LEGTUNE_ACTIVITY_WALK);
  LegtuneOutputs out{};
  const LegtuneInputs still = standing(LEGTUNE_REQUEST_WALK);
  for (int k = 0; k < 400; ++k) legtune_step(&still, &out);
  EXPECT_EQ(out.status_flags & LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE, 0);
  const LegtuneInputs sit = standing(LEGTUNE_REQUEST_SIT_STAND);
  for (int k = 0; k < 800; ++k) {  // 4 s, far beyond the quiet time that switches a full model
    legtune_step(&sit, &out);
    ASSERT_NE(out.status_flags & LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE, 0) << k;
    ASSERT_NE(out.knee_mode, LEGTUNE_MODE_SIT_STAND) << k;
  }
  EXPECT_EQ(out.knee_mode, LEGTUNE_MODE_STANCE);  // still walking, loaded: stance impedance
  legtune_terminate();
  EXPECT_EQ(legtune_model_activities(), 0);
}

TEST(AbiActivities, SitStandOnlyDataGiveALegThatStartsInSitStandAndRefusesWalking) {
  const GaitModel sit_stand = fit::fit_gait_model(keep(false, true));
  ASSERT_FALSE(sit_stand.activities.walking);
  ASSERT_TRUE(sit_stand.activities.sit_stand);
  Package pkg(sit_stand);
  ASSERT_EQ(legtune_load_model(pkg.path.c_str()), LEGTUNE_OK) << legtune_last_error();
  EXPECT_EQ(legtune_model_activities(), LEGTUNE_ACTIVITY_SIT_STAND);
  LegtuneOutputs out{};
  const LegtuneInputs walk = standing(LEGTUNE_REQUEST_WALK);
  for (int k = 0; k < 800; ++k) {
    legtune_step(&walk, &out);
    ASSERT_NE(out.status_flags & LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE, 0) << k;
  }
  EXPECT_EQ(out.knee_mode, LEGTUNE_MODE_SIT_STAND);
  const LegtuneInputs sit = standing(LEGTUNE_REQUEST_SIT_STAND);
  legtune_step(&sit, &out);
  EXPECT_EQ(out.status_flags & LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE, 0);
  legtune_terminate();
}

}  // namespace
}  // namespace legtune
