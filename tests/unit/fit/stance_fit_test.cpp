#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "legtune/core/error.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/stance_fit.hpp"
#include "support/population.hpp"

namespace legtune::fit {

using data::Curve;
using data::Dataset;
using data::generate_synthetic_population;
using data::StrideBlock;

namespace {

using test::population;

/// Known coefficients (shifted Legendre in x): K ~ 2–3.5, P small, B ~ 0.05, a knee-like law.
StanceCoefficients known_law() {
  StanceCoefficients c;
  c.stiffness = (Eigen::VectorXd(5) << 2.5, -0.8, 0.3, 0.1, -0.05).finished();
  c.equilibrium_torque = (Eigen::VectorXd(5) << 0.4, 0.2, -0.1, 0.05, 0.02).finished();
  c.damping = (Eigen::VectorXd(5) << 0.05, 0.01, -0.005, 0.002, 0.001).finished();
  return c;
}

double legendre(const Eigen::VectorXd& c, double x) {
  return shifted_legendre_sum({c.data(), static_cast<std::size_t>(c.size())}, x);
}

/// Realistic strides (the synthetic knee at level 1.0 m/s, all subjects) with torques replaced by
/// the known law in stance.
struct KnownData {
  TrainingStrides strides;
  double toe_off;
};

KnownData known_data(const StanceCoefficients& law) {
  KnownData k{training_strides(population(), walking_task(1.0, 0.0), Joint::kKnee, {}), 0.0};
  k.toe_off = k.strides.toe_off_phase.mean();
  for (Eigen::Index j = 0; j < k.strides.angle.cols(); ++j) {
    for (int i = 0; i < static_cast<int>(kPhasePoints); ++i) {
      const double x = std::min(phase_at(static_cast<std::size_t>(i)) / k.toe_off, 1.0);
      k.strides.moment(i, j) = -legendre(law.stiffness, x) * k.strides.angle(i, j) +
                               legendre(law.equilibrium_torque, x) -
                               legendre(law.damping, x) * k.strides.velocity(i, j);
    }
  }
  return k;
}

StanceFitSettings loose_settings() {
  StanceFitSettings s;
  for (auto& b : s.bounds) b = {0.1, 0.1, -10.0, 10.0, -10.0, 10.0};
  s.max_damping_torque_Nm_kg = 0.0;  // no cap on B·θ̇: the known law must be free to come back
  s.max_static_torque_error_Nm_kg = 0.0;  // nor on the held-still torque
  return s;
}

/// The largest |−K·θ̄ + P − τ̄| over the stance samples (the torque with the joint held still at
/// the mean angle against the mean torque plus `offset`), from the coefficients by hand.
double worst_held_still_error(const StanceFitResult& r, const StanceStatistics& st,
                              const Curve& offset) {
  double worst = 0.0;
  for (int k = 0; k < st.stance_points; ++k) {
    const double x = phase_at(static_cast<std::size_t>(k)) / st.toe_off_phase;
    const double theta = st.theta[k] / st.count[k], tau = st.tau[k] / st.count[k] + offset[k];
    const double still = -legendre(r.coefficients.stiffness, x) * theta +
                         legendre(r.coefficients.equilibrium_torque, x);
    worst = std::max(worst, std::abs(still - tau));
  }
  return worst;
}

TEST(StanceFit, RecoversKnownLawWhenNoConstraintIsActive) {
  const StanceCoefficients law = known_law();
  const KnownData k = known_data(law);
  StanceFitCache cache(
      Joint::kKnee,
      stance_statistics(k.strides.angle, k.strides.velocity, k.strides.moment, k.toe_off),
      loose_settings());
  const StanceFitResult& r = cache.solve(false);
  ASSERT_EQ(r.qp_status, qp::QpStatus::kSolved);
  EXPECT_TRUE(r.active_set.empty());
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(r.coefficients.stiffness[i], law.stiffness[i], 1e-6) << i;
    EXPECT_NEAR(r.coefficients.equilibrium_torque[i], law.equilibrium_torque[i], 1e-6) << i;
    EXPECT_NEAR(r.coefficients.damping[i], law.damping[i], 1e-6) << i;
  }
  EXPECT_GT(r.vaf, 1.0 - 1e-9);
  EXPECT_LT(r.rmse_Nm_kg, 1e-7);
  EXPECT_TRUE(r.accepted());
}

TEST(StanceFit, ActiveHeelStrikeBoundIsMetWithEqualityAndKkt) {
  const StanceCoefficients law = known_law();
  const KnownData k = known_data(law);
  StanceFitSettings s = loose_settings();
  const double bound = legendre(law.stiffness, 0.0) + 1.0;  // the law violates it: must bind
  s.bounds[0].stiffness_min_heel_strike_Nm_per_rad_kg = bound;
  StanceFitCache cache(
      Joint::kKnee,
      stance_statistics(k.strides.angle, k.strides.velocity, k.strides.moment, k.toe_off), s);
  const StanceFitResult& r = cache.solve(false);
  ASSERT_EQ(r.qp_status, qp::QpStatus::kSolved);
  EXPECT_NEAR(legendre(r.coefficients.stiffness, 0.0), bound, 1e-9);
  // Row 0 is K(x = 0) ≥ K_min,hs; it is active with a positive multiplier.
  ASSERT_FALSE(r.active_set.empty());
  EXPECT_EQ(r.active_set.front(), 0);
  const qp::QpResult& q = cache.last_qp_result();
  EXPECT_GT(q.inequality_multipliers[0], 0.0);
  // KKT of the QP actually solved, recomputed from the cache's problem (kkt_residuals shares its
  // code with the solver's report, so this is not independent; the stationarity by hand below is).
  const qp::KktResiduals kkt = qp::kkt_residuals(cache.last_problem(), q.x, q.equality_multipliers,
                                                 q.inequality_multipliers);
  EXPECT_LE(kkt.stationarity, 1e-9);
  EXPECT_LE(kkt.primal, 1e-9);
  EXPECT_LE(kkt.dual, 1e-9);
  EXPECT_LE(kkt.complementarity, 1e-9);
  // Stationarity by hand: Hy + g = Aᵀλ.
  const auto& p = cache.last_problem();
  const Eigen::VectorXd hy = p.hessian_factor.transpose() * (p.hessian_factor * q.x);
  const Eigen::VectorXd res =
      hy + p.linear - p.inequality_matrix.transpose() * q.inequality_multipliers;
  EXPECT_LE(res.lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + p.linear.lpNorm<Eigen::Infinity>()));
  // The fit got worse than the exact law, but still explains most of the torque.
  EXPECT_GT(r.rmse_Nm_kg, 1e-3);
}

