#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>

#include "legtune/core/error.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/sit_stand_fit.hpp"
#include "legtune/fit/swing_fit.hpp"
#include "support/population.hpp"

namespace legtune::fit {

using data::Channel;
using data::Curve;
using data::Dataset;
using data::generate_synthetic_population;
using data::joint_velocity;
using data::StrideBlock;
using data::Trial;

namespace {

using test::population;

/// The dense weighted LS over the Kronecker regressor (rows: phase sample × task), with ridge.
Eigen::VectorXd dense_solution(const SwingFitCache& c, const Eigen::VectorXd& omega, double ridge) {
  const auto& tasks = c.tasks();
  const int q = static_cast<int>(c.task_basis(0.8, 0.0).size());
  const int rows = static_cast<int>(kPhasePoints * tasks.size());
  Eigen::MatrixXd a(rows, kFourierFunctions * q);
  Eigen::VectorXd y(rows);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const Eigen::RowVectorXd beta = c.task_basis(tasks[t].speed_mps, tasks[t].incline_deg);
    const double w = std::sqrt(omega[static_cast<Eigen::Index>(t)]);
    const Curve traj = c.trajectory(t);
    for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
      const int r = static_cast<int>(t) * static_cast<int>(kPhasePoints) + k;
      for (int f = 0; f < kFourierFunctions; ++f) {
        a.block(r, f * q, 1, q) = w * c.phase_basis()(k, f) * beta;  // weight layout (f, ab)
      }
      y[r] = w * traj[k];
    }
  }
  const Eigen::MatrixXd n =
      a.transpose() * a + ridge * Eigen::MatrixXd::Identity(a.cols(), a.cols());
  return n.ldlt().solve(a.transpose() * y);
}

TEST(SwingFit, SeparatedSolutionEqualsTheDenseKroneckerLeastSquares) {
  for (double ridge : {0.0, 1e-3}) {
    SwingFitSettings s;
    s.ridge = ridge;
    SwingFitCache c = make_swing_cache(population(), Joint::kAnkle, s);
    Eigen::VectorXd omega =
        Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(c.tasks().size()), 1.0, 3.0);
    const Eigen::MatrixXd w = c.solve_weights(omega);
    const Eigen::VectorXd dense = dense_solution(c, omega, ridge);
    Eigen::VectorXd separated(w.size());
    for (int f = 0; f < w.rows(); ++f)
      separated.segment(f * w.cols(), w.cols()) = w.row(f).transpose();
    EXPECT_LT((separated - dense).lpNorm<Eigen::Infinity>(),
              1e-9 * (1 + dense.lpNorm<Eigen::Infinity>()))
        << ridge;
  }
}

TEST(SwingFit, ModelMatchesTrainingAndLeaveOneTaskOutIsUnderThreeDegrees) {
  for (Joint j : kProsthesisJoints) {
    SwingFitCache c = make_swing_cache(population(), j, {});
    const SwingFitResult& r = c.solve();
    EXPECT_GT(r.vaf, 0.99) << to_string(j);
    EXPECT_LT(rad_to_deg(r.loto_rmse_rad), 3.0) << to_string(j);
    EXPECT_LT(rad_to_deg(r.loto_max_rmse_rad), 3.0) << to_string(j);
    EXPECT_GT(r.loto_rmse_rad, r.rmse_rad);  // held-out error is larger than training error
    // The evaluator reproduces the fitted trajectory: at a training task its RMSE is small.
    const Curve y = c.trajectory(7);
    double se = 0.0;
    for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
      const double d = evaluate_swing(r.model, phase_at(static_cast<std::size_t>(k)),
                                      c.tasks()[7].speed_mps, c.tasks()[7].incline_deg) -
                       y[k];
      se += d * d;
    }
    EXPECT_LT(rad_to_deg(std::sqrt(se / kPhasePoints)), 2.0);
  }
}

