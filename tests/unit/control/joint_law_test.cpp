// The one control law (control/joint_law.hpp) against torques computed by hand from the test
// model's defining formulas (test_models.hpp), and the proof that the controller and the open-loop
// assessment command the same torque at the same state.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "legtune/assess/open_loop.hpp"
#include "legtune/control/controller.hpp"
#include "legtune/control/joint_law.hpp"
#include "simple_walker.hpp"
#include "support/test_models.hpp"

namespace legtune::control {
namespace {

// The test model's knee, by hand (make_gait_model, stiffness scale 1): stance K(x) = 3(1 + 0.5x)
// + 0.2v, θ_eq = 0.15 + 0.001γ + 0.1x, B = 0.05, x = s / toe_off, toe_off = 0.62 − 0.05(v − 1);
// swing θ_d = 0.5 + 0.45 cos 2π(s − 0.72) + 0.05·B₃(γ̂), B₃ the last cubic Bernstein polynomial.
double knee_toe_off(double v) { return 0.62 - 0.05 * (v - 1.0); }
double knee_swing_angle(double s, double incline) {
  const double g = (incline + 10.0) / 20.0;
  return 0.5 + 0.45 * std::cos(2 * kPi * (s - 0.72)) + 0.05 * g * g * g;
}
double knee_swing_rate(double s) { return -0.45 * 2 * kPi * std::sin(2 * kPi * (s - 0.72)); }

/// Swing: −K_sw(θ − θ_d) − B_sw(θ̇ − θ̇_d), θ̇_d = dθ_d/ds / T, device gains.
double hand_swing_torque(double s, double incline, double theta, double theta_dot, double period,
                         const JointLimits& lim) {
  return -lim.swing_stiffness_Nm_per_rad * (theta - knee_swing_angle(s, incline)) -
         lim.swing_damping_Nms_per_rad * (theta_dot - knee_swing_rate(s) / period);
}

/// Stance: mass × (−K(θ − θ_eq) − Bθ̇).
double hand_stance_torque(double s, double v, double incline, double theta, double theta_dot,
                          double mass) {
  const double x = s / knee_toe_off(v);
  const double k = 3.0 * (1.0 + 0.5 * x) + 0.2 * v;
  const double eq = 0.15 + 0.001 * incline + 0.1 * x;
  return mass * (-k * (theta - eq) - 0.05 * theta_dot);
}

TEST(JointLaw, SwingAndStanceCommandsAreTheHandComputedTorques) {
  const auto m = std::make_unique<ControllerModel>(test::make_controller_model());
  const JointLimits& lim = m->device.joints[0];
  struct Point {
    double s, v, incline, theta, theta_dot, period;
  };
  for (const Point& p : {Point{0.70, 1.0, 0.0, 0.8, 2.0, 1.1}, Point{0.85, 1.2, 5.0, 0.5, -3.0, 0.9},
                         Point{0.95, 0.8, -10.0, 0.1, -1.0, 1.3}}) {
    JointLawState law;
    law.mode = JointMode::kSwing;  // settled in swing: no blend
    std::uint32_t flags = 0;
    const JointCommand c =
        joint_command(joint_view(*m, 0), m->user_mass_kg, m->device, 0, JointMode::kSwing,
                      {p.s, p.v, p.incline, p.period}, {p.theta, p.theta_dot, true, true}, 0.005,
                      law, flags);
    EXPECT_NEAR(c.torque_Nm,
                hand_swing_torque(p.s, p.incline, p.theta, p.theta_dot, p.period, lim), 1e-9);
    EXPECT_EQ(flags, 0u);
  }
  for (const Point& p : {Point{0.05, 1.0, 0.0, 0.1, 0.5, 1.1}, Point{0.3, 1.2, 10.0, 0.3, -0.2, 1.0},
                         Point{0.5, 0.8, -5.0, 0.2, 0.0, 1.2}}) {
    JointLawState law;
    law.mode = JointMode::kStance;
    std::uint32_t flags = 0;
    const JointCommand c =
        joint_command(joint_view(*m, 0), m->user_mass_kg, m->device, 0, JointMode::kStance,
                      {p.s, p.v, p.incline, p.period}, {p.theta, p.theta_dot, true, true}, 0.005,
                      law, flags);
    EXPECT_NEAR(c.torque_Nm,
                hand_stance_torque(p.s, p.v, p.incline, p.theta, p.theta_dot, m->user_mass_kg),
                1e-9);
  }
}

TEST(JointLaw, TransitionBlendsKPAndBLinearlyFromTheLastCommand) {
  const auto m = std::make_unique<ControllerModel>(test::make_controller_model());
  const JointLimits& lim = m->device.joints[0];
  const double mass = m->user_mass_kg, dt = 0.01, theta = 0.4, theta_dot = 1.0, period = 1.1;
  JointLawState law;
  law.mode = JointMode::kStance;
  std::uint32_t flags = 0;
  const double s0 = 0.55, s1 = 0.65;  // toe-off at 0.62 (1.0 m/s)
  joint_command(joint_view(*m, 0), mass, m->device, 0, JointMode::kStance, {s0, 1.0, 0.0, period},
                {theta, theta_dot, true, true}, dt, law, flags);
  const JointCommand c =
      joint_command(joint_view(*m, 0), mass, m->device, 0, JointMode::kSwing,
                    {s1, 1.0, 0.0, period}, {theta, theta_dot, true, true}, dt, law, flags);
  // By hand: the stance command at s0 (K, P = Kθ_eq, B) and the swing target at s1, weight
  // w = dt / T_blend of the target after one tick.
  const double x = s0 / knee_toe_off(1.0);
  const double k_from = mass * (3.0 * (1.0 + 0.5 * x) + 0.2);
  const double p_from = k_from * (0.15 + 0.1 * x), b_from = mass * 0.05;
  const double k_to = lim.swing_stiffness_Nm_per_rad, b_to = lim.swing_damping_Nms_per_rad;
  const double eq_to = knee_swing_angle(s1, 0.0) + b_to / k_to * knee_swing_rate(s1) / period;
  const double w = dt / m->device.transition_blend_s;
  const double k = (1 - w) * k_from + w * k_to, b = (1 - w) * b_from + w * b_to;
  const double p = (1 - w) * p_from + w * k_to * eq_to;
  EXPECT_NEAR(c.stiffness_Nm_per_rad, k, 1e-9);
  EXPECT_NEAR(c.torque_Nm, -k * theta + p - b * theta_dot, 1e-9);
  EXPECT_TRUE(law.blend.active());
  EXPECT_EQ(law.blend.kind, BlendKind::kTransition);
  EXPECT_EQ(flags & bit(StatusFlag::kModelRamping), 0u);  // a transition is not a model ramp
}

/// A reference cycle with known angles and velocities (the test model's swing shape).
assess::ReferenceTask knee_reference(double period) {
  assess::ReferenceTask ref;
  ref.task = walking_task(1.0, 0.0);
  ref.stride_period_s = period;
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    const double s = phase_at(k);
    for (auto& j : ref.joints) {
      j.angle[static_cast<Eigen::Index>(k)] = 0.45 + 0.4 * std::cos(2 * kPi * (s - 0.7));
      j.velocity[static_cast<Eigen::Index>(k)] =
          -0.4 * 2 * kPi / period * std::sin(2 * kPi * (s - 0.7));
    }
  }
  return ref;
}

TEST(JointLaw, TheAssessmentCommandsTheControllersSwingTorque) {
  const double period = 1.2;
  const GaitModel g = test::make_gait_model();
  const assess::AssessSettings settings;  // default device, 75 kg: what `legtune export` produces
  const assess::ReferenceTask ref = knee_reference(period);
  const assess::OpenLoopRun r = assess::run_open_loop(g, {ref}, settings);
  const assess::OpenLoopJoint& knee = r.tasks[0].joints[0];
  const JointLimits& lim = settings.device.joints[0];
  const double mass = settings.user_mass_kg;
  // Away from the transitions (the blend lasts 0.04 s, 5 of 150 points at 1.2 s): the hand law.
  for (std::size_t k : {100u, 120u, 140u}) {
    const double s = phase_at(k);
    const auto i = static_cast<Eigen::Index>(k);
    EXPECT_NEAR(knee.torque[i] * mass,
                hand_swing_torque(s, 0.0, ref.joints[0].angle[i], ref.joints[0].velocity[i],
                                  period, lim),
                1e-9)
        << "phase " << s;
  }
  for (std::size_t k : {20u, 50u, 80u}) {
    const double s = phase_at(k);
    const auto i = static_cast<Eigen::Index>(k);
    EXPECT_NEAR(knee.torque[i],
                hand_stance_torque(s, 1.0, 0.0, ref.joints[0].angle[i],
                                   ref.joints[0].velocity[i], 1.0),
                1e-12)
        << "phase " << s;
  }
  // At the first swing point the torque is blended, not the jump to the swing target.
  const std::size_t first_swing = static_cast<std::size_t>(std::ceil(knee_toe_off(1.0) * 150));
  const auto i = static_cast<Eigen::Index>(first_swing);
  const double target = hand_swing_torque(phase_at(first_swing), 0.0, ref.joints[0].angle[i],
                                          ref.joints[0].velocity[i], period, lim);
  const double stance_end = knee.torque[i - 1] * mass;
  const double w = period / 150 / settings.device.transition_blend_s;
  EXPECT_GT(std::abs(target - stance_end), 5.0);  // the jump the old assessment showed
  EXPECT_LT(std::abs(knee.torque[i] * mass - stance_end), 0.5 * std::abs(target - stance_end));
  EXPECT_GT(w, 0.0);
}

TEST(JointLaw, ControllerAndAssessmentCommandTheSameTorqueAtTheSameState) {
  // The controller walks; at settled swing and stance ticks its torque is the hand-computed law at
  // its own phase and measured stride period, and the law the assessment calls gives the same.
  const auto model = std::make_unique<ControllerModel>(test::make_controller_model());
  Controller controller(*model);
  test::SimpleWalker walker;
  const JointLimits& lim = model->device.joints[0];
  double t = 0.0, period = walker.period_s;
  int since_heel_strike = 0, since_switch = 0, checked_swing = 0, checked_stance = 0;
  JointMode last = JointMode::kSafe;
  ControllerOutputs o;
  while (t < 8 * walker.period_s) {
    const ControllerInputs in = walker.at(t);
    controller.step(in, o);
    t += in.dt_s;
    ++since_heel_strike;
    ++since_switch;
    const JointMode mode = o.joints[0].mode;
    if (mode != last) {
      if (mode == JointMode::kStance && last == JointMode::kSwing) {
        period = since_heel_strike * walker.dt_s;
        since_heel_strike = 0;
      }
      since_switch = 0;
      last = mode;
    }
    if (t < 3 * walker.period_s || since_switch < 20 || (o.status_flags & ~0u) != 0) continue;
    const double theta = in.knee_angle_rad, theta_dot = in.knee_velocity_rad_s;
    double hand = 0.0;
    if (mode == JointMode::kSwing) {
      hand = hand_swing_torque(o.phase, 0.0, theta, theta_dot, period, lim);
      ++checked_swing;
    } else if (mode == JointMode::kStance) {
      hand = hand_stance_torque(o.phase, 1.0, 0.0, theta, theta_dot, model->user_mass_kg);
      ++checked_stance;
    } else {
      continue;
    }
    EXPECT_NEAR(o.joints[0].torque_Nm, hand, 1e-6) << "t = " << t;
    JointLawState law;
    law.mode = mode;
    std::uint32_t flags = 0;
    const JointCommand c = joint_command(joint_view(*model, 0), model->user_mass_kg,
                                         model->device, 0, mode, {o.phase, 1.0, 0.0, period},
                                         {theta, theta_dot, true, true}, walker.dt_s, law, flags);
    EXPECT_NEAR(c.torque_Nm, o.joints[0].torque_Nm, 1e-6) << "t = " << t;
  }
  EXPECT_GT(checked_swing, 50);
  EXPECT_GT(checked_stance, 50);
}

}  // namespace
}  // namespace legtune::control
