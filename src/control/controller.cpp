#include "legtune/control/controller.hpp"

#include <algorithm>
#include <cmath>

namespace legtune::control {
namespace {

// offer_state_ values: who owns the free slot.
constexpr int kSlotFree = 0;     // nobody: an offer may start writing
constexpr int kSlotWriting = 1;  // an offer is copying a model into it
constexpr int kSlotReady = 2;    // a validated model waits for the next tick
constexpr int kSlotTaken = 3;    // step() is swapping it in

/// The sit-stand phase above which the user is considered standing (a mode change to walking
/// is allowed only then).
constexpr double kStandingSitStandPhase = 0.9;

bool finite_in(double x, double lo, double hi) noexcept {
  return std::isfinite(x) && x >= lo && x <= hi;
}

bool holds(const ControllerModel& m, ActivityMode a) noexcept {
  return a == ActivityMode::kWalk ? m.activities.walking : m.activities.sit_stand;
}

/// Walking if the model holds it, else sit-stand (a model holds at least one: validate()).
ActivityMode first_activity(const ControllerModel& m) noexcept {
  return holds(m, ActivityMode::kWalk) ? ActivityMode::kWalk : ActivityMode::kSitStand;
}

}  // namespace

bool Controller::ConsistencyCheck::update(double angle, double velocity, double dt,
                                          const DeviceSettings& d) noexcept {
  if (!started) {
    *this = ConsistencyCheck{true, 0.0, angle, 0.0, velocity};
    return false;
  }
  integral += 0.5 * (velocity + last_velocity) * dt;  // trapezoid: exact for linear velocity
  last_velocity = velocity;
  elapsed_s += dt;
  if (elapsed_s < d.consistency_window_s) return false;
  const double change = angle - start_angle;
  const bool inconsistent =
      std::abs(change - integral) >
      d.consistency_tolerance_rad + d.consistency_tolerance_fraction * std::abs(change);
  start_angle = angle;
  integral = 0.0;
  elapsed_s = 0.0;
  return inconsistent;
}

Controller::Controller(const ControllerModel& model) {
  require_valid(validate(model), "Controller");
  slots_[0] = model;
  tick_.activity = first_activity(model);
}

OfferStatus Controller::offer_model(const ControllerModel& model) noexcept {
  offer_issue_ = validate(model);
  if (!offer_issue_.ok()) return OfferStatus::kInvalid;
  int expected = kSlotFree;
  if (!offer_state_.compare_exchange_strong(expected, kSlotWriting, std::memory_order_acquire)) {
    expected = kSlotReady;  // replace an offer the loop has not taken yet
    if (!offer_state_.compare_exchange_strong(expected, kSlotWriting, std::memory_order_acquire)) {
      return OfferStatus::kBusy;
    }
  }
  slots_[static_cast<std::size_t>(1 - active_)] = model;
  offer_state_.store(kSlotReady, std::memory_order_release);
  return OfferStatus::kAccepted;
}

void Controller::take_pending_model() noexcept {
  // Never in the middle of a blend: the new model's ramp starts from settled parameters.
  for (const PerJoint& j : tick_.joints) {
    if (j.law.blend.active()) return;
  }
  int expected = kSlotReady;
  if (!offer_state_.compare_exchange_strong(expected, kSlotTaken, std::memory_order_acq_rel)) {
    return;
  }
  active_ = 1 - active_;
  offer_state_.store(kSlotFree, std::memory_order_release);
  const ControllerModel& m = slots_[static_cast<std::size_t>(active_)];
  // A model without the activity the leg is in: the leg goes to the one it holds, blended in by
  // the model ramp below (an exported model normally holds what the user was doing).
  if (!holds(m, tick_.activity)) {
    tick_.activity = first_activity(m);
    tick_.phase_estimator.reset();
    tick_.in_swing = false;
  }
  const double ramp = m.device.model_ramp_time_s;
  for (PerJoint& j : tick_.joints) {
    if (j.law.mode != JointMode::kSafe) j.law.start_blend(BlendKind::kModelRamp, ramp);
  }
}

void Controller::reset() noexcept {
  tick_.joints = {};
  tick_.thigh_consistency = {};
  tick_.phase_estimator.reset();
  tick_.activity = first_activity(active_model());
  tick_.loaded = false;
  tick_.in_swing = false;
  tick_.phase = 0.0;
  tick_.quiet_for_s = 0.0;
}

Controller::CheckedInputs Controller::validate_inputs(const ControllerInputs& in,
                                                      const ControllerModel& m,
                                                      std::uint32_t& flags) noexcept {
  const DeviceSettings& d = m.device;
  CheckedInputs c;
  // Time.
  const bool dt_valid = std::isfinite(in.dt_s) && in.dt_s > 0.0;
  const bool stale = dt_valid && in.dt_s > d.stale_input_timeout_s;
  c.dt = dt_valid ? std::min(in.dt_s, d.stale_input_timeout_s) : 0.0;
  if (!dt_valid) flags |= bit(StatusFlag::kSharedInputInvalid);
  if (stale) flags |= bit(StatusFlag::kInputStale);

  // Shared inputs: a fault here puts both joints in safe mode.
  c.shared_values_ok =
      finite_in(in.thigh_angle_rad, d.thigh_angle_min_rad, d.thigh_angle_max_rad) &&
      finite_in(in.thigh_velocity_rad_s, -d.thigh_velocity_limit_rad_s,
                d.thigh_velocity_limit_rad_s) &&
      finite_in(in.load_N, d.load_min_N, d.load_max_N) && std::isfinite(in.speed_mps) &&
      std::isfinite(in.incline_deg);
  if (!c.shared_values_ok) flags |= bit(StatusFlag::kSharedInputInvalid);
  c.shared_ok = c.shared_values_ok && dt_valid && !stale;
  if (c.shared_ok &&
      tick_.thigh_consistency.update(in.thigh_angle_rad, in.thigh_velocity_rad_s, c.dt, d)) {
    flags |= bit(StatusFlag::kSensorInconsistent);
    c.shared_ok = false;
  }
  if (!c.shared_ok) tick_.thigh_consistency.started = false;

  // Per-joint inputs.
  const double angle[2] = {in.knee_angle_rad, in.ankle_angle_rad};
  const double velocity[2] = {in.knee_velocity_rad_s, in.ankle_velocity_rad_s};
  for (std::size_t j = 0; j < 2; ++j) {
    const JointLimits& lim = d.joints[j];
    JointState& x = c.joints[j];
    x = {angle[j], velocity[j], finite_in(angle[j], lim.angle_min_rad, lim.angle_max_rad),
         finite_in(velocity[j], -lim.velocity_limit_rad_s, lim.velocity_limit_rad_s)};
    bool ok = x.angle_usable && x.velocity_usable;
    if (!ok) {
      flags |= bit(j == 0 ? StatusFlag::kKneeInputInvalid : StatusFlag::kAnkleInputInvalid);
    } else if (c.dt > 0.0 && tick_.joints[j].consistency.update(angle[j], velocity[j], c.dt, d)) {
      flags |= bit(StatusFlag::kSensorInconsistent);
      ok = false;
    }
    if (!ok || c.dt <= 0.0) tick_.joints[j].consistency.started = false;
    c.joint_ok[j] = ok && c.shared_ok;
  }

  // Task, clamped to the trained range.
  const TaskRange range = trained_range(m);
  c.speed_mps = 0.5 * (range.speed_min_mps + range.speed_max_mps);
  c.incline_deg = 0.5 * (range.incline_min_deg + range.incline_max_deg);
  if (c.shared_values_ok) {
    c.speed_mps = std::clamp(in.speed_mps, range.speed_min_mps, range.speed_max_mps);
    c.incline_deg = std::clamp(in.incline_deg, range.incline_min_deg, range.incline_max_deg);
    if (c.speed_mps != in.speed_mps || c.incline_deg != in.incline_deg) {
      flags |= bit(StatusFlag::kTaskClamped);
    }
  }

  // Load with hysteresis.
  if (c.shared_ok) tick_.loaded = tick_.loaded ? in.load_N > d.load_off_N : in.load_N > d.load_on_N;
  return c;
}

void Controller::select_activity(const ControllerInputs& in, const ControllerModel& m,
                                 const CheckedInputs& c, std::uint32_t& flags) noexcept {
  const DeviceSettings& d = m.device;
  ActivityMode requested = tick_.activity;
  if (in.mode_request == ModeRequest::kWalk) {
    requested = ActivityMode::kWalk;
  } else if (in.mode_request == ModeRequest::kSitStand) {
    requested = ActivityMode::kSitStand;
  } else {
    flags |= bit(StatusFlag::kBadModeRequest);
  }
  if (!holds(m, requested)) {
    // Refused safely: the leg stays where it is and says so every tick the request stands.
    flags |= bit(StatusFlag::kActivityUnavailable);
    requested = tick_.activity;
  }
  if (requested == tick_.activity) {
    tick_.quiet_for_s = 0.0;
    return;
  }
  // Walk ↔ sit-stand only when quiet and standing on the leg.
  const bool quiet = c.shared_ok && c.joint_ok[0] &&
                     std::abs(in.thigh_velocity_rad_s) < d.quiet_velocity_rad_s &&
                     std::abs(in.knee_velocity_rad_s) < d.quiet_velocity_rad_s && tick_.loaded;
  const bool standing = tick_.activity == ActivityMode::kWalk ||
                        m.sit_stand_phase.phase(in.thigh_angle_rad) >= kStandingSitStandPhase;
  tick_.quiet_for_s = quiet && standing ? tick_.quiet_for_s + c.dt : 0.0;
  if (quiet && standing && tick_.quiet_for_s >= d.quiet_time_s) {
    tick_.activity = requested;
    tick_.quiet_for_s = 0.0;
    tick_.phase_estimator.reset();
    tick_.in_swing = false;
  } else {
    flags |= bit(StatusFlag::kModeChangePending);
  }
}

void Controller::estimate_phase(const ControllerInputs& in, const ControllerModel& m,
                                const CheckedInputs& c, std::uint32_t& flags) noexcept {
  if (!c.shared_ok) return;  // hold the last phase
  if (tick_.activity == ActivityMode::kSitStand) {
    tick_.phase = m.sit_stand_phase.phase(in.thigh_angle_rad);
    return;
  }
  const DeviceSettings& d = m.device;
  const bool heel_strike = tick_.in_swing && tick_.loaded;
  if (heel_strike) tick_.in_swing = false;
  const PhaseEstimate e = tick_.phase_estimator.update(in.thigh_angle_rad, c.dt, heel_strike, d);
  tick_.phase = e.phase;
  if (e.fallback) flags |= bit(StatusFlag::kPhaseFallback);
  // Swing needs the stride to be far enough along, by phase or, should the estimate stall, by
  // time (so a stuck phase can never hold the leg in stance forever).
  const bool far_enough = tick_.phase >= d.min_swing_phase ||
                          tick_.phase_estimator.stride_time_s() >=
                              d.min_swing_phase * tick_.phase_estimator.stride_period_s(d);
  if (!tick_.in_swing && !tick_.loaded && far_enough) tick_.in_swing = true;
}

JointMode Controller::joint_mode(PerJoint& j, bool inputs_ok, double dt,
                                 const DeviceSettings& d) noexcept {
  // Safety: a fault puts the joint in safe mode at once; it leaves only after its inputs have been
  // valid for the recovery hold.
  if (!inputs_ok) {
    j.faulted = true;
    j.valid_for_s = 0.0;
  } else if (j.faulted) {
    j.valid_for_s += dt;
    if (j.valid_for_s >= d.fault_recovery_hold_s) j.faulted = false;
  }
  if (j.faulted) return JointMode::kSafe;
  if (tick_.activity == ActivityMode::kSitStand) return JointMode::kSitStand;
  return tick_.in_swing ? JointMode::kSwing : JointMode::kStance;
}

void Controller::step(const ControllerInputs& in, ControllerOutputs& out) noexcept {
  take_pending_model();
  const ControllerModel& m = slots_[static_cast<std::size_t>(active_)];
  std::uint32_t flags = 0;
  const CheckedInputs c = validate_inputs(in, m, flags);
  select_activity(in, m, c, flags);
  estimate_phase(in, m, c, flags);
  const GaitState gait{tick_.phase, c.speed_mps, c.incline_deg,
                       tick_.phase_estimator.stride_period_s(m.device)};
  for (int j = 0; j < 2; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const JointMode mode = joint_mode(tick_.joints[i], c.joint_ok[i], c.dt, m.device);
    out.joints[i] = joint_command(joint_view(m, j), m.user_mass_kg, m.device, j, mode, gait,
                                  c.joints[i], c.dt, tick_.joints[i].law, flags);
  }
  out.phase = tick_.phase;
  out.activity = tick_.activity;
  out.status_flags = flags;
}

}  // namespace legtune::control