TEST(SwingFit, TrajectoryOffsetEqualsRefitOnOffsetTrajectories) {
  SwingFitCache c = make_swing_cache(population(), Joint::kKnee, {});
  c.solve();
  Curve psi;
  for (int k = 0; k < psi.size(); ++k)
    psi[k] = deg_to_rad(20.0) *
             std::exp(-std::pow((phase_at(static_cast<std::size_t>(k)) - 0.72) / 0.06, 2));
  std::vector<Curve> shifted;
  std::vector<double> counts;
  for (std::size_t t = 0; t < c.tasks().size(); ++t) {
    c.set_trajectory_offset(t, psi);
    shifted.push_back(c.trajectory(t));
    counts.push_back(1.0);
  }
  const SwingFitResult a = c.solve();
  SwingFitCache scratch(Joint::kKnee, c.tasks(), shifted, counts, {});
  const SwingFitResult b = scratch.solve();
  ASSERT_EQ(a.model.weights.size(), b.model.weights.size());
  for (std::size_t i = 0; i < a.model.weights.size(); ++i)
    EXPECT_NEAR(a.model.weights[i], b.model.weights[i], 1e-12);
  // Peak swing flexion rises by about the bump's height at the level task.
  const double before = evaluate_swing(
      make_swing_cache(population(), Joint::kKnee, {}).solve().model, 0.72, 1.0, 0.0);
  EXPECT_NEAR(rad_to_deg(evaluate_swing(a.model, 0.72, 1.0, 0.0) - before), 20.0, 1.0);
}

TEST(SwingFit, DegreesAreLoweredToWhatTheTasksSupportAndSaidSo) {
  // One speed, two inclines: speed degree 2 → 0 (constant in speed), incline 2 → 1.
  std::vector<Task> tasks = {walking_task(1.0, 0.0), walking_task(1.0, 5.0)};
  std::vector<Curve> traj = {Curve::Constant(0.1), Curve::Constant(0.3)};
  SwingFitCache c(Joint::kKnee, tasks, traj, {1.0, 1.0}, {});
  const SwingFitResult& r = c.solve();
  EXPECT_EQ(r.model.speed_degree, 0);
  EXPECT_EQ(r.model.incline_degree, 1);
  EXPECT_EQ(r.requested_degrees.speed_degree, 2);
  EXPECT_NE(r.degree_note.find("speed degree lowered from 2 to 0"), std::string::npos)
      << r.degree_note;
  EXPECT_NE(r.degree_note.find("incline degree lowered from 2 to 1"), std::string::npos);
  // Linear in incline through both tasks, constant in speed.
  EXPECT_NEAR(evaluate_swing(r.model, 0.3, 1.0, 2.5), 0.2, 1e-9);
  EXPECT_NEAR(evaluate_swing(r.model, 0.3, 0.8, 2.5), 0.2, 1e-9);
  // A single task: a constant model, no error.
  SwingFitCache one(Joint::kAnkle, {walking_task(1.0, 0.0)}, {Curve::Constant(0.1)}, {1.0}, {});
  EXPECT_EQ(one.solve().model.incline_degree, 0);
  EXPECT_NEAR(evaluate_swing(one.result().model, 0.5, 1.2, 10.0), 0.1, 1e-9);
  // The full grid keeps the requested degrees and says nothing.
  EXPECT_TRUE(make_swing_cache(population(), Joint::kKnee, {}).solve().degree_note.empty());
}

TEST(SwingFit, AnIncompleteTaskGridIsAnErrorThatSaysWhatToDo) {
  // Three speeds and three inclines, but only three of the nine combinations.
  std::vector<Task> tasks = {walking_task(0.8, 0.0), walking_task(1.0, 5.0),
                             walking_task(1.2, 10.0)};
  std::vector<Curve> traj(3, Curve::Zero());
  try {
    (void)SwingFitCache(Joint::kKnee, tasks, traj, {1.0, 1.0, 1.0}, {});
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ridge"), std::string::npos) << e.what();
  }
  SwingFitSettings s;
  s.ridge = 1e-3;
  EXPECT_NO_THROW((void)SwingFitCache(Joint::kKnee, tasks, traj, {1.0, 1.0, 1.0}, s));
}

TEST(SwingFit, LoweredDegreesFitTwoTasksExactly) {
  // Two trajectories a degree-10 Fourier series represents exactly, at one speed and two
  // inclines: the degrees lowered to (0, 1) make the fit exact at both tasks and halfway between
  // them at the middle incline.
  std::vector<Task> tasks = {walking_task(1.0, 0.0), walking_task(1.0, 5.0)};
  std::vector<Curve> traj(2);
  for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
    const double s = phase_at(static_cast<std::size_t>(k));
    traj[0][k] = 0.5 + 0.3 * std::cos(2 * kPi * s) + 0.1 * std::sin(4 * kPi * s);
    traj[1][k] = 0.55 + 0.35 * std::cos(2 * kPi * s) - 0.05 * std::cos(6 * kPi * s);
  }
  SwingFitCache c(Joint::kKnee, tasks, traj, {1.0, 1.0}, {});
  const SwingFitResult& r = c.solve();
  EXPECT_EQ(r.model.speed_degree, 0);
  EXPECT_EQ(r.model.incline_degree, 1);
  for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
    const double ph = phase_at(static_cast<std::size_t>(k));
    EXPECT_NEAR(evaluate_swing(r.model, ph, 1.0, 0.0), traj[0][k], 1e-9) << k;
    EXPECT_NEAR(evaluate_swing(r.model, ph, 1.0, 5.0), traj[1][k], 1e-9) << k;
    EXPECT_NEAR(evaluate_swing(r.model, ph, 1.0, 2.5), 0.5 * (traj[0][k] + traj[1][k]), 1e-9) << k;
  }
}