TEST(StanceFit, TorqueOffsetEqualsRefitOnOffsetData) {
  const TrainingStrides base =
      training_strides(population(), walking_task(1.0, 0.0), Joint::kAnkle, {});
  Curve psi;
  for (int i = 0; i < psi.size(); ++i)
    psi[i] = -0.3 * std::exp(-std::pow((phase_at(static_cast<std::size_t>(i)) - 0.5) / 0.05, 2));
  TrainingStrides shifted = base;
  shifted.moment.colwise() += psi;
  StanceFitCache incremental(Joint::kAnkle, stance_statistics(base), {});
  incremental.solve(false);
  incremental.set_torque_offset(psi);
  const StanceFitResult a = incremental.solve(true);
  StanceFitCache scratch(Joint::kAnkle, stance_statistics(shifted), {});
  const StanceFitResult b = scratch.solve(false);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(a.coefficients.stiffness[i], b.coefficients.stiffness[i], 1e-9);
    EXPECT_NEAR(a.coefficients.equilibrium_torque[i], b.coefficients.equilibrium_torque[i], 1e-9);
    EXPECT_NEAR(a.coefficients.damping[i], b.coefficients.damping[i], 1e-9);
  }
  EXPECT_NEAR(a.rmse_Nm_kg, b.rmse_Nm_kg, 1e-9);
  EXPECT_NEAR(a.vaf, b.vaf, 1e-9);
}

