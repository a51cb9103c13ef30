#include <gtest/gtest.h>

#include <cmath>

#include "legtune/core/error.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/least_squares.hpp"
#include "legtune/fit/model_fit.hpp"
#include "support/population.hpp"

// The fits' sufficient statistics against brute force on copied samples: the stance sums per
// subject's trajectory, the sit-stand power sums, and leaving a trajectory out.

namespace legtune::fit {

using data::angle_channel;
using data::Channel;
using data::Curve;
using data::Dataset;
using data::generate_synthetic_population;
using data::joint_velocity;
using data::mean_of_strides;
using data::moment_channel;
using data::StrideBlock;
using data::Trial;

namespace {

using test::population;

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / b.lpNorm<Eigen::Infinity>();
}

TEST(FitStatistics, TrajectorySumsEqualTheStatisticsOfCopiedStrides) {
  const Task task = walking_task(1.2, -5.0);
  for (Joint joint : kProsthesisJoints) {
    const StanceStatistics pooled =
        combine_trajectories(stance_trajectories(population(), task, joint, {}), {}, false);
    // Independent path: copied blocks, velocities from data::joint_velocity.
    const StanceStatistics copied =
        stance_statistics(training_strides(population(), task, joint, {}));
    // Products are kept on the stance samples (what any fit of the task reads); θ everywhere.
    const int ns = copied.stance_points;
    ASSERT_GT(ns, 60);
    for (const auto& [a, b] : {std::pair{&pooled.theta2, &copied.theta2},
                               {&pooled.tau_theta_dot, &copied.tau_theta_dot},
                               {&pooled.theta_dot2, &copied.theta_dot2},
                               {&pooled.tau2, &copied.tau2},
                               {&pooled.tau, &copied.tau}}) {
      EXPECT_LT(relative_difference(a->head(ns), b->head(ns)), 1e-13) << to_string(joint);
    }
    EXPECT_LT(relative_difference(pooled.theta, copied.theta), 1e-13);
    EXPECT_LT(relative_difference(pooled.count, copied.count), 1e-15);
  }
}

TEST(FitStatistics, OneTrialsSumsEqualBruteForceOnAnyNumberOfRows) {
  // Rows odd and even, stride counts not a multiple of any blocking: each sum is the plain
  // stride-by-stride sum of its products, zero after the rows asked for (θ on every row).
  bool partial_group = false;  // a stride count that is not a whole number of groups of 4
  for (std::size_t subject : {0u, 1u, 3u}) {
    const Trial& t = *population().find(subject, walking_task(0.8, 5.0));
    for (Joint joint : kProsthesisJoints) {
      const StrideBlock& q = t.channel(angle_channel(joint));
      const StrideBlock& f = t.channel(moment_channel(joint));
      const StrideBlock w = joint_velocity(t, angle_channel(joint));
      partial_group = partial_group || q.cols() % 4 != 0;
      for (int rows : {0, 77, 90, static_cast<int>(kPhasePoints)}) {
        const StanceStatistics s = stance_trajectory(population(), t, joint, rows).sums;
        for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
          // The same additions in the same order: equal to the last bit.
          double theta = 0, w1 = 0, f1 = 0, qq = 0, qw = 0, ww = 0, fq = 0, fw = 0, ff = 0;
          for (Eigen::Index j = 0; j < q.cols(); ++j) {
            theta += q(k, j), w1 += w(k, j), f1 += f(k, j);
            qq += q(k, j) * q(k, j), qw += q(k, j) * w(k, j), ww += w(k, j) * w(k, j);
            fq += f(k, j) * q(k, j), fw += f(k, j) * w(k, j), ff += f(k, j) * f(k, j);
          }
          EXPECT_EQ(s.theta[k], theta) << k;
          const bool in = k < rows;
          for (const auto& [sum, brute] : {std::pair{s.theta_dot[k], w1},
                                           {s.tau[k], f1},
                                           {s.theta2[k], qq},
                                           {s.theta_theta_dot[k], qw},
                                           {s.theta_dot2[k], ww},
                                           {s.tau_theta[k], fq},
                                           {s.tau_theta_dot[k], fw},
                                           {s.tau2[k], ff}})
            EXPECT_EQ(sum, in ? brute : 0.0) << k << " of " << rows;
        }
      }
    }
  }
  EXPECT_TRUE(partial_group);
}

