#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "legtune/control/controller.hpp"
#include "legtune/core/units.hpp"
#include "simple_walker.hpp"

// The controller's torque law, tick by tick, against numbers worked out by hand from a model
// whose impedance is constant in phase and task (so the expected value needs no evaluator):
//
//   stance      τ = −K m (θ − θ_eq) − B m θ̇                       (K, B per kg; m the user's mass)
//   swing       τ = −K_s (θ − θ_d) − B_s (θ̇ − θ̇_d),  θ̇_d = dθ_d/ds / T   (θ_eq = θ_d + B_s/K_s θ̇_d)
//   sit-stand   τ = −K m (θ − e₁ − f e₂) − B m θ̇,  f = clamp(θ̇ / θ̇_sat, 0, 1) at the knee
//   blends      K, P = K θ_eq and B move linearly from the last commanded values to the target
//
// at joint velocities up to ~2.5 rad/s, so a wrong damping term, a missing mass or a flipped
// feed-forward changes the torque by newtons, not by rounding. Worked example (knee, stance):
// θ = 0.45 rad, θ̇ = 1.2 rad/s → −3·80·0.25 − 0.05·80·1.2 = −64.8 N·m.

namespace legtune::control {
namespace {

constexpr double kMass = 80.0;
// Stance, per kg: knee, ankle.
constexpr double kStanceK[2] = {3.0, 5.0}, kStanceEq[2] = {0.2, 0.05}, kStanceB[2] = {0.05, 0.03};
// Swing reference θ_d = mean + c cos 2πs + d sin 2πs (rad).
constexpr double kSwingMean[2] = {0.5, 0.0}, kSwingC[2] = {-0.28, 0.1}, kSwingD[2] = {-0.35, 0.12};
// Sit-stand, per kg: K, B, e₁, e₂ (the ankle's e₂ is unused: its equilibrium is velocity-free).
constexpr double kSitK[2] = {1.5, 2.0}, kSitB[2] = {0.1, 0.08}, kSitE1[2] = {0.6, 0.05},
                 kSitE2[2] = {0.3, 0.4}, kSaturation = 1.0;

GaitModel hand_model() {
  GaitModel g;
  for (int j = 0; j < 2; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const Joint joint = j == 0 ? Joint::kKnee : Joint::kAnkle;
    StanceJointModel& s = g.stance[i];
    s.joint = joint;
    s.order = 4;
    s.speeds_mps = {0.8, 1.2};
    s.inclines_deg = {-10.0, 10.0};
    for (int node = 0; node < 4; ++node) {
      s.toe_off_phase.push_back(0.6);
      // Constant polynomials: only the P̃0 coefficient is set.
      const double k[5] = {kStanceK[j], 0, 0, 0, 0}, p[5] = {kStanceK[j] * kStanceEq[j], 0, 0, 0, 0},
                   b[5] = {kStanceB[j], 0, 0, 0, 0};
      s.stiffness.insert(s.stiffness.end(), k, k + 5);
      s.equilibrium_torque.insert(s.equilibrium_torque.end(), p, p + 5);
      s.damping.insert(s.damping.end(), b, b + 5);
    }
    s.stiffness_min.assign(5, 0.5);
    s.damping_min.assign(5, 0.0);
    s.damping_max.assign(5, 1.0);

    SwingJointModel& w = g.swing[i];
    w.joint = joint;
    w.speed_degree = 2;
    w.incline_degree = 3;
    w.weights.assign(static_cast<std::size_t>(kFourierFunctions * 12), 0.0);
    // Bernstein bases sum to one: the same weight on every (a, b) is a task-free coefficient.
    for (int ab = 0; ab < 12; ++ab) {
      w.weights[static_cast<std::size_t>(0 * 12 + ab)] = kSwingMean[j];
      w.weights[static_cast<std::size_t>(1 * 12 + ab)] = kSwingC[j];
      w.weights[static_cast<std::size_t>(2 * 12 + ab)] = kSwingD[j];
    }

    SitStandJointModel& t = g.sit_stand[i];
    t.joint = joint;
    t.order = 4;
    t.stiffness = {kSitK[j], 0, 0, 0, 0};
    t.damping = {kSitB[j], 0, 0, 0, 0};
    t.equilibrium_torque_1 = {kSitK[j] * kSitE1[j], 0, 0, 0, 0};
    t.equilibrium_torque_2 = {kSitK[j] * kSitE2[j], 0, 0, 0, 0};
    t.saturation_velocity_rad_s = kSaturation;
    t.velocity_direction = 1.0;
    t.velocity_dependent = j == 0;
  }
  g.sit_stand_phase = {1.4, 0.0};
  return g;
}

/// The commanded triple as K, P = Kθ_eq, B (absolute units).
struct Kpb {
  double k, p, b;
};

double swing_reference(int j, double s) {
  return kSwingMean[j] + kSwingC[j] * std::cos(2 * kPi * s) + kSwingD[j] * std::sin(2 * kPi * s);
}
double swing_reference_rate(int j, double s) {  // dθ_d/ds, rad per cycle
  return 2 * kPi * (-kSwingC[j] * std::sin(2 * kPi * s) + kSwingD[j] * std::cos(2 * kPi * s));
}

/// The hand-computed target of joint j in `mode`.
Kpb target(const DeviceSettings& d, int j, JointMode mode, double phase, double period_s,
           double velocity) {
  switch (mode) {
    case JointMode::kStance:
      return {kStanceK[j] * kMass, kStanceK[j] * kMass * kStanceEq[j], kStanceB[j] * kMass};
    case JointMode::kSwing: {
      const JointLimits& l = d.joints[static_cast<std::size_t>(j)];
      const double rate = swing_reference_rate(j, phase) / period_s;
      return {l.swing_stiffness_Nm_per_rad,
              l.swing_stiffness_Nm_per_rad * swing_reference(j, phase) +
                  l.swing_damping_Nms_per_rad * rate,
              l.swing_damping_Nms_per_rad};
    }
    case JointMode::kSitStand: {
      const double f = j == 0 ? std::clamp(velocity / kSaturation, 0.0, 1.0) : 0.0;
      return {kSitK[j] * kMass, kSitK[j] * kMass * (kSitE1[j] + f * kSitE2[j]), kSitB[j] * kMass};
    }
    case JointMode::kSafe:
      break;
  }
  return {0.0, 0.0, d.joints[static_cast<std::size_t>(j)].safe_damping_Nms_per_rad};
}

double torque_of(const Kpb& c, double theta, double theta_dot) {
  return -c.k * theta + c.p - c.b * theta_dot;
}

/// Follows the blends the way the controller documents them, from the outputs alone: on a mode
/// change the weight restarts at 0 and grows by dt / duration per tick (the model ramp out of
/// safe mode, the transition blend otherwise), mixing the last commanded triple with the target.
struct BlendTracker {
  double weight = 1.0, duration = 1.0;
  Kpb from{0, 0, 0};
  JointMode mode = JointMode::kSafe;
  Kpb last{0, 0, 0};

