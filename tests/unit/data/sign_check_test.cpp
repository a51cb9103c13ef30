#include "legtune/data/sign_check.hpp"

#include <gtest/gtest.h>

#include "loader_test_support.hpp"

namespace legtune::data {
namespace {

Dataset negated(const Dataset& d, std::initializer_list<Channel> channels, double factor = -1.0) {
  std::vector<Trial> trials = d.trials();
  for (Trial& t : trials) {
    for (Channel c : channels) t.channels[index_of(c)] *= factor;
  }
  return Dataset(d.subjects(), std::move(trials), d.source(), d.synthetic());
}

TEST(SignCheck, PlausibleDataRaiseNothing) {
  const Dataset d = test::small_population(2, 3);
  const SignCheck c = check_signs(d);
  EXPECT_EQ(c.walking_trials, 30u);
  EXPECT_EQ(c.knee_angle_flipped, 0u);
  EXPECT_EQ(c.ankle_moment_flipped, 0u);
  EXPECT_EQ(c.knee_moment_flipped, 0u);
  EXPECT_EQ(c.moment_scale_implausible, 0u);
  EXPECT_TRUE(sign_check_notes(c).empty());
}

TEST(SignCheck, FlippedChannelsAreCountedPerTrial) {
  const Dataset d = test::small_population(2, 3);
  const SignCheck knee = check_signs(negated(d, {Channel::kKneeAngle, Channel::kKneeMoment}));
  EXPECT_EQ(knee.knee_angle_flipped, 30u);
  EXPECT_EQ(knee.knee_moment_flipped, 30u);
  EXPECT_EQ(knee.ankle_moment_flipped, 0u);
  const SignCheck ankle = check_signs(negated(d, {Channel::kAnkleMoment}));
  EXPECT_EQ(ankle.ankle_moment_flipped, 30u);
  const auto notes = sign_check_notes(ankle);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("30 of 30 walking trials"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("ankle push-off moment is positive"), std::string::npos) << notes[0];
}

TEST(SignCheck, MomentsInNewtonMillimetresAreFlagged) {
  const Dataset d = test::small_population(1, 2);
  const SignCheck c = check_signs(negated(d, {Channel::kAnkleMoment}, 1000.0));
  EXPECT_EQ(c.moment_scale_implausible, 15u);
}

}  // namespace
}  // namespace legtune::data