TEST(StanceFit, BoundChangeWarmStartMatchesColdFitAndRaisesHeelStrikeStiffness) {
  const TrainingStrides knee =
      training_strides(population(), walking_task(1.0, 0.0), Joint::kKnee, {});
  StanceFitCache cache(Joint::kKnee, stance_statistics(knee), {});
  const StanceFitResult before = cache.solve(false);
  const double k0 = legendre(before.coefficients.stiffness, 0.0);
  StanceJointBounds b = cache.bounds();
  b.stiffness_min_heel_strike_Nm_per_rad_kg *= 1.25;
  cache.set_bounds(b);
  const StanceFitResult warm = cache.solve(true);
  StanceFitSettings s;
  s.bounds[0] = b;
  StanceFitCache cold(Joint::kKnee, stance_statistics(knee), s);
  const StanceFitResult ref = cold.solve(false);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(warm.coefficients.stiffness[i], ref.coefficients.stiffness[i], 1e-9);
  // The weight-acceptance floor holds before and, raised by 25 %, after, over loading response.
  const double bound = StanceFitSettings{}.bounds[0].stiffness_min_heel_strike_Nm_per_rad_kg;
  EXPECT_GE(k0, bound - 1e-8);
  for (double x : {0.0, 0.05, 0.1, 0.15}) {
    EXPECT_GE(legendre(before.coefficients.stiffness, x), bound - 1e-8) << x;
    EXPECT_GE(legendre(warm.coefficients.stiffness, x), 1.25 * bound - 1e-8) << x;
  }
  EXPECT_GT(legendre(warm.coefficients.stiffness, 0.1),
            legendre(before.coefficients.stiffness, 0.1));
}

TEST(StanceFit, SharedConstraintRowsAreUsedOnlyForTheBoundsTheyWereBuiltFor) {
  const auto stats = [] {
    return stance_trajectories(population(), walking_task(1.0, 5.0), Joint::kKnee, {});
  };
  const StanceFitSettings settings;
  StanceFitCache own(Joint::kKnee, stats(), settings);
  const auto rows = stance_constraint_rows(settings, settings.bounds[0]);
  StanceFitCache shared(Joint::kKnee, stats(), settings, false, rows);
  EXPECT_EQ(shared.last_problem().inequality_matrix, own.last_problem().inequality_matrix);
  EXPECT_EQ(shared.last_problem().inequality_rhs, own.last_problem().inequality_rhs);
  EXPECT_EQ(rows->matrix.rows(), own.constraint_rows());
  // Rows of other bounds (the ankle's) are not taken: the cache builds its own.
  StanceFitCache mismatched(Joint::kKnee, stats(), settings, false,
                            stance_constraint_rows(settings, settings.bounds[1]));
  EXPECT_EQ(mismatched.last_problem().inequality_matrix, own.last_problem().inequality_matrix);
  EXPECT_EQ(mismatched.last_problem().inequality_rhs, own.last_problem().inequality_rhs);
  // A bound change with rows built for the new bounds equals a cache built with them.
  StanceFitSettings stiffer = settings;
  stiffer.bounds[0].stiffness_min_Nm_per_rad_kg *= 2.0;
  shared.set_bounds(stiffer.bounds[0], stance_constraint_rows(stiffer, stiffer.bounds[0]));
  StanceFitCache fresh(Joint::kKnee, stats(), stiffer);
  EXPECT_EQ(shared.last_problem().inequality_matrix, fresh.last_problem().inequality_matrix);
  EXPECT_EQ(shared.last_problem().inequality_rhs, fresh.last_problem().inequality_rhs);
  EXPECT_NE(shared.last_problem().inequality_rhs, own.last_problem().inequality_rhs);
}

TEST(StanceFit, PooledStridesAndLegendreBasisAreBetterConditioned) {
  const Task task = walking_task(1.0, 0.0);
  StanceFitCache pooled(
      Joint::kKnee, stance_statistics(training_strides(population(), task, Joint::kKnee, {})), {});
  TrainingSelection mean{TrainingSource::kPopulationMean, ""};
  StanceFitCache single(Joint::kKnee,
                        stance_statistics(training_strides(population(), task, Joint::kKnee, mean)),
                        {});
  const StanceConditioning p = pooled.conditioning(), m = single.conditioning();
  EXPECT_LT(p.legendre * 10.0, p.monomial);
  EXPECT_LT(p.legendre_scaled, p.legendre);
  EXPECT_LT(p.monomial * 10.0, m.monomial);  // pooling: stride-to-stride variation identifies K, B
}

TEST(StanceFit, AccuracyBelowThresholdIsRejectedWithReason) {
  StanceFitSettings s;
  s.acceptance_ankle_pct = 0.01;
  const StanceFitResult r = fit_stance(population(), walking_task(1.0, 0.0), Joint::kAnkle, s);
  EXPECT_EQ(r.status, StanceFitStatus::kRejectedAccuracy);
  EXPECT_NE(r.reason.find("normalized error"), std::string::npos);
}