TEST(FitStatistics, SitStandNormalMatrixFromPowerSumsEqualsTheDenseProduct) {
  const SitStandPhaseMap map = sit_stand_phase_map(population());
  const SitStandFitSettings settings;
  const auto sums = sit_stand_sums(population(), map, settings, {});
  for (Joint joint : kProsthesisJoints) {
    const auto j = static_cast<std::size_t>(prosthesis_index(joint));
    const bool knee = joint == Joint::kKnee;
    const int n = settings.order + 1, blocks = knee ? 4 : 3;
    // Brute force: every sample's regressor row a = g ⊗ φ(s), Σ aaᵀ and Σ τ·a per time sample.
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(blocks * n, blocks * n);
    Eigen::MatrixXd tau_rows = Eigen::MatrixXd::Zero(blocks * n, kPhasePoints);
    for (std::size_t s = 0; s < population().subjects().size(); ++s) {
      const Trial* t = population().find(s, sit_stand_task(Activity::kSitToStand));
      const StrideBlock w = joint_velocity(*t, angle_channel(joint));
      const StrideBlock wk = joint_velocity(*t, Channel::kKneeAngle);
      for (Eigen::Index r = 0; r < w.cols(); ++r) {
        for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
          double phi[kMaxPolynomialOrder + 1];
          shifted_legendre(map.phase(t->channel(Channel::kThighAngle)(k, r)), settings.order, phi);
          const Eigen::Map<const Eigen::VectorXd> p(phi, n);
          Eigen::VectorXd a(blocks * n);
          a.segment(0, n) = -t->channel(angle_channel(joint))(k, r) * p;
          a.segment(n, n) = p;
          if (knee)
            a.segment(2 * n, n) =
                std::clamp(wk(k, r) / settings.saturation_velocity_rad_s, 0.0, 1.0) * p;
          a.segment((blocks - 1) * n, n) = -w(k, r) * p;
          dense += a * a.transpose();
          tau_rows.col(k) += t->channel(moment_channel(joint))(k, r) * a;
        }
      }
    }
    // Monomial power sums up to s^8 lose a few digits to cancellation in L·H·Lᵀ (|L| ≤ 70 at
    // order 4): measured 2e-14 relative on this data; 1e-11 leaves room for other data.
    EXPECT_LT(relative_difference(sums[j][0].normal(), dense), 1e-11) << to_string(joint);
    EXPECT_LT(relative_difference(sums[j][0].tau_rows(), tau_rows), 1e-11) << to_string(joint);
  }
}

/// Σ over repetitions of τ·g_a·s^p at sample k (column a·(order + 1) + p), by brute force.
double tau_moment_brute(const SitStandSums& sums, const std::vector<Curve>& s,
                        const std::vector<Curve>& f, const StrideBlock& q, const StrideBlock& w,
                        const StrideBlock& tau, int k, int a, int p) {
  double out = 0.0;
  for (Eigen::Index r = 0; r < q.cols(); ++r) {
    const double g = a == 0 ? -q(k, r) : a == 1 ? 1.0 : a == sums.blocks() - 1 ? -w(k, r) : f[r][k];
    out += g * tau(k, r) * std::pow(s[r][k], p);
  }
  return out;
}

TEST(FitStatistics, SitStandRepetitionSumsAtEveryOrder) {
  // The pair sums Σ g_a g_b s^p are accumulated without forming the product pairsᵀ·powers, in the
  // order Eigen's product sums it (the fitted models were computed that way before, and the
  // sit-stand normal matrix has condition ~1e10): against that product, repetition by
  // repetition, to the last bit (it fails if a single sum is reordered: measured by splitting the
  // last two rows' sums otherwise). The τ sums Σ τ·g_a·s^p per sample against brute force. At
  // every order and both block layouts (the ankle has no f).
  const Trial& t = *population().find(1, sit_stand_task(Activity::kSitToStand));
  const SitStandPhaseMap map = sit_stand_phase_map(population());
  for (int order = 0; order <= kMaxPolynomialOrder; ++order) {
    for (Joint joint : kProsthesisJoints) {
      SitStandSums sums(order, joint == Joint::kKnee);
      const int b = sums.blocks();
      Eigen::MatrixXd product = Eigen::MatrixXd::Zero(b * (b + 1) / 2, 2 * order + 1);
      const StrideBlock w = joint_velocity(t, angle_channel(joint));
      const StrideBlock& q = t.channel(angle_channel(joint));
      const StrideBlock& tau = t.channel(moment_channel(joint));
      std::vector<Curve> s(static_cast<std::size_t>(q.cols())), f = s;
      for (Eigen::Index r = 0; r < q.cols(); ++r) {
        for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
          s[r][k] = map.phase(t.channel(Channel::kThighAngle)(k, r));
          f[r][k] = std::clamp(w(k, r), 0.0, 1.0);
        }
        const SitStandSums::PhasePowers pw = SitStandSums::phase_powers(s[r], order);
        sums.add_repetition(pw, f[r], q.col(r), w.col(r), tau.col(r));
        // As the sums were formed before: fixed-capacity blocks and one product per repetition.
        SitStandSums::PhasePowers g(kPhasePoints, b), pairs(kPhasePoints, b * (b + 1) / 2);
        g.col(0) = -q.col(r);
        g.col(1).setOnes();
        if (b == 4) g.col(2) = f[r];
        g.col(b - 1) = -w.col(r);
        for (int a = 0, row = 0; a < b; ++a) {
          for (int c = a; c < b; ++c, ++row) pairs.col(row) = g.col(a).cwiseProduct(g.col(c));
        }
        product.noalias() += pairs.transpose() * pw;
      }
      // Order 0 has one power: Eigen forms a matrix-vector product, summed in another order.
      if (order == 0)
        EXPECT_LT(relative_difference(sums.pair_moments, product), 1e-14) << to_string(joint);
      else
        EXPECT_EQ(sums.pair_moments, product) << "order " << order << " " << to_string(joint);
      for (int k = 0; k < static_cast<int>(kPhasePoints); k += 7) {
        for (int a = 0; a < b; ++a) {
          for (int p = 0; p <= order; ++p) {
            const double brute = tau_moment_brute(sums, s, f, q, w, tau, k, a, p);
            EXPECT_NEAR(sums.tau_moments(k, a * (order + 1) + p), brute,
                        1e-14 * (1.0 + std::abs(brute)))
                << "order " << order << " block " << a << " power " << p;
          }
        }
      }
    }
  }
}

