#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "legtune/control/controller.hpp"
#include "legtune/core/error.hpp"
#include "simple_walker.hpp"
#include "support/test_models.hpp"

namespace legtune::control {
namespace {

using test::SimpleWalker;

bool has(const ControllerOutputs& o, StatusFlag f) {
  return (o.status_flags & bit(f)) != 0;
}

double wrapped_error(double a, double b) {
  double e = a - b;
  return e - std::round(e);
}

struct Fixture {
  std::unique_ptr<ControllerModel> model =
      std::make_unique<ControllerModel>(test::make_controller_model());
  std::unique_ptr<Controller> controller = std::make_unique<Controller>(*model);
  SimpleWalker walker;
  double t = 0.0;
  ControllerOutputs step(ControllerInputs in) {
    ControllerOutputs out;
    controller->step(in, out);
    t += in.dt_s;
    return out;
  }
  ControllerOutputs walk() { return step(walker.at(t)); }
  void walk_for(double seconds) {
    while (t < seconds) walk();
  }
};

TEST(Controller, RejectsInvalidModelAtConstruction) {
  ControllerModel m = test::make_controller_model();
  m.device.load_on_N = 10.0;  // below load_off_N
  EXPECT_THROW(Controller c(m), Error);
}

TEST(Controller, SteadyWalkingTracksPhaseAndGaitEvents) {
  Fixture f;
  f.walk_for(5 * f.walker.period_s);
  double sq = 0.0;
  int n = 0, stance_mismatch = 0;
  while (f.t < 12 * f.walker.period_s) {
    const double true_phase = f.walker.phase(f.t);
    const ControllerOutputs o = f.walk();
    const double e = wrapped_error(o.phase, true_phase);
    sq += e * e;
    ++n;
    EXPECT_FALSE(has(o, StatusFlag::kPhaseFallback));
    EXPECT_EQ(o.status_flags & kFaultMask, 0u);
    const bool true_stance = true_phase < f.walker.toe_off;
    const bool stance = o.joints[0].mode == JointMode::kStance;
    EXPECT_EQ(o.joints[0].mode, o.joints[1].mode);
    if (stance != true_stance) ++stance_mismatch;
  }
  EXPECT_LT(std::sqrt(sq / n), 0.02);
  // Load thresholds make the switches a few ticks late, never more.
  EXPECT_LT(stance_mismatch, 7 * 4);
}

TEST(Controller, StartsPassiveAndFallsBackToTimeBasedPhase) {
  Fixture f;
  const ControllerOutputs first = f.walk();
  EXPECT_EQ(first.joints[0].mode, JointMode::kSafe);
  EXPECT_EQ(first.joints[0].stiffness_Nm_per_rad, 0.0);
  EXPECT_TRUE(has(first, StatusFlag::kPhaseFallback));
  // A thigh that does not move: the phase is time-based and keeps running (no portrait).
  ControllerInputs in = f.walker.at(0.0);
  in.thigh_velocity_rad_s = 0.0;
  double last = -1.0;
  for (int k = 0; k < 100; ++k) {
    in.load_N = 700.0;
    const ControllerOutputs o = f.step(in);
    EXPECT_TRUE(has(o, StatusFlag::kPhaseFallback));
    EXPECT_GE(o.phase, last);
    last = o.phase;
  }
  EXPECT_GT(last, 0.3);
}

TEST(Controller, InvalidJointInputIsSafeWithinOneTickAndRecoversSmoothly) {
  Fixture f;
  f.walk_for(4 * f.walker.period_s);
  ControllerInputs in = f.walker.at(f.t);
  in.knee_angle_rad = std::numeric_limits<double>::quiet_NaN();
  const ControllerOutputs bad = f.step(in);
  EXPECT_EQ(bad.joints[0].mode, JointMode::kSafe);
  EXPECT_EQ(bad.joints[0].stiffness_Nm_per_rad, 0.0);
  EXPECT_NEAR(bad.joints[0].torque_Nm,
              -f.model->device.joints[0].safe_damping_Nms_per_rad * in.knee_velocity_rad_s, 1e-12);
  EXPECT_TRUE(has(bad, StatusFlag::kKneeInputInvalid));
  EXPECT_TRUE(has(bad, StatusFlag::kKneeSafe));
  EXPECT_NE(bad.joints[1].mode, JointMode::kSafe);  // the ankle is unaffected
  // Valid again: the knee stays safe until inputs were valid for the hold time, then ramps its
  // parameters in (no step from K = 0 to the stance stiffness).
  const DeviceSettings& d = f.model->device;
  int safe_ticks = 0;
  double max_k_step = 0.0, last_k = 0.0, target_k = 0.0;
  for (int k = 0; k < 200; ++k) {
    const ControllerOutputs o = f.walk();
    if (o.joints[0].mode == JointMode::kSafe) ++safe_ticks;
    max_k_step = std::max(max_k_step, std::abs(o.joints[0].stiffness_Nm_per_rad - last_k));
    target_k = std::max(target_k, o.joints[0].stiffness_Nm_per_rad);
    last_k = o.joints[0].stiffness_Nm_per_rad;
  }
  // The tick that completes the hold is already out of safe mode.
  EXPECT_EQ(safe_ticks, static_cast<int>(std::round(d.fault_recovery_hold_s / f.walker.dt_s)) - 1);
  EXPECT_LT(max_k_step, 0.1 * target_k);
  // Out of range counts the same as NaN.
  ControllerInputs in2 = f.walker.at(f.t);
  in2.ankle_angle_rad = 2.0;
  const ControllerOutputs bad2 = f.step(in2);
  EXPECT_EQ(bad2.joints[1].mode, JointMode::kSafe);
  EXPECT_TRUE(has(bad2, StatusFlag::kAnkleInputInvalid));
  EXPECT_NE(bad2.joints[0].mode, JointMode::kSafe);
}

TEST(Controller, StaleOrInvalidTimingPutsBothJointsInSafeMode) {
  Fixture f;
  f.walk_for(3 * f.walker.period_s);
  for (double dt : {0.2, 0.0, -0.01, std::numeric_limits<double>::infinity()}) {
    ControllerInputs in = f.walker.at(f.t);
    in.dt_s = dt;
    ControllerOutputs o;
    f.controller->step(in, o);
    EXPECT_EQ(o.joints[0].mode, JointMode::kSafe) << dt;
    EXPECT_EQ(o.joints[1].mode, JointMode::kSafe) << dt;
    EXPECT_NE(o.status_flags & kFaultMask, 0u) << dt;
  }
  ControllerInputs in = f.walker.at(f.t);
  in.dt_s = 0.2;
  EXPECT_TRUE(has(f.step(in), StatusFlag::kInputStale));
}

TEST(Controller, StuckAngleSensorIsDetectedWithinAWindow) {
  Fixture f;
  f.walk_for(3 * f.walker.period_s);
  while (std::abs(f.walker.at(f.t).knee_velocity_rad_s) < 2.0) f.walk();  // the knee moves fast
  const double stuck = f.walker.at(f.t).knee_angle_rad;
  int ticks = 0;
  bool detected = false;
  while (!detected && ticks < 100) {
    ControllerInputs in = f.walker.at(f.t);
    in.knee_angle_rad = stuck;  // the encoder froze while the velocity says the knee moves
    const ControllerOutputs o = f.step(in);
    ++ticks;
    detected = o.joints[0].mode == JointMode::kSafe && has(o, StatusFlag::kSensorInconsistent);
  }
  EXPECT_TRUE(detected);
  EXPECT_LE(ticks * f.walker.dt_s, 2 * f.model->device.consistency_window_s + 0.01);
}

TEST(Controller, FuzzedInputsGiveBoundedOutputs) {
  Fixture f;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double specials[] = {nan, inf, -inf, 1e300, -1e300, 1e6, -1e6, 0.0};
  ControllerInputs held = f.walker.at(0.0);
  const DeviceSettings& d = f.model->device;
  double time = 0.0;
  for (int k = 0; k < 40000; ++k) {
    double dt = 0.005 * (0.5 + u(rng));  // jittered period
    if (u(rng) < 0.01) dt = specials[static_cast<std::size_t>(u(rng) * 8)];
    time += std::isfinite(dt) && dt > 0 && dt < 1 ? dt : 0.005;
    ControllerInputs in = f.walker.at(time);
    in.dt_s = dt;
    in.speed_mps = 0.5 + 1.2 * u(rng);
    in.incline_deg = -15 + 30 * u(rng);
    double* fields[] = {&in.knee_angle_rad,
                        &in.ankle_angle_rad,
                        &in.knee_velocity_rad_s,
                        &in.ankle_velocity_rad_s,
                        &in.thigh_angle_rad,
                        &in.thigh_velocity_rad_s,
                        &in.load_N,
                        &in.speed_mps,
                        &in.incline_deg};
    double* held_fields[] = {&held.knee_angle_rad,
                             &held.ankle_angle_rad,
                             &held.knee_velocity_rad_s,
                             &held.ankle_velocity_rad_s,
                             &held.thigh_angle_rad,
                             &held.thigh_velocity_rad_s,
                             &held.load_N,
                             &held.speed_mps,
                             &held.incline_deg};
    bool knee_special = false;
    for (std::size_t i = 0; i < 9; ++i) {
      const double r = u(rng);
      if (r < 0.01) {
        *fields[i] = specials[static_cast<std::size_t>(u(rng) * 8)];
        if (i == 0 || i == 2)
          knee_special = !std::isfinite(*fields[i]) || std::abs(*fields[i]) > 1e5;
      } else if (r < 0.03) {
        *fields[i] = *held_fields[i];  // stuck sensor
      } else if (r < 0.04) {
        *fields[i] *= 1.0 + 5.0 * u(rng);  // a wild but finite reading
      }
    }
    if (u(rng) < 0.001) in.mode_request = static_cast<ModeRequest>(static_cast<int>(u(rng) * 4));
    if (u(rng) < 0.3) held = in;
    ControllerOutputs o;
    f.controller->step(in, o);
    EXPECT_TRUE(std::isfinite(o.phase));
    EXPECT_GE(o.phase, 0.0);
    EXPECT_LE(o.phase, 1.0);
    for (std::size_t j = 0; j < 2; ++j) {
      const JointCommand& c = o.joints[j];
      const JointLimits& lim = d.joints[j];
      ASSERT_TRUE(std::isfinite(c.torque_Nm) && std::isfinite(c.stiffness_Nm_per_rad) &&
                  std::isfinite(c.damping_Nms_per_rad) && std::isfinite(c.equilibrium_rad))
          << "tick " << k;
      EXPECT_LE(std::abs(c.torque_Nm), lim.torque_limit_Nm);
      EXPECT_GE(c.stiffness_Nm_per_rad, 0.0);
      EXPECT_LE(c.stiffness_Nm_per_rad, lim.stiffness_limit_Nm_per_rad);
      EXPECT_GE(c.damping_Nms_per_rad, 0.0);
      EXPECT_LE(c.damping_Nms_per_rad, lim.damping_limit_Nms_per_rad);
      EXPECT_LT(std::abs(c.equilibrium_rad), 1e6);
    }
    if (knee_special) {
      EXPECT_EQ(o.joints[0].mode, JointMode::kSafe) << "tick " << k;
      EXPECT_NE(o.status_flags & kFaultMask, 0u);
    }
  }
}

/// τ at fixed θ, θ̇ from a commanded triple.
double torque_of(const JointCommand& c, double theta, double theta_dot) {
  return -c.stiffness_Nm_per_rad * (theta - c.equilibrium_rad) - c.damping_Nms_per_rad * theta_dot;
}

TEST(Controller, StanceSwingTransitionsRespectTheStatedTorqueJumpBound) {
  // Knee angle and velocity frozen: only the gait state (from load and thigh) changes, so any
  // torque step comes from the transition. Bound per tick: dt/T_blend · |τ_to − τ_from| plus the
  // target's own change over the tick.
  Fixture f;
  const double theta = 0.45, theta_dot = 0.3;  // between the references, torques within limits
  auto frozen = [&](double t) {
    ControllerInputs in = f.walker.at(t);
    in.knee_angle_rad = theta;
    in.knee_velocity_rad_s = theta_dot;
    return in;
  };
  f.t = 0;
  while (f.t < 4 * f.walker.period_s || f.walker.phase(f.t) < 0.3) f.step(frozen(f.t));
  const ControllerModel& m = *f.model;
  const JointLimits& lim = m.device.joints[0];
  // The stride period the phase estimator measured: ticks between the last two heel strikes.
  double period = f.walker.period_s;
  int ticks_since_heel_strike = 0;
  auto target_torque = [&](JointMode mode, double phase) {
    if (mode == JointMode::kStance) {
      const ImpedanceParams p = evaluate_stance(view(m.stance[0]), phase, 1.0, 0.0);
      return -p.stiffness * m.user_mass_kg * (theta - p.equilibrium) -
             p.damping * m.user_mass_kg * theta_dot;
    }
    // Swing: PD tracking of θ_d and its velocity.
    const SwingReference r = evaluate_swing_reference(view(m.swing[0]), phase, 1.0, 0.0);
    return -lim.swing_stiffness_Nm_per_rad * (theta - r.angle) -
           lim.swing_damping_Nms_per_rad * (theta_dot - r.rate_per_cycle / period);
  };
  const double ratio = f.walker.dt_s / m.device.transition_blend_s;
  ControllerOutputs prev = f.step(frozen(f.t));
  double prev_target = target_torque(prev.joints[0].mode, prev.phase);
  double from = prev.joints[0].torque_Nm;
  int transitions = 0;
  double largest_unblended_jump = 0.0, largest_step = 0.0;
  while (f.t < 10 * f.walker.period_s) {
    const ControllerOutputs o = f.step(frozen(f.t));
    ++ticks_since_heel_strike;
    if (o.joints[0].mode == JointMode::kStance && prev.joints[0].mode == JointMode::kSwing) {
      period = ticks_since_heel_strike * f.walker.dt_s;
      ticks_since_heel_strike = 0;
    }
    const double target = target_torque(o.joints[0].mode, o.phase);
    if (o.joints[0].mode != prev.joints[0].mode) {
      ++transitions;
      from = prev.joints[0].torque_Nm;
      largest_unblended_jump = std::max(largest_unblended_jump, std::abs(target - from));
      prev_target = target;  // the target's change across the switch is the blend's job
    }
    const double step = std::abs(o.joints[0].torque_Nm - prev.joints[0].torque_Nm);
    const double bound = ratio * std::abs(target - from) + std::abs(target - prev_target) + 1e-9;
    if (transitions >= 2) {  // from the second transition on, `period` is the measured one
      EXPECT_LE(step, bound) << "t = " << f.t;
    }
    EXPECT_NEAR(torque_of(o.joints[0], theta, theta_dot), o.joints[0].torque_Nm, 1e-9);
    largest_step = std::max(largest_step, step);
    prev = o;
    prev_target = target;
  }
  EXPECT_GE(transitions, 10);
  // Without blending the switch would jump by the whole difference: the bound is not vacuous.
  EXPECT_GT(largest_unblended_jump, 3.0 * largest_step);
}

TEST(Controller, ModelSwapHappensBetweenTicksAndRampsWithoutJump) {
  Fixture f;
  const double theta = 0.4, theta_dot = 0.0;
  auto frozen = [&](double t) {
    ControllerInputs in = f.walker.at(t);
    in.knee_angle_rad = theta;
    in.knee_velocity_rad_s = theta_dot;
    return in;
  };
  // Invalid offers are refused and change nothing.
  ControllerModel bad = test::make_controller_model(2.0);
  bad.user_mass_kg = -1.0;
  EXPECT_EQ(f.controller->offer_model(bad), OfferStatus::kInvalid);
  EXPECT_STREQ(f.controller->last_offer_issue().field.data(), "user_mass_kg");

  while (f.t < 4 * f.walker.period_s) f.step(frozen(f.t));
  while (f.walker.phase(f.t) < 0.15 || f.walker.phase(f.t) > 0.2)
    f.step(frozen(f.t));  // mid-stance, no blend running
  auto stiff = std::make_unique<ControllerModel>(test::make_controller_model(2.0));
  ControllerOutputs prev = f.step(frozen(f.t));
  ASSERT_EQ(prev.joints[0].mode, JointMode::kStance);
  ASSERT_EQ(f.controller->offer_model(*stiff), OfferStatus::kAccepted);
  const double ramp = f.model->device.model_ramp_time_s;
  const double ratio = f.walker.dt_s / ramp;
  const double from = prev.joints[0].torque_Nm;
  double prev_target = 0.0, largest_step = 0.0;
  int ramp_ticks = 0;
  for (int k = 0; k < static_cast<int>(ramp / f.walker.dt_s) + 5; ++k) {
    const ControllerOutputs o = f.step(frozen(f.t));
    ASSERT_EQ(o.joints[0].mode, JointMode::kStance);
    const ImpedanceParams p = evaluate_stance(view(stiff->stance[0]), o.phase, 1.0, 0.0);
    const double target = -p.stiffness * stiff->user_mass_kg * (theta - p.equilibrium);
    if (k == 0) prev_target = target;
    const double step = std::abs(o.joints[0].torque_Nm - prev.joints[0].torque_Nm);
    EXPECT_LE(step, ratio * std::abs(target - from) + std::abs(target - prev_target) + 1e-9);
    largest_step = std::max(largest_step, step);
    if (has(o, StatusFlag::kModelRamping)) ++ramp_ticks;
    if (k == 0) {
      EXPECT_TRUE(has(o, StatusFlag::kModelRamping));  // swapped in at the very next tick
    }
    if (k > ramp / f.walker.dt_s + 1) {
      EXPECT_NEAR(o.joints[0].torque_Nm, target, 1e-9);
    }
    prev = o;
    prev_target = target;
  }
  EXPECT_NEAR(ramp_ticks, ramp / f.walker.dt_s, 1.0);
  // The ramp is what kept the steps small: the new model's torque differs from the old one by
  // many times the largest step (an instant swap would make one step the whole difference).
  EXPECT_GT(std::abs(prev_target - from), 10.0 * largest_step);
}

TEST(Controller, SitStandModeChangesOnlyWhenQuietAndStanding) {
  Fixture f;
  f.walk_for(4 * f.walker.period_s);
  // Requested while walking: refused (pending) as long as the thigh moves.
  for (int k = 0; k < 100; ++k) {
    ControllerInputs in = f.walker.at(f.t);
    in.mode_request = ModeRequest::kSitStand;
    const ControllerOutputs o = f.step(in);
    EXPECT_EQ(o.activity, ActivityMode::kWalk);
    EXPECT_TRUE(has(o, StatusFlag::kModeChangePending));
  }
  // Standing still on the leg: after quiet_time_s the mode changes, with a blend.
  ControllerInputs stand = f.walker.at(0.0);
  stand.thigh_angle_rad = 0.02;
  stand.thigh_velocity_rad_s = stand.knee_velocity_rad_s = stand.ankle_velocity_rad_s = 0.0;
  stand.knee_angle_rad = 0.05;
  stand.ankle_angle_rad = 0.0;
  stand.load_N = 700.0;
  for (int k = 0; k < 200; ++k) f.step(stand);  // settle (the jump to standing trips the checks)
  stand.mode_request = ModeRequest::kSitStand;
  const DeviceSettings& d = f.model->device;
  int ticks = 0;
  ControllerOutputs o;
  ControllerOutputs prev = f.step(stand);
  do {
    o = f.step(stand);
    ++ticks;
    EXPECT_LE(std::abs(o.joints[0].torque_Nm - prev.joints[0].torque_Nm), 10.0);
    prev = o;
  } while (o.activity != ActivityMode::kSitStand && ticks < 200);
  EXPECT_EQ(o.activity, ActivityMode::kSitStand);
  EXPECT_NEAR(ticks * f.walker.dt_s, d.quiet_time_s, 2 * f.walker.dt_s);
  EXPECT_EQ(o.joints[0].mode, JointMode::kSitStand);
  EXPECT_NEAR(o.phase, f.model->sit_stand_phase.phase(0.02), 1e-12);
  // Sitting down: phase follows the thigh, the knee equilibrium depends on the knee velocity.
  ControllerInputs sit = stand;
  sit.thigh_angle_rad = 0.7;
  sit.knee_angle_rad = 0.8;
  sit.knee_velocity_rad_s = 0.0;
  for (int k = 0; k < 100; ++k) o = f.step(sit);
  const double eq_still = o.joints[0].equilibrium_rad;
  sit.knee_velocity_rad_s = 1.0;
  sit.thigh_velocity_rad_s = 1.0e-3;
  for (int k = 0; k < 100; ++k) o = f.step(sit);
  EXPECT_NEAR(o.phase, 0.5, 1e-12);
  EXPECT_GT(o.joints[0].equilibrium_rad, eq_still + 0.05);
  // Back to walking is refused while seated half-way, even if quiet.
  sit.knee_velocity_rad_s = 0.0;
  sit.mode_request = ModeRequest::kWalk;
  for (int k = 0; k < 100; ++k) o = f.step(sit);
  EXPECT_EQ(o.activity, ActivityMode::kSitStand);
  stand.mode_request = ModeRequest::kWalk;
  for (int k = 0; k < 100; ++k) o = f.step(stand);
  EXPECT_EQ(o.activity, ActivityMode::kWalk);
}

TEST(Controller, TaskOutsideTheTrainedRangeIsClampedAndFlagged) {
  Fixture f;
  f.walk_for(3 * f.walker.period_s);
  ControllerInputs in = f.walker.at(f.t);
  in.speed_mps = 2.5;
  in.incline_deg = -20;
  const ControllerOutputs a = f.step(in);
  EXPECT_TRUE(has(a, StatusFlag::kTaskClamped));
  EXPECT_EQ(a.status_flags & kFaultMask, 0u);
}

}  // namespace
}  // namespace legtune::control