TEST(SitStand, PhaseMapComesFromTheDataAndBothDirectionsFitWell) {
  const SitStandPhaseMap map = sit_stand_phase_map(population());
  EXPECT_NEAR(rad_to_deg(map.thigh_seated_rad), 90.0, 2.0);  // synthetic: 88° + 2°
  EXPECT_NEAR(rad_to_deg(map.thigh_standing_rad), 2.0, 2.0);
  for (Joint j : kProsthesisJoints) {
    SitStandFitCache c = make_sit_stand_cache(population(), j, map, {});
    const SitStandFitResult& r = c.solve(false);
    ASSERT_TRUE(r.solved()) << r.message;
    EXPECT_GT(r.vaf_sit_to_stand, 0.95) << to_string(j);
    EXPECT_GT(r.vaf_stand_to_sit, 0.95) << to_string(j);
    for (double s = 0.0; s <= 1.0; s += 0.01) {
      const ImpedanceParams p = evaluate_sit_stand(r.model, s, 0.0);
      EXPECT_GE(p.stiffness, r.model.stiffness_min - 1e-9);
    }
  }
}

TEST(SitStand, TorqueScaleEqualsRefitOnScaledData) {
  const SitStandPhaseMap map = sit_stand_phase_map(population());
  SitStandFitCache c = make_sit_stand_cache(population(), Joint::kKnee, map, {});
  c.solve(false);
  const SitStandTorqueScale scale = blended_sit_stand_scale(20.0, -10.0);
  c.set_torque_scale(scale);
  const SitStandFitResult a = c.solve(true);
  // Scaled data built by hand.
  SitStandDirectionData rise, sit;
  for (auto [act, d, curve] : {std::tuple{Activity::kSitToStand, &rise, scale.sit_to_stand},
                               std::tuple{Activity::kStandToSit, &sit, scale.stand_to_sit}}) {
    for (std::size_t s = 0; s < population().subjects().size(); ++s) {
      const Trial* t = population().find(s, sit_stand_task(act));
      auto app = [](StrideBlock& to, const StrideBlock& b) {
        const Eigen::Index at = to.cols();
        to.conservativeResize(Eigen::NoChange, at + b.cols());
        to.middleCols(at, b.cols()) = b;
      };
      app(d->thigh, t->channel(Channel::kThighAngle));
      app(d->angle, t->channel(Channel::kKneeAngle));
      app(d->velocity, joint_velocity(*t, Channel::kKneeAngle));
      app(d->knee_velocity, joint_velocity(*t, Channel::kKneeAngle));
      StrideBlock m = t->channel(Channel::kKneeMoment);
      m = (m.array().colwise() * curve.array()).matrix();
      app(d->moment, m);
    }
  }
  SitStandFitCache scratch(Joint::kKnee, map, rise, sit, {});
  const SitStandFitResult b = scratch.solve(false);
  for (std::size_t i = 0; i < a.model.stiffness.size(); ++i) {
    EXPECT_NEAR(a.model.stiffness[i], b.model.stiffness[i], 1e-9);
    EXPECT_NEAR(a.model.equilibrium_torque_2[i], b.model.equilibrium_torque_2[i], 1e-9);
  }
  EXPECT_NEAR(a.vaf, b.vaf, 1e-9);
}

TEST(SitStand, BlendedScaleMeetsWithoutAJump) {
  const SitStandTorqueScale s = blended_sit_stand_scale(30.0, -20.0);
  const int last = static_cast<int>(kPhasePoints) - 1;
  EXPECT_DOUBLE_EQ(s.sit_to_stand[0], 1.3);
  EXPECT_DOUBLE_EQ(s.stand_to_sit[last], 0.8);
  EXPECT_NEAR(s.sit_to_stand[last], s.stand_to_sit[0], 1e-12);
  EXPECT_NEAR(s.sit_to_stand[last], 1.05, 1e-12);
  for (int k = 1; k < static_cast<int>(kPhasePoints); ++k) {
    EXPECT_LE(std::abs(s.sit_to_stand[k] - s.sit_to_stand[k - 1]), 0.25 / 14 + 1e-12);
  }
}

}  // namespace
}  // namespace legtune::fit
