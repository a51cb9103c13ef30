// What a user's own recording can lack, through `legtune fit`: each refusal names the file, the
// trial (subject and task) or the data's part at fault, and what would make the data acceptable.
// The data sets are one subject of the embedded population with one thing broken, written as CSV.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include "legtune/core/units.hpp"
#include "legtune/data/csv_format.hpp"
#include "legtune/data/synthetic.hpp"
#include "support/cli.hpp"
#include "support/population.hpp"
#include "support/temp_dir.hpp"

namespace legtune {

using data::Channel;
using data::Dataset;
using data::index_of;
using data::StrideBlock;
using data::Trial;
using data::write_csv;

namespace {

namespace fs = std::filesystem;

/// Subject AB01's trials that `keep` accepts, changed by `damage`, written to `dir/name`.
fs::path write_damaged(const test::TempDir& dir, const std::string& name,
                       const std::function<bool(const Trial&)>& keep,
                       const std::function<void(Trial&)>& damage) {
  std::vector<Trial> trials;
  for (const Trial& t : test::population().trials()) {
    if (t.subject != 0 || !keep(t)) continue;
    trials.push_back(t);
    damage(trials.back());
  }
  const fs::path csv = dir / name;
  write_csv(Dataset({test::population().subjects()[0]}, std::move(trials), name, false), csv);
  return csv;
}

bool level_walking(const Trial& t) { return t.task == walking_task(1.0, 0.0); }
bool sit_stand(const Trial& t) { return t.task.activity != Activity::kWalk; }

/// `fit` on `csv` fails, and its message holds every one of `parts`.
void expect_refusal(const fs::path& csv, const std::vector<std::string>& parts) {
  const test::CommandResult r =
      test::run_cli("fit --data " + csv.string() + " --out " + (csv.string() + ".model.json"), true);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  for (const std::string& part : parts) {
    EXPECT_NE(r.output.find(part), std::string::npos) << "missing '" << part << "' in: " << r.output;
  }
  EXPECT_FALSE(fs::exists(csv.string() + ".model.json"));
}

TEST(FitRefusals, AWalkingTrialWithoutAKneeMomentNamesTheTrialAndTheChannelsNeeded) {
  test::TempDir dir;
  const fs::path csv = write_damaged(dir, "no-knee-moment.csv", level_walking, [](Trial& t) {
    t.channels[index_of(Channel::kKneeMoment)] = StrideBlock();
  });
  expect_refusal(csv, {csv.string(), "trial AB01 walk 1.0 m/s +0 deg has no knee_moment samples",
                       "every walking trial needs knee_angle, knee_moment, ankle_angle, "
                       "ankle_moment",
                       "add the channel, or leave such trials out"});
}

TEST(FitRefusals, SitStandTrialsWithAFlatThighAngleSayWhatTheMotionMustLookLike) {
  test::TempDir dir;
  const fs::path csv = write_damaged(dir, "flat-thigh.csv", sit_stand, [](Trial& t) {
    auto& thigh = t.channels[index_of(Channel::kThighAngle)];
    thigh.setConstant(deg_to_rad(5.0));
  });
  expect_refusal(csv, {csv.string(), "less than 10 deg apart", "from seated",
                       "check the thigh_angle column"});
}

TEST(FitRefusals, KneeMomentsNoStanceModelCanFollowNameTheTaskTheLimitAndWhatToCheck) {
  test::TempDir dir;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  const fs::path csv = write_damaged(dir, "noise-knee.csv", level_walking, [&](Trial& t) {
    auto& moment = t.channels[index_of(Channel::kKneeMoment)];
    for (Eigen::Index i = 0; i < moment.size(); ++i) moment.data()[i] = noise(rng);
  });
  expect_refusal(csv, {csv.string(), "no walking task's knee stance fit was accepted",
                       "walk 1.0 m/s +0 deg", "exceeds the knee acceptance threshold",
                       "Check the knee_moment channel's units (N*m/kg) and sign convention"});
}

}  // namespace
}  // namespace legtune
