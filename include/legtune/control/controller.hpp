#pragma once
#include <array>
#include <atomic>

#include "legtune/control/controller_io.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/control/joint_law.hpp"
#include "legtune/control/phase_estimator.hpp"

// The hybrid knee-ankle controller (docs/controller.md).
//
// Each tick runs these stages in order (step() names them):
//   validate inputs   time, shared (thigh, load, task) and per-joint readings: range, finiteness,
//                     stuck sensors; the task clamped to the trained range; load hysteresis;
//   select activity   walk ↔ sit-stand, only when quiet and standing;
//   estimate phase    walking: thigh phase portrait and stance/swing; sit-stand: thigh angle;
//   joint commands    per joint: safe mode on a fault (held until inputs are valid again), else
//                     the activity's mode, then the one control law (joint_law.hpp: target, blend,
//                     limits), the same function the open-loop assessment calls.
//
// Walking: stance (leg loaded) commands the fitted impedance K, θ_eq, B at the estimated phase and
// the task; swing follows the kinematic reference θ_d(s, χ) as a stiff impedance (per-joint swing
// gains of the device settings, θ_eq = θ_d): every mode commands the same (K, B, θ_eq) triple.
// Stance → swing when the load falls below load_off_N past min_swing_phase; swing → stance at load
// onset (above load_on_N), which is the heel strike that re-anchors the phase.
// Sit-stand: phase from the thigh angle, impedance with the velocity-dependent equilibrium.
// Transitions (stance ↔ swing, walk ↔ sit-stand, out of safe mode, to a new model) blend K, P =
// Kθ_eq and B linearly from the last commanded values, so at fixed θ, θ̇ the blend itself changes
// the torque by at most dt / T_blend · |τ_target − τ_from| per tick. Entry into safe mode is
// immediate.
//
// A model is handed over by offer_model() from any one other thread (lock-free, realtime_tools
// style): it is validated there, copied into the free slot, and step() swaps it in at the start of
// the next tick when no ramp is in progress; its parameters then ramp in over model_ramp_time_s.

namespace legtune::control {

enum class OfferStatus { kAccepted, kInvalid, kBusy };

class Controller {
 private:
  struct ConsistencyCheck {
    bool started = false;
    double elapsed_s = 0.0, start_angle = 0.0, integral = 0.0, last_velocity = 0.0;
    /// true when, at a window's end, the angle's change disagrees with ∫ velocity.
    bool update(double angle, double velocity, double dt, const DeviceSettings& d) noexcept;
  };
  struct PerJoint {
    JointLawState law;
    double valid_for_s = 0.0;  // time with valid inputs since the last fault
    bool faulted = true;       // start passive: ramp in once inputs have been valid for a while
    ConsistencyCheck consistency;
  };

 public:
  /// Everything step() changes and nothing of the models: a copy taken with tick_state() and put
  /// back with restore_tick_state() makes the controller continue bit for bit as it did from
  /// there (the virtual leg's warm-up checkpoint, legtune_save_state). reset() gives a fresh one.
  struct TickState {
    std::array<PerJoint, 2> joints{};
    ConsistencyCheck thigh_consistency{};
    PhaseEstimator phase_estimator{};
    ActivityMode activity = ActivityMode::kWalk;
    bool loaded = false;
    bool in_swing = false;
    double phase = 0.0;
    double quiet_for_s = 0.0;
  };

  /// Validates the model (throws legtune::Error naming field, value and bound).
  explicit Controller(const ControllerModel& model);
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// One control tick. Real-time safe: noexcept, no allocation, no locks, bounded time.
  void step(const ControllerInputs& in, ControllerOutputs& out) noexcept;

  /// Offers a new model (validated here, in the caller's thread). kBusy if another offer is being
  /// written concurrently; a pending, not yet swapped offer is replaced. Never blocks step().
  OfferStatus offer_model(const ControllerModel& model) noexcept;
  /// Last validation result of offer_model (for messages).
  const ValidationIssue& last_offer_issue() const noexcept { return offer_issue_; }

  /// Back to the state after construction (safe mode, then ramp in), keeping the active model.
  void reset() noexcept;
  const TickState& tick_state() const noexcept { return tick_; }
  /// Only between ticks, under the model the state was taken with.
  void restore_tick_state(const TickState& state) noexcept { tick_ = state; }
  const ControllerModel& active_model() const noexcept { return slots_[active_]; }

 private:
  /// What the input stage found this tick.
  struct CheckedInputs {
    double dt = 0.0;          ///< s, 0 when invalid, at most the stale timeout
    bool shared_values_ok = false;
    bool shared_ok = false;   ///< shared values ok, timing ok, thigh consistent
    std::array<bool, 2> joint_ok{};  ///< the joint's own and the shared inputs are ok
    std::array<JointState, 2> joints{};
    double speed_mps = 1.0, incline_deg = 0.0;  ///< clamped to the trained range
  };

  void take_pending_model() noexcept;
  CheckedInputs validate_inputs(const ControllerInputs& in, const ControllerModel& m,
                                std::uint32_t& flags) noexcept;
  void select_activity(const ControllerInputs& in, const ControllerModel& m,
                       const CheckedInputs& c, std::uint32_t& flags) noexcept;
  void estimate_phase(const ControllerInputs& in, const ControllerModel& m, const CheckedInputs& c,
                      std::uint32_t& flags) noexcept;
  JointMode joint_mode(PerJoint& j, bool inputs_ok, double dt, const DeviceSettings& d) noexcept;

  std::array<ControllerModel, 2> slots_;
  int active_ = 0;
  std::atomic<int> offer_state_{0};
  ValidationIssue offer_issue_;

  TickState tick_;
};

}  // namespace legtune::control