TEST(FitStatistics, SitStandPopulationMeanIsHonoured) {
  const SitStandPhaseMap map = sit_stand_phase_map(population());
  TrainingSelection mean{TrainingSource::kPopulationMean, ""};
  SitStandFitCache from_mean = make_sit_stand_cache(population(), Joint::kKnee, map, {}, mean);
  // By hand: one repetition per direction, the mean over subjects of each subject's mean.
  std::array<SitStandDirectionData, 2> d;
  for (std::size_t dir = 0; dir < 2; ++dir) {
    const Task task = sit_stand_task(dir == 0 ? Activity::kSitToStand : Activity::kStandToSit);
    const auto n = static_cast<double>(population().subjects().size());
    Curve thigh = Curve::Zero(), angle = thigh, vel = thigh, moment = thigh;
    for (std::size_t s = 0; s < population().subjects().size(); ++s) {
      const Trial* t = population().find(s, task);
      thigh += mean_of_strides(t->channel(Channel::kThighAngle)) / n;
      angle += mean_of_strides(t->channel(Channel::kKneeAngle)) / n;
      vel += mean_of_strides(joint_velocity(*t, Channel::kKneeAngle)) / n;
      moment += mean_of_strides(t->channel(Channel::kKneeMoment)) / n;
    }
    d[dir] = {thigh, angle, vel, vel, moment};
  }
  SitStandFitCache by_hand(Joint::kKnee, map, d[0], d[1], {});
  const SitStandFitResult a = from_mean.solve(false), b = by_hand.solve(false);
  ASSERT_TRUE(a.solved());
  for (std::size_t i = 0; i < a.model.stiffness.size(); ++i) {
    EXPECT_NEAR(a.model.stiffness[i], b.model.stiffness[i], 1e-9);
    EXPECT_NEAR(a.model.equilibrium_torque_1[i], b.model.equilibrium_torque_1[i], 1e-9);
  }
  // And it is not the pooled fit.
  SitStandFitCache pooled = make_sit_stand_cache(population(), Joint::kKnee, map, {});
  EXPECT_GT(std::abs(pooled.solve(false).vaf - a.vaf), 1e-6);
}