  Kpb expected(const DeviceSettings& d, JointMode now, const Kpb& to, double dt) {
    if (now != mode) {
      if (now != JointMode::kSafe) {
        weight = 0.0;
        duration = mode == JointMode::kSafe ? d.model_ramp_time_s : d.transition_blend_s;
        from = last;
      }
      mode = now;
    }
    if (now == JointMode::kSafe) weight = 1.0;
    if (weight >= 1.0) return to;
    weight = std::min(1.0, weight + dt / duration);
    return {(1 - weight) * from.k + weight * to.k, (1 - weight) * from.p + weight * to.p,
            (1 - weight) * from.b + weight * to.b};
  }
};

struct Checked {
  int ticks[4] = {0, 0, 0, 0};  // per JointMode, both joints, outside blends
  int blend_ticks = 0;
  double largest_blend_effect_Nm = 0.0;  // |blended τ − target τ|: the blend is not a no-op
};

/// Runs `inputs(t)` through a controller and checks every tick against the hand law.
template <class Inputs>
void run_and_check(const Inputs& inputs, double seconds, Checked& c) {
  auto model = std::make_unique<ControllerModel>(compile_controller_model(hand_model(), kMass));
  auto controller = std::make_unique<Controller>(*model);
  const DeviceSettings& d = model->device;
  BlendTracker blend[2];
  double t = 0.0, period = d.default_stride_period_s;
  int ticks_since_heel_strike = 0, heel_strikes = 0;
  JointMode last_mode = JointMode::kSafe;
  while (t < seconds) {
    const ControllerInputs in = inputs(t);
    ControllerOutputs out;
    controller->step(in, out);
    t += in.dt_s;
    // The stride period the estimator uses: ticks between the last two heel strikes.
    ++ticks_since_heel_strike;
    if (out.joints[0].mode == JointMode::kStance && last_mode == JointMode::kSwing) {
      period = ticks_since_heel_strike * in.dt_s;
      ticks_since_heel_strike = 0;
      ++heel_strikes;
    }
    last_mode = out.joints[0].mode;
    EXPECT_EQ(out.status_flags & (kFaultMask | bit(StatusFlag::kTorqueLimited) |
                                  bit(StatusFlag::kParameterLimited)),
              0u)
        << "t = " << t;
    const double theta[2] = {in.knee_angle_rad, in.ankle_angle_rad};
    const double theta_dot[2] = {in.knee_velocity_rad_s, in.ankle_velocity_rad_s};
    for (int j = 0; j < 2; ++j) {
      const JointCommand& cmd = out.joints[static_cast<std::size_t>(j)];
      const Kpb to = target(d, j, cmd.mode, out.phase, period, theta_dot[j]);
      BlendTracker& bt = blend[j];
      const bool blending = bt.weight < 1.0 || cmd.mode != bt.mode;
      const Kpb want = bt.expected(d, cmd.mode, to, in.dt_s);
      bt.last = {cmd.stiffness_Nm_per_rad, cmd.stiffness_Nm_per_rad * cmd.equilibrium_rad,
                 cmd.damping_Nms_per_rad};
      // Before the first measured stride the period is the estimator's default, not ours:
      // score swing once a heel strike has closed a stride seen from its start.
      if (cmd.mode == JointMode::kSwing && heel_strikes < 2) continue;
      if (cmd.mode == JointMode::kSafe) continue;  // covered by controller_test.cpp
      const double tau = torque_of(want, theta[j], theta_dot[j]);
      ASSERT_NEAR(cmd.torque_Nm, tau, 1e-9 * (1 + std::abs(tau)))
          << "joint " << j << " mode " << static_cast<int>(cmd.mode) << " t = " << t
          << (blending ? " (blending)" : "");
      ASSERT_NEAR(cmd.stiffness_Nm_per_rad, want.k, 1e-9 * want.k) << "t = " << t;
      ASSERT_NEAR(cmd.damping_Nms_per_rad, want.b, 1e-12 + 1e-9 * want.b) << "t = " << t;
      if (blending) {
        ++c.blend_ticks;
        c.largest_blend_effect_Nm = std::max(
            c.largest_blend_effect_Nm, std::abs(tau - torque_of(to, theta[j], theta_dot[j])));
      } else {
        ++c.ticks[static_cast<int>(cmd.mode)];
      }
    }
  }
}

/// Walking with knee and ankle moving on their own (consistent angle and velocity, up to
/// ~2.5 rad/s at the knee), so the law is exercised at velocities far from zero in every mode.
ControllerInputs walking(const test::SimpleWalker& w, double t) {
  ControllerInputs in = w.at(t);
  const double wk = 2 * kPi / 0.7, wa = 2 * kPi / 0.9;
  in.knee_angle_rad = 0.45 + 0.25 * std::sin(wk * t);
  in.knee_velocity_rad_s = 0.25 * wk * std::cos(wk * t);
  in.ankle_angle_rad = 0.05 + 0.15 * std::sin(wa * t);
  in.ankle_velocity_rad_s = 0.15 * wa * std::cos(wa * t);
  return in;
}

TEST(TorqueLaw, StanceSwingAndBlendsAtNonZeroVelocityMatchTheHandLaw) {
  test::SimpleWalker w;
  Checked c;
  run_and_check([&](double t) { return walking(w, t); }, 10 * w.period_s, c);
  std::printf("checked ticks: stance %d, swing %d, blending %d; largest blend effect %.1f N·m\n",
              c.ticks[0], c.ticks[1], c.blend_ticks, c.largest_blend_effect_Nm);
  // Both joints in both modes for several strides, and the blends.
  EXPECT_GT(c.ticks[static_cast<int>(JointMode::kStance)], 2 * 1000);
  EXPECT_GT(c.ticks[static_cast<int>(JointMode::kSwing)], 2 * 600);
  EXPECT_GT(c.blend_ticks, 2 * 7 * 12);
  // Blending matters: mid-blend the torque is far from the new target's.
  EXPECT_GT(c.largest_blend_effect_Nm, 10.0);
}

TEST(TorqueLaw, SitStandDampingAndVelocityDependentEquilibriumMatchTheHandLaw) {
  // Standing quiet on the leg with a sit-stand request: the mode changes after quiet_time_s.
  // Then the user sits down: the thigh flexes at 0.5 rad/s and the knee velocity sweeps −0.3 to
  // 1.3 rad/s, through all three pieces of f (0, linear, saturated at 1).
  const double sit_start = 1.0;
  auto inputs = [&](double t) {
    ControllerInputs in;
    in.mode_request = ModeRequest::kSitStand;
    in.load_N = 700.0;
    in.thigh_angle_rad = 0.02;
    in.knee_angle_rad = 0.05;
    if (t > sit_start) {
      const double u = t - sit_start, w = 2 * kPi;
      in.thigh_angle_rad = 0.02 + 0.5 * u;
      in.thigh_velocity_rad_s = 0.5;
      in.knee_angle_rad = 0.05 + 0.5 * u + 0.8 / w * (1 - std::cos(w * u));
      in.knee_velocity_rad_s = 0.5 + 0.8 * std::sin(w * u);
      in.ankle_angle_rad = 0.1 * std::sin(3 * u);
      in.ankle_velocity_rad_s = 0.3 * std::cos(3 * u);
    }
    return in;
  };
  Checked c;
  run_and_check(inputs, sit_start + 1.5, c);
  std::printf("checked ticks: stance %d, sit-stand %d, blending %d\n", c.ticks[0], c.ticks[2],
              c.blend_ticks);
  EXPECT_GT(c.ticks[static_cast<int>(JointMode::kSitStand)], 2 * 300);
}

}  // namespace
}  // namespace legtune::control