namespace legtune::control {
namespace {

TEST(Controller, ConcurrentOffersNeverTearTheRunningModel) {
  // One thread steps (the loop), another keeps offering two different valid models. Every tick
  // must run a whole model: outputs bounded and the stiffness equal to one of the two models'.
  auto a = std::make_unique<ControllerModel>(test::make_controller_model(1.0));
  auto b = std::make_unique<ControllerModel>(test::make_controller_model(1.7));
  auto c = std::make_unique<Controller>(*a);
  std::atomic<bool> done{false};
  std::atomic<int> accepted{0};
  std::thread writer([&] {
    for (int k = 0; !done.load(); ++k) {
      if (c->offer_model(k % 2 ? *a : *b) == OfferStatus::kAccepted) accepted.fetch_add(1);
      std::this_thread::yield();
    }
  });
  SimpleWalker walker;
  ControllerOutputs out;
  int ramping = 0;
  for (int k = 0; k < 2000000 && (k < 20000 || accepted.load() < 30); ++k) {
    c->step(walker.at((k % 20000) * walker.dt_s), out);
    ASSERT_TRUE(std::isfinite(out.joints[0].torque_Nm));
    ASSERT_LE(std::abs(out.joints[0].torque_Nm), a->device.joints[0].torque_limit_Nm);
    if (has(out, StatusFlag::kModelRamping)) ++ramping;
  }
  done.store(true);
  writer.join();
  EXPECT_GE(accepted.load(), 30);
  EXPECT_GT(ramping, 40);  // swaps did happen while stepping
  const double k0 = c->active_model().stance[0].stiffness.values[0];
  EXPECT_TRUE(k0 == a->stance[0].stiffness.values[0] || k0 == b->stance[0].stiffness.values[0]);
}

}  // namespace
}  // namespace legtune::control
