#include <gtest/gtest.h>

#include <cmath>

#include "legtune/core/gait_model.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/sit_stand_fit.hpp"
#include "support/population.hpp"

// The sit-stand fit on torques generated from a known law with a strong velocity-dependent
// equilibrium, over the synthetic population's real sit-stand kinematics:
//   τ = −K(s)(θ − e₁(s) − f(θ̇)·e₂) − B θ̇,  f = clamp(θ̇ / ω_sat, 0, 1)  (active sitting down)
// The fitted model, evaluated with its own f, must reproduce those torques in both directions;
// an f on the wrong side of zero (or a missing one) cannot explain the sitting-down torque.

namespace legtune::fit {

using data::Channel;
using data::Dataset;
using data::generate_synthetic_population;
using data::joint_velocity;
using data::StrideBlock;
using data::Trial;

namespace {

using test::population;

constexpr double kE2 = 0.35;  // rad: the equilibrium moves 20° while the knee flexes

double law_k(double s) { return 2.0 + 1.0 * s; }
double law_e1(double s) { return 1.2 - 1.1 * s; }
double law_torque(double s, double theta, double theta_dot, double saturation) {
  const double f = std::clamp(theta_dot / saturation, 0.0, 1.0);
  return -law_k(s) * (theta - law_e1(s) - f * kE2) - 0.08 * theta_dot;
}

TEST(SitStandKnownLaw, VelocityDependentEquilibriumIsRecoveredOnTheSittingSide) {
  const SitStandPhaseMap map = sit_stand_phase_map(population());
  const SitStandFitSettings settings;
  SitStandDirectionData dir[2];
  for (int d = 0; d < 2; ++d) {
    const Activity a = d == 0 ? Activity::kSitToStand : Activity::kStandToSit;
    for (std::size_t subject = 0; subject < population().subjects().size(); ++subject) {
      const Trial* t = population().find(subject, sit_stand_task(a));
      ASSERT_NE(t, nullptr);
      const StrideBlock thigh = t->channel(Channel::kThighAngle);
      const StrideBlock angle = t->channel(Channel::kKneeAngle);
      const StrideBlock velocity = joint_velocity(*t, Channel::kKneeAngle);
      StrideBlock moment = angle;
      for (Eigen::Index j = 0; j < angle.cols(); ++j)
        for (Eigen::Index k = 0; k < angle.rows(); ++k)
          moment(k, j) = law_torque(map.phase(thigh(k, j)), angle(k, j), velocity(k, j),
                                    settings.saturation_velocity_rad_s);
      auto append = [](StrideBlock& to, const StrideBlock& b) {
        const Eigen::Index at = to.cols();
        to.conservativeResize(b.rows(), at + b.cols());
        to.middleCols(at, b.cols()) = b;
      };
      append(dir[d].thigh, thigh);
      append(dir[d].angle, angle);
      append(dir[d].velocity, velocity);
      append(dir[d].knee_velocity, velocity);
      append(dir[d].moment, moment);
    }
  }
  SitStandFitCache cache(Joint::kKnee, map, dir[0], dir[1], settings);
  const SitStandFitResult& r = cache.solve(false);
  ASSERT_TRUE(r.solved()) << r.message;
  // Reproduced torque per direction, evaluated through the model (its own f).
  for (int d = 0; d < 2; ++d) {
    double sq = 0.0, lo = 1e9, hi = -1e9, with_f = 0.0;
    int n = 0;
    for (Eigen::Index j = 0; j < dir[d].angle.cols(); ++j) {
      for (Eigen::Index k = 0; k < dir[d].angle.rows(); ++k) {
        const double s = map.phase(dir[d].thigh(k, j)), w = dir[d].velocity(k, j);
        const ImpedanceParams p = evaluate_sit_stand(r.model, s, w);
        const double e = p.torque(dir[d].angle(k, j), w) - dir[d].moment(k, j);
        sq += e * e;
        ++n;
        lo = std::min(lo, dir[d].moment(k, j));
        hi = std::max(hi, dir[d].moment(k, j));
        if (w > settings.saturation_velocity_rad_s) ++with_f;
      }
    }
    const double rmse = std::sqrt(sq / n);
    std::printf("%s: torque RMSE %.4f N·m/kg (%.2f %% of %.2f peak to peak), f active on %.0f %%\n",
                d == 0 ? "sit-to-stand" : "stand-to-sit", rmse, 100 * rmse / (hi - lo), hi - lo,
                100.0 * with_f / n);
    // Measured 0.05 % (sit-to-stand) and 0.06 % (stand-to-sit) of the peak-to-peak torque, the
    // Tikhonov term's small bias; bound 0.5 %.
    EXPECT_LT(rmse, 0.005 * (hi - lo)) << d;
  }
}

}  // namespace
}  // namespace legtune::fit