TEST(StanceFit, InvalidSettingsAndBoundsAreErrors) {
  const StanceStatistics st =
      stance_statistics(training_strides(population(), walking_task(1.0, 0.0), Joint::kKnee, {}));
  StanceFitSettings s;
  s.order = 9;
  EXPECT_THROW((void)StanceFitCache(Joint::kKnee, st, s), Error);
  s = {};
  s.constraint_grid_points = 1;
  EXPECT_THROW((void)StanceFitCache(Joint::kKnee, st, s), Error);
  StanceFitCache ok(Joint::kKnee, st, {});
  StanceJointBounds b = ok.bounds();
  b.damping_min_Nms_per_rad_kg = 1.0, b.damping_max_Nms_per_rad_kg = 0.5;
  EXPECT_THROW(ok.set_bounds(b), Error);
  b = ok.bounds();
  b.stiffness_min_heel_strike_Nm_per_rad_kg = 0.0;
  EXPECT_THROW(ok.set_bounds(b), Error);
  EXPECT_THROW(
      stance_statistics(StrideBlock(150, 0), StrideBlock(150, 0), StrideBlock(150, 0), 0.6), Error);
}

// The held-still band is what keeps a strongly tuned fit from pushing a stopped joint far from the
// data: a sharp push-off offset the 4th-order fit cannot follow breaks the default 0.3 N·m/kg band
// without it, and meets it at every stance sample with it (checked from the coefficients by hand).
TEST(StanceFit, HeldStillTorqueStaysInItsBand) {
  const TrainingStrides strides =
      training_strides(population(), walking_task(1.0, 0.0), Joint::kAnkle, {});
  Curve psi;
  for (int i = 0; i < psi.size(); ++i)
    psi[i] = -0.6 * std::exp(-std::pow((phase_at(static_cast<std::size_t>(i)) - 0.5) / 0.04, 2));
  const auto fit_with_band = [&](double band) {
    StanceFitSettings s;
    s.max_static_torque_error_Nm_kg = band;
    StanceFitCache cache(Joint::kAnkle, stance_statistics(strides), s);
    cache.set_torque_offset(psi);
    const StanceFitResult r = cache.solve(false);
    EXPECT_EQ(r.qp_status, qp::QpStatus::kSolved) << band;
    EXPECT_EQ(cache.static_torque_rows(), band > 0.0 ? 2 * cache.statistics().stance_points : 0);
    return worst_held_still_error(r, cache.statistics(), psi);
  };
  const double without = fit_with_band(0.0), with = fit_with_band(0.3);
  std::printf("held-still error against the mean torque: %.3f without the band, %.3f with\n",
              without, with);
  EXPECT_GT(without, 0.33);
  EXPECT_LE(with, 0.3 + 1e-7);
}

// The stiffness ceiling over the heel-strike window: the fit's K(0) sits on it; K ≤ ceiling / taper
// wherever the taper is above the release (checked by hand from the coefficients); it lets go over
// the taper, and K follows the data after the window.
TEST(StanceFit, StiffnessCeilingSoftensTheWindowAndLetsGoAfterIt) {
  const TrainingStrides strides =
      training_strides(population(), walking_task(1.0, 0.0), Joint::kKnee, {});
  StanceFitCache free_fit(Joint::kKnee, stance_statistics(strides), {});
  const StanceFitResult base = free_fit.solve(false);
  StanceJointBounds b = free_fit.bounds();
  // x_mid: where the taper is down to about one half. A ceiling of 0.8 × the free K there binds at
  // heel strike; at x_mid it is 1.6 × the free K, so the fit's K there may stay above the
  // heel-strike value (a ceiling that never let go would hold it below).
  double x_mid = 0.0;
  for (int k = 0; k < free_fit.statistics().stance_points && x_mid == 0.0; ++k) {
    const double x = phase_at(static_cast<std::size_t>(k)) / free_fit.toe_off_phase();
    if (heel_strike_taper(b, x) < 0.5) x_mid = x;
  }
  const double k_hs = 0.8 * legendre(base.coefficients.stiffness, x_mid);
  ASSERT_LT(k_hs, legendre(base.coefficients.stiffness, 0.0));  // a softening at heel strike
  // As the session sets a softer knee: the ceiling, and the floor 10 % below it.
  b.stiffness_min_heel_strike_Nm_per_rad_kg = 0.9 * k_hs;
  b.stiffness_max_heel_strike_Nm_per_rad_kg = k_hs;
  StanceFitCache soft(Joint::kKnee, stance_statistics(strides), {});
  soft.set_bounds(b);
  const StanceFitResult r = soft.solve(false);
  ASSERT_EQ(r.qp_status, qp::QpStatus::kSolved);
  EXPECT_NEAR(legendre(r.coefficients.stiffness, 0.0), k_hs, 1e-7);
  int checked = 0;
  for (int k = 0; k < soft.statistics().stance_points; ++k) {
    const double x = phase_at(static_cast<std::size_t>(k)) / soft.toe_off_phase();
    const double w = heel_strike_taper(b, x);
    if (w <= kStiffnessCeilingReleaseTaper) continue;
    ++checked;
    EXPECT_LE(legendre(r.coefficients.stiffness, x), k_hs / w + 1e-7) << x;
  }
  EXPECT_EQ(static_cast<std::size_t>(checked), soft.stiffness_ceiling_samples().size());
  EXPECT_GT(checked, 10);
  std::printf("ceiling %.3f at heel strike: K at x = %.2f %.3f (free %.3f)\n", k_hs, x_mid,
              legendre(r.coefficients.stiffness, x_mid),
              legendre(base.coefficients.stiffness, x_mid));
  EXPECT_GT(legendre(r.coefficients.stiffness, x_mid), 1.02 * k_hs);  // it lets go
  // The knee still follows the data after the window (a floor equal to the ceiling over the
  // window's flat part pins the polynomial K to one constant everywhere: checked below).
  EXPECT_LT(legendre(r.coefficients.stiffness, 0.9), 0.8 * k_hs);
  b.stiffness_min_heel_strike_Nm_per_rad_kg = k_hs;
  soft.set_bounds(b);
  const StanceFitResult pinned = soft.solve(false);
  EXPECT_NEAR(legendre(pinned.coefficients.stiffness, 0.9), k_hs, 1e-6);
  // A ceiling below the heel-strike floor is refused, naming the field.
  b.stiffness_max_heel_strike_Nm_per_rad_kg = 0.5 * k_hs;
  EXPECT_THROW(soft.set_bounds(b), Error);
}

