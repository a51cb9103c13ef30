#include <gtest/gtest.h>

#include "legtune/data/synthetic.hpp"
#include "legtune/fit/stance_fit.hpp"
#include "support/population.hpp"

// Acceptance is the paper's rule, normalized error ≤ the joint's limit (5 % ankle, 15 % knee),
// applied exactly: a fit just under its limit is accepted, the same fit just over is rejected
// (with every trajectory kept); with trajectory exclusion on, the fit just over its limit leaves
// out trajectories until the rest meet it.

namespace legtune::fit {

using data::Dataset;
using data::generate_synthetic_population;

namespace {

using test::population;

TEST(StanceAcceptance, TheLimitIsAppliedExactlyPerJoint) {
  for (Joint joint : {Joint::kKnee, Joint::kAnkle}) {
    SCOPED_TRACE(std::string(to_string(joint)));
    const StanceFitSettings defaults;
    const StanceFitResult r = fit_stance(population(), walking_task(1.2, 5.0), joint, defaults);
    ASSERT_TRUE(r.accepted()) << r.reason;
    const double e = r.normalized_error_pct;
    ASSERT_GT(e, 0.0);
    EXPECT_LT(e, joint == Joint::kAnkle ? 5.0 : 15.0);
    for (double factor : {1.001, 0.999}) {
      StanceFitSettings s;
      (joint == Joint::kAnkle ? s.acceptance_ankle_pct : s.acceptance_knee_pct) = factor * e;
      // The other joint's limit must not matter.
      (joint == Joint::kAnkle ? s.acceptance_knee_pct : s.acceptance_ankle_pct) = 1e-6;
      s.exclude_trajectories = false;
      const StanceFitResult t = fit_stance(population(), walking_task(1.2, 5.0), joint, s);
      EXPECT_EQ(t.accepted(), factor > 1.0) << factor;
      EXPECT_EQ(t.normalized_error_pct, e);
      s.exclude_trajectories = true;
      const StanceFitResult x = fit_stance(population(), walking_task(1.2, 5.0), joint, s);
      EXPECT_TRUE(x.accepted()) << factor;
      EXPECT_LE(x.normalized_error_pct, factor * e);
      EXPECT_EQ(x.trajectories_kept < x.trajectories_total, factor < 1.0) << factor;
    }
  }
}

}  // namespace
}  // namespace legtune::fit
