// What moves the leg, against answers computed independently of the code under test: the swing
// reference's velocity against a numerical derivative of its angle (every harmonic, not only the
// first), the sit-stand equilibrium's velocity term by the direction of motion, and the damping
// clamp computed by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "legtune/control/joint_law.hpp"
#include "support/test_models.hpp"

namespace legtune::control {
namespace {

/// The test model with every Fourier weight of the knee's swing reference set (pseudo-random,
/// deterministic), so the higher harmonics' derivative factors are exercised.
GaitModel model_with_all_harmonics() {
  GaitModel g = test::make_gait_model();
  auto& w = g.swing[0].weights;
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.3 * std::sin(1.7 * static_cast<double>(i) + 0.4);
  return g;
}

TEST(ModelEvaluation, SwingReferenceRateIsTheNumericalDerivativeOfItsAngle) {
  const GaitModel g = model_with_all_harmonics();
  const SwingJointView v = view(g.swing[0]);
  const double h = 1e-6;
  double largest_rate = 0.0;
  for (const double speed : {0.6, 1.1, 1.6}) {
    for (const double incline : {-8.0, 0.0, 9.0}) {
      for (int k = 1; k < 400; ++k) {
        const double s = k / 400.0;
        const SwingReference r = evaluate_swing_reference(v, s, speed, incline);
        const double numerical = (evaluate_swing_reference(v, s + h, speed, incline).angle -
                                  evaluate_swing_reference(v, s - h, speed, incline).angle) /
                                 (2.0 * h);
        EXPECT_NEAR(r.rate_per_cycle, numerical, 1e-5 * (1.0 + std::abs(numerical)))
            << "s = " << s << ", speed " << speed << ", incline " << incline;
        largest_rate = std::max(largest_rate, std::abs(numerical));
      }
    }
  }
  EXPECT_GT(largest_rate, 1.0);  // the reference really moves
}

TEST(ModelEvaluation, SitStandEquilibriumMovesOnlyWhenTheKneeMovesInTheFittedDirection) {
  GaitModel g = test::make_gait_model();
  SitStandJointModel& m = g.sit_stand[0];
  m.velocity_dependent = true;
  m.saturation_velocity_rad_s = 2.0;
  m.equilibrium_torque_2 = {0.4, 0, 0, 0, 0};  // P₂ = 0.4 N·m/kg at every phase (P₀ = 1)
  for (const double direction : {1.0, -1.0}) {
    m.velocity_direction = direction;
    const SitStandJointView v = view(m);
    for (const double s : {0.1, 0.5, 0.9}) {
      const ImpedanceParams still = evaluate_sit_stand(v, s, 0.0);
      const auto p_at = [&](double w) {  // P = K θ_eq
        const ImpedanceParams x = evaluate_sit_stand(v, s, w);
        return x.stiffness * x.equilibrium;
      };
      const double p0 = still.stiffness * still.equilibrium;
      // Half saturation in the fitted direction adds half of P₂, saturation and beyond all of it;
      // motion the other way adds nothing.
      EXPECT_NEAR(p_at(direction * 1.0) - p0, 0.5 * 0.4, 1e-12) << direction << " s " << s;
      EXPECT_NEAR(p_at(direction * 2.0) - p0, 0.4, 1e-12);
      EXPECT_NEAR(p_at(direction * 7.0) - p0, 0.4, 1e-12);
      EXPECT_NEAR(p_at(-direction * 1.0) - p0, 0.0, 1e-12);
      EXPECT_NEAR(p_at(-direction * 7.0) - p0, 0.0, 1e-12);
    }
  }
}

TEST(ModelEvaluation, DampingIsClampedToTheDeviceLimitAndTheTorqueUsesTheClampedValue) {
  auto m = std::make_unique<ControllerModel>(test::make_controller_model());
  const double mass = m->user_mass_kg;  // stance B = 0.05 N·m·s/(rad·kg) → 0.05 · mass absolute
  for (const double limit : {1.0, 2.5, 1000.0}) {
    m->device.joints[0].damping_limit_Nms_per_rad = limit;
    JointLawState law;
    law.mode = JointMode::kStance;  // settled: no blend
    std::uint32_t flags = 0;
    const double theta = 0.2, theta_dot = 1.5, s = 0.3;
    const JointCommand c = joint_command(joint_view(*m, 0), mass, m->device, 0, JointMode::kStance,
                                         {s, 1.0, 0.0, 1.1}, {theta, theta_dot, true, true}, 0.005,
                                         law, flags);
    const double wanted_b = 0.05 * mass;
    const double b = std::min(wanted_b, limit);  // by hand
    EXPECT_DOUBLE_EQ(c.damping_Nms_per_rad, b) << "limit " << limit;
    EXPECT_EQ((flags & bit(StatusFlag::kParameterLimited)) != 0, wanted_b > limit) << limit;
    // τ = −K(θ − θ_eq) − Bθ̇ with the test model's knee at s (toe-off 0.62 at 1 m/s).
    const double x = s / 0.62;
    const double k = mass * (3.0 * (1.0 + 0.5 * x) + 0.2), eq = 0.15 + 0.1 * x;
    EXPECT_NEAR(c.torque_Nm, std::clamp(-k * (theta - eq) - b * theta_dot,
                                        -m->device.joints[0].torque_limit_Nm,
                                        m->device.joints[0].torque_limit_Nm),
                1e-9)
        << "limit " << limit;
  }
}

}  // namespace
}  // namespace legtune::control