TEST(StanceFit, BoundsHoldBetweenGridPoints) {
  // The ankle's damping touches B_min between grid points on this data set: without the
  // Bernstein rows it dips through the bound in between.
  for (double g : {-10.0, 0.0, 10.0}) {
    const StanceFitResult r = fit_stance(population(), walking_task(1.0, g), Joint::kAnkle);
    const StanceFitSettings settings;  // kept: b refers into it
    const auto& b = settings.bounds[1];
    for (int i = 0; i <= 20000; ++i) {
      const double x = i / 20000.0;
      EXPECT_GE(legendre(r.coefficients.damping, x), b.damping_min_Nms_per_rad_kg - 1e-8) << x;
      EXPECT_LE(legendre(r.coefficients.damping, x), b.damping_max_Nms_per_rad_kg + 1e-8) << x;
      EXPECT_GE(legendre(r.coefficients.stiffness, x), b.stiffness_min_Nm_per_rad_kg - 1e-8) << x;
    }
  }
}

}  // namespace
}  // namespace legtune::fit

namespace legtune::fit {
namespace {

TEST(StanceFit, WithoutTheIntervalRowsTheBoundsOnlyHoldOnTheGrid) {
  // Shows the Bernstein rows are needed: on the grid-only fit some dip crosses B_min or K_min.
  StanceFitSettings s;
  s.bound_between_grid_points = false;
  double worst = 0.0;
  for (double g : {-10.0, 0.0, 10.0}) {
    const StanceFitResult r = fit_stance(population(), walking_task(1.0, g), Joint::kAnkle, s);
    for (int i = 0; i <= 20000; ++i) {
      const double x = i / 20000.0;
      worst = std::min(
          worst, legendre(r.coefficients.damping, x) - s.bounds[1].damping_min_Nms_per_rad_kg);
      worst = std::min(
          worst, legendre(r.coefficients.stiffness, x) - s.bounds[1].stiffness_min_Nm_per_rad_kg);
    }
  }
  EXPECT_LT(worst, -1e-6);
}

}  // namespace
}  // namespace legtune::fit

namespace legtune::fit {
namespace {

TEST(StanceFitStatus, AResultThatHasNotRunSaysSo) {
  const StanceFitResult never_run;
  EXPECT_EQ(never_run.status, StanceFitStatus::kNotRun);
  EXPECT_EQ(never_run.qp_status, qp::QpStatus::kNotRun);
  EXPECT_EQ(to_string(StanceFitStatus::kNotRun), "not_run");
}

}  // namespace
}  // namespace legtune::fit
