// The sit-stand equilibria stay in each joint's range (θ_min·K ≤ P ≤ θ_max·K for both
// velocity branches), and a pause mid-motion holds the user without driving the knee into a stop.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "legtune/core/gait_model.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/sit_stand_fit.hpp"
#include "support/population.hpp"

namespace legtune::fit {

using data::Channel;
using data::Curve;
using data::Dataset;
using data::generate_synthetic_population;
using data::mean_of_strides;
using data::Trial;

namespace {

using test::population;

/// Knee velocities (rad/s) that cover both f = 0 (rising, still), the ramp and f = 1 (sitting).
constexpr double kVelocities[] = {-2.0, -0.3, 0.0, 0.1, 0.15, 0.3, 2.0};

/// The widest equilibrium over s on a fine grid and every velocity, in rad.
struct Extremes {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, k_min = lo;
};
Extremes extremes(const SitStandJointModel& m) {
  Extremes e;
  for (int i = 0; i <= 1000; ++i) {
    for (double w : kVelocities) {
      const ImpedanceParams p = evaluate_sit_stand(m, i / 1000.0, w);
      e.lo = std::min(e.lo, p.equilibrium), e.hi = std::max(e.hi, p.equilibrium);
      // The raw polynomial, before the evaluator's projection onto K_min.
      e.k_min = std::min(e.k_min, shifted_legendre_sum(m.stiffness, i / 1000.0));
    }
  }
  return e;
}

SitStandFitResult fit(Joint joint, const SitStandFitSettings& settings,
                      const TrainingSelection& selection = {},
                      const SitStandTorqueScale& scale = {}) {
  const SitStandPhaseMap map = sit_stand_phase_map(population(), selection);
  SitStandFitCache c = make_sit_stand_cache(population(), joint, map, settings, selection);
  c.set_torque_scale(scale);
  return c.solve(false);
}

TEST(SitStandRange, EquilibriaStayInTheJointsRangeAtEveryPhaseAndVelocity) {
  const SitStandFitSettings settings;
  for (Joint joint : kProsthesisJoints) {
    const SitStandJointBounds& b = settings.bounds[static_cast<std::size_t>(prosthesis_index(joint))];
    // Training sets, and for the knee the clinical torque scales a clinician can reach (the
    // ±80 % presets of [−50, +60]; the sit-stand parameters scale the knee only).
    std::vector<std::pair<TrainingSelection, SitStandTorqueScale>> cases = {
        {{}, {}},
        {{TrainingSource::kPopulationMean, ""}, {}},
        {{TrainingSource::kOneSubject, "AB03"}, {}},
    };
    if (joint == Joint::kKnee) {
      cases.push_back({{}, blended_sit_stand_scale(48.0, -40.0)});
      cases.push_back({{}, blended_sit_stand_scale(-40.0, 20.0)});
    }
    for (const auto& [selection, scale] : cases) {
      const SitStandFitResult r = fit(joint, settings, selection, scale);
      ASSERT_TRUE(r.solved()) << r.message;
      const Extremes e = extremes(r.model);
      EXPECT_GE(e.lo, b.equilibrium_min_rad - 1e-9) << to_string(joint);
      EXPECT_LE(e.hi, b.equilibrium_max_rad + 1e-9) << to_string(joint);
      // Between the constraint grid points too (the Bernstein rows).
      EXPECT_GE(e.k_min, b.stiffness_min_Nm_per_rad_kg - 1e-9) << to_string(joint);
      // What the range costs: at most half a point of VAF against the fit with the range open.
      SitStandFitSettings open = settings;
      for (SitStandJointBounds& o : open.bounds)
        o.equilibrium_min_rad = deg_to_rad(-1000.0), o.equilibrium_max_rad = deg_to_rad(1000.0);
      const SitStandFitResult u = fit(joint, open, selection, scale);
      EXPECT_GT(r.vaf, u.vaf - 0.005) << to_string(joint);
    }
  }
}

TEST(SitStandRange, WithoutTheRangeRowsTheKneeFitPullsTowardAnImpossibleAngle) {
  // The control case: the same fit with the range opened to ±1000° finds the weak-spring split
  // the bounds exist to rule out, so the test above is not passing by accident.
  SitStandFitSettings open;
  for (SitStandJointBounds& b : open.bounds) {
    b.equilibrium_min_rad = deg_to_rad(-1000.0), b.equilibrium_max_rad = deg_to_rad(1000.0);
    b.stiffness_min_Nm_per_rad_kg = 0.05;
  }
  const SitStandFitResult unbounded = fit(Joint::kKnee, open);
  const SitStandFitResult bounded = fit(Joint::kKnee, {});
  ASSERT_TRUE(unbounded.solved() && bounded.solved());
  EXPECT_LT(extremes(unbounded.model).lo, deg_to_rad(-20.0));
  // What the range costs in fit quality is small (docs/fitting.md reports the numbers).
  EXPECT_GT(bounded.vaf, unbounded.vaf - 0.005);
  EXPECT_LE(bounded.vaf, unbounded.vaf + 1e-12);  // a constrained optimum is never better
}

/// The population-mean repetition of one direction: phase, knee angle and knee moment per sample.
struct MeanMotion {
  Curve s, angle, moment;
};
MeanMotion mean_motion(Activity a, const SitStandPhaseMap& map) {
  MeanMotion m{Curve::Zero(), Curve::Zero(), Curve::Zero()};
  const double n = static_cast<double>(population().subjects().size());
  for (std::size_t i = 0; i < population().subjects().size(); ++i) {
    const Trial* t = population().find(i, sit_stand_task(a));
    m.s += mean_of_strides(t->channel(Channel::kThighAngle)) / n;
    m.angle += mean_of_strides(t->channel(Channel::kKneeAngle)) / n;
    m.moment += mean_of_strides(t->channel(Channel::kKneeMoment)) / n;
  }
  for (Eigen::Index k = 0; k < m.s.size(); ++k) m.s[k] = map.phase(m.s[k]);
  return m;
}

TEST(SitStandRange, APauseMidMotionHoldsTheUserWithoutDrivingTheKneeIntoItsStop) {
  const SitStandFitSettings settings;
  const SitStandJointBounds& b = settings.bounds[0];
  const SitStandPhaseMap map = sit_stand_phase_map(population());
  const SitStandFitResult r = fit(Joint::kKnee, settings);
  ASSERT_TRUE(r.solved()) << r.message;
  int checked = 0;
  for (Activity a : {Activity::kSitToStand, Activity::kStandToSit}) {
    const MeanMotion m = mean_motion(a, map);
    for (Eigen::Index k = 0; k < m.s.size(); ++k) {
      if (m.s[k] < 0.3 || m.s[k] > 0.7) continue;
      ++checked;
      // The user stops (θ̇ = 0) at the mean posture of this instant and keeps loading the knee
      // as the motion did there (a slow motion is quasi-static: the moment is mostly gravity's).
      const double theta = m.angle[k], load = m.moment[k];
      const ImpedanceParams p = evaluate_sit_stand(r.model, m.s[k], 0.0);
      const double tau = p.torque(theta, 0.0);
      // The leg pushes in extension (knee extensor support is negative), about as much as the
      // motion needed: it neither gives way nor kicks the user up.
      EXPECT_LT(tau, 0.0) << describe(sit_stand_task(a)) << " s " << m.s[k];
      EXPECT_GT(tau / load, 0.5) << describe(sit_stand_task(a)) << " s " << m.s[k];
      EXPECT_LT(tau / load, 2.0) << describe(sit_stand_task(a)) << " s " << m.s[k];
      // Unloaded, the knee relaxes toward θ_eq: inside the range, not the hyperextension stop.
      EXPECT_GE(p.equilibrium, b.equilibrium_min_rad - 1e-9);
      EXPECT_LE(p.equilibrium, b.equilibrium_max_rad + 1e-9);
      // Under the load, the knee settles where −K(θ* − θ_eq) = load: inside the range and
      // within 20° of where the user stopped.
      const double settled = p.equilibrium - load / p.stiffness;
      EXPECT_GE(settled, b.equilibrium_min_rad);
      EXPECT_LE(settled, b.equilibrium_max_rad);
      EXPECT_LT(std::abs(settled - theta), deg_to_rad(20.0)) << describe(sit_stand_task(a))
                                                            << " s " << m.s[k];
    }
  }
  EXPECT_GT(checked, 30);  // both directions sampled over the middle of the motion
}

}  // namespace
}  // namespace legtune::fit