TEST(FitStatistics, LeavingATrajectoryOutEqualsFittingWithoutIt) {
  // The 5 % ankle limit at 0.01 % cannot be met: the fit leaves out trajectories worst first.
  StanceFitSettings strict;
  strict.acceptance_ankle_pct = 0.01;
  strict.max_excluded_fraction = 1.0;  // no cap: down to the last trajectory
  // The damping-torque cap follows the mean velocity of all the cache's trajectories, which a
  // cache of one subject does not have: off, so both fits solve the same problem.
  strict.max_damping_torque_Nm_kg = 0.0;
  strict.max_static_torque_error_Nm_kg = 0.0;  // likewise the held-still band
  const Task task = walking_task(1.0, 10.0);
  std::vector<StanceTrajectory> all = stance_trajectories(population(), task, Joint::kAnkle, {});
  StanceFitCache cache(Joint::kAnkle, all, strict);
  const StanceFitResult& r = cache.solve(false);
  ASSERT_EQ(r.status, StanceFitStatus::kRejectedAccuracy);
  ASSERT_EQ(r.excluded_trajectories.size(), all.size() - 1);  // down to the last one
  EXPECT_EQ(r.trajectories_kept, 1);
  // The sums left after nine subtractions: the same fit as a cache of that one subject alone.
  std::vector<StanceTrajectory> last;
  for (const auto& t : all) {
    bool out = false;
    for (const auto& e : r.excluded_trajectories) out = out || e.subject_id == t.subject_id;
    if (!out) last.push_back(t);
  }
  ASSERT_EQ(last.size(), 1u);
  StanceFitSettings accept_all = strict;
  accept_all.acceptance_ankle_pct = 100.0;
  StanceFitCache alone(Joint::kAnkle, last, accept_all);
  // Its own toe-off differs from the task's; give it the task's (the excluding cache keeps it).
  last[0].toe_off_sum = cache.toe_off_phase() * last[0].strides;
  StanceFitCache alone_same_stance(Joint::kAnkle, last, accept_all);
  const StanceFitResult& a = alone_same_stance.solve(false);
  ASSERT_TRUE(a.accepted());
  for (int i = 0; i < 5; ++i) {
    // Different column scalings and a 1e-12 relative Tikhonov term: equal to ~1e-9.
    EXPECT_NEAR(a.coefficients.stiffness[i], r.coefficients.stiffness[i], 1e-7) << i;
    EXPECT_NEAR(a.coefficients.damping[i], r.coefficients.damping[i], 1e-7) << i;
  }
  EXPECT_NEAR(a.normalized_error_pct, r.normalized_error_pct, 1e-7);
  // Worst first: the first left out is the subject the all-subject fit met worst, and that fit
  // is the one the task's cache reports it missed.
  StanceFitSettings no_exclusion = strict;
  no_exclusion.exclude_trajectories = false;
  StanceFitCache full(Joint::kAnkle, all, no_exclusion);
  const StanceFitResult& f = full.solve(false);
  EXPECT_TRUE(f.excluded_trajectories.empty());
  EXPECT_EQ(f.trajectories_kept, static_cast<int>(all.size()));
  EXPECT_NEAR(r.excluded_trajectories[0].task_normalized_error_pct, f.normalized_error_pct, 1e-9);
  // The normalized error of the all-subject fit along each subject's mean trajectory, by hand.
  auto law = [](const Eigen::VectorXd& c, double x) {
    return shifted_legendre_sum({c.data(), static_cast<std::size_t>(c.size())}, x);
  };
  std::string worst;
  double worst_error = -1.0;
  for (const StanceTrajectory& t : all) {
    const StanceStatistics& st = t.sums;
    double sse = 0.0, lo = 1e9, hi = -1e9;
    const int ns = full.statistics().stance_points;
    for (int k = 0; k < ns; ++k) {
      const double x = phase_at(static_cast<std::size_t>(k)) / full.toe_off_phase();
      const double th = st.theta[k] / st.count[k], w = st.theta_dot[k] / st.count[k];
      const double tau = st.tau[k] / st.count[k];
      const double model = -law(f.coefficients.stiffness, x) * th +
                           law(f.coefficients.equilibrium_torque, x) -
                           law(f.coefficients.damping, x) * w;
      sse += (tau - model) * (tau - model);
      lo = std::min(lo, tau), hi = std::max(hi, tau);
    }
    const double e = 100.0 * std::sqrt(sse / ns) / (hi - lo);
    if (e > worst_error) worst_error = e, worst = t.subject_id;
  }
  EXPECT_EQ(r.excluded_trajectories[0].subject_id, worst);
  EXPECT_NEAR(r.excluded_trajectories[0].normalized_error_pct, worst_error, 1e-9);
}

}  // namespace
// At most 30 % of a task's subjects are left out by default: three of ten, then the task is
// rejected (and bridged by the continuity step) instead of fitted to the few that remain.
TEST(FitStatistics, LeavesOutAtMostThirtyPercentOfTheTrajectories) {
  StanceFitSettings strict;
  strict.acceptance_ankle_pct = 0.01;
  const Task task = walking_task(1.0, 10.0);
  std::vector<StanceTrajectory> all = stance_trajectories(population(), task, Joint::kAnkle, {});
  ASSERT_EQ(all.size(), 10u);
  StanceFitCache cache(Joint::kAnkle, all, strict);
  const StanceFitResult& r = cache.solve(false);
  EXPECT_EQ(r.status, StanceFitStatus::kRejectedAccuracy);
  EXPECT_EQ(r.excluded_trajectories.size(), 3u);
  EXPECT_EQ(r.trajectories_kept, 7);
  strict.max_excluded_fraction = 0.0;  // none may go
  StanceFitCache none(Joint::kAnkle, all, strict);
  EXPECT_TRUE(none.solve(false).excluded_trajectories.empty());
}

}  // namespace legtune::fit
