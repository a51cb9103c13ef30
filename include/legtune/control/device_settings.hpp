#pragma once
#include <array>
#include <string_view>

#include "legtune/core/units.hpp"

// The device settings of the leg: limits, timing and thresholds of the real-time controller, all in
// ABSOLUTE units (N·m, N·m/rad, N·m·s/rad, rad, s, N), unlike the per-kg model. They travel inside
// the exported package so the leg runs with exactly the limits the package was validated against.
// The defaults are generic starting points, not a device's: a device's settings are a file
// (io/device_settings_file.hpp). The Open-Source Leg's, devices/open_source_leg.json, is what the
// program exports with (io/builtin_device_settings.hpp); its knee swing damping (25, chosen with
// the virtual leg, docs/simulation.md) differs from the generic 3 below.

namespace legtune::control {

struct JointLimits {
  /// |commanded torque| ≤ this. Default: ~1.5 × the largest able-bodied per-kg moment of the joint
  /// (knee ~1 N·m/kg, ankle ~1.6 N·m/kg at 1.2 m/s) for a 100 kg user, rounded.
  double torque_limit_Nm = 150.0;
  /// 0 ≤ commanded stiffness ≤ this. Stance fits stay below ~8 N·m/(rad·kg); 100 kg → 800.
  double stiffness_limit_Nm_per_rad = 1000.0;
  /// 0 ≤ commanded damping ≤ this. Stance fits stay below ~0.2 N·m·s/(rad·kg); 100 kg → 20.
  double damping_limit_Nms_per_rad = 25.0;
  /// Plausible sensor range of the joint angle: readings outside are a fault, not a motion.
  double angle_min_rad = deg_to_rad(-20.0);
  double angle_max_rad = deg_to_rad(140.0);
  /// |velocity| above this is a fault (no human joint turns at 1500 °/s ≈ 26 rad/s).
  double velocity_limit_rad_s = deg_to_rad(1500.0);
  // No clamp on θ_eq: the law is τ = −Kθ + P − Bθ̇ (P = Kθ_eq), and where a fit's K is small its
  // θ_eq = P/K can lie far outside the range of motion while the torque is ordinary (the fits'
  // range rows keep θ_eq in each joint's range on their grid, docs/fitting.md, but a model is not
  // required to). Clamping θ_eq would change the torque; the torque limit is what bounds it.
  /// Swing tracking: θ_d is followed as a stiff impedance (K_swing, B_swing), not a position loop,
  /// so every mode commands the same (K, B, θ_eq) triple the leg's impedance driver accepts.
  double swing_stiffness_Nm_per_rad = 150.0;
  double swing_damping_Nms_per_rad = 3.0;
  /// Safe mode is damping only: τ = −B_safe θ̇, a passive resistance that can never inject energy.
  double safe_damping_Nms_per_rad = 5.0;
};

/// Default limits of the knee (flexion +) and the ankle (dorsiflexion +), radians.
JointLimits default_knee_limits();
JointLimits default_ankle_limits();

struct DeviceSettings {
  std::array<JointLimits, 2> joints = {default_knee_limits(), default_ankle_limits()};
  /// Inputs older than this (dt_s larger) are stale: 10 ticks at 200 Hz. At peak swing velocity
  /// (~7 rad/s) 50 ms of stale data is ~20° of error: beyond that the target is unreliable.
  double stale_input_timeout_s = 0.05;
  /// A new model, or the return from safe mode, ramps its parameters in over this time.
  double model_ramp_time_s = 0.2;
  /// Stance ↔ swing and mode changes blend parameters over this time (see docs/controller.md for
  /// the per-tick torque bound it gives: dt / blend · |τ_to − τ_from|).
  double transition_blend_s = 0.04;
  /// Load hysteresis: loaded above on, unloaded below off (a 60–100 kg user weighs 590–980 N, so
  /// these are 5–15 % of body weight: early enough for timing, far above sensor noise).
  double load_on_N = 80.0;
  double load_off_N = 40.0;
  /// Plausible load range; outside is a sensor fault.
  double load_min_N = -500.0;
  double load_max_N = 5000.0;
  /// Plausible thigh angle (flexion + from vertical) and velocity range.
  double thigh_angle_min_rad = deg_to_rad(-90.0);
  double thigh_angle_max_rad = deg_to_rad(150.0);
  double thigh_velocity_limit_rad_s = deg_to_rad(1500.0);
  /// Swing may begin only past this phase (a brief unloading in early stance is not a toe-off).
  double min_swing_phase = 0.35;
  /// A faulted joint stays in safe mode until inputs have been valid for this long.
  double fault_recovery_hold_s = 0.1;
  /// Stuck-sensor check: over each window, the change Δθ of an angle must agree with the integral
  /// of its velocity: |Δθ − ∫θ̇ dt| ≤ tolerance_rad + tolerance_fraction · |Δθ|. A frozen angle
  /// (Δθ = 0) is caught once the velocity says the joint moved more than tolerance_rad (~6°).
  double consistency_window_s = 0.1;
  double consistency_tolerance_rad = deg_to_rad(6.0);
  double consistency_tolerance_fraction = 0.3;
  /// Mode changes (walk ↔ sit-stand) wait until |thigh velocity| and |knee velocity| stay below
  /// this for quiet_time_s: a transition never happens in the middle of a motion.
  double quiet_velocity_rad_s = deg_to_rad(20.0);
  double quiet_time_s = 0.2;
  /// Phase estimation: below this thigh range over the last stride the phase portrait is not
  /// trusted and the phase is time-based from the last stride period.
  double min_thigh_range_rad = deg_to_rad(10.0);
  double default_stride_period_s = 1.1;
  double min_stride_period_s = 0.5;
  double max_stride_period_s = 3.0;
};

/// How a device setting is written in a settings file: as inside (SI), or radians as degrees.
enum class FileUnit { kSi, kDegrees };

/// One device setting: its name inside (SI, the member's name), its key in a settings file, the
/// file's unit, and the range every valid package holds it in (SI). Ranges that relate two
/// settings (load_on_N above load_off_N, swing gains within the joint's limits, …) are checked
/// after the fields, by the validator.
struct DeviceFieldInfo {
  std::string_view name;
  std::string_view file_key;
  FileUnit unit;
  double min, max;
};

/// The one list of a joint's limits, in model.bin's order: the settings file, the binary package
/// and the validator walk it. F is called as f(info, value) for each field.
template <class F, class L>
void visit_joint_limit_fields(F&& f, L& l) {
  constexpr double kAngle = 7.0;  // rad: no joint or sensor range is wider than a turn
  f(DeviceFieldInfo{"torque_limit_Nm", "torque_limit_Nm", FileUnit::kSi, 1.0, 1000.0},
    l.torque_limit_Nm);
  f(DeviceFieldInfo{"stiffness_limit_Nm_per_rad", "stiffness_limit_Nm_per_rad", FileUnit::kSi,
                    1.0, 1e5},
    l.stiffness_limit_Nm_per_rad);
  f(DeviceFieldInfo{"damping_limit_Nms_per_rad", "damping_limit_Nms_per_rad", FileUnit::kSi, 0.1,
                    1e3},
    l.damping_limit_Nms_per_rad);
  f(DeviceFieldInfo{"angle_min_rad", "angle_min_deg", FileUnit::kDegrees, -kAngle, kAngle},
    l.angle_min_rad);
  f(DeviceFieldInfo{"angle_max_rad", "angle_max_deg", FileUnit::kDegrees, -kAngle, kAngle},
    l.angle_max_rad);
  f(DeviceFieldInfo{"velocity_limit_rad_s", "velocity_limit_deg_s", FileUnit::kDegrees, 0.1, 200.0},
    l.velocity_limit_rad_s);
  f(DeviceFieldInfo{"swing_stiffness_Nm_per_rad", "swing_stiffness_Nm_per_rad", FileUnit::kSi, 0.0,
                    1e5},
    l.swing_stiffness_Nm_per_rad);
  f(DeviceFieldInfo{"swing_damping_Nms_per_rad", "swing_damping_Nms_per_rad", FileUnit::kSi, 0.0,
                    1e3},
    l.swing_damping_Nms_per_rad);
  f(DeviceFieldInfo{"safe_damping_Nms_per_rad", "safe_damping_Nms_per_rad", FileUnit::kSi, 0.0,
                    1e3},
    l.safe_damping_Nms_per_rad);
}

/// The one list of the settings shared by both joints, in model.bin's order (after the joints').
template <class F, class D>
void visit_device_fields(F&& f, D& d) {
  constexpr double kAngle = 7.0;
  using enum FileUnit;
  f(DeviceFieldInfo{"stale_input_timeout_s", "stale_input_timeout_s", kSi, 1e-3, 1.0},
    d.stale_input_timeout_s);
  f(DeviceFieldInfo{"model_ramp_time_s", "model_ramp_time_s", kSi, 1e-3, 5.0}, d.model_ramp_time_s);
  f(DeviceFieldInfo{"transition_blend_s", "transition_blend_s", kSi, 1e-3, 1.0},
    d.transition_blend_s);
  f(DeviceFieldInfo{"load_on_N", "load_on_N", kSi, -100.0, 3000.0}, d.load_on_N);
  f(DeviceFieldInfo{"load_off_N", "load_off_N", kSi, -100.0, 2000.0}, d.load_off_N);
  f(DeviceFieldInfo{"load_min_N", "load_min_N", kSi, -1e5, 1e5}, d.load_min_N);
  f(DeviceFieldInfo{"load_max_N", "load_max_N", kSi, -1e5, 1e5}, d.load_max_N);
  f(DeviceFieldInfo{"thigh_angle_min_rad", "thigh_angle_min_deg", kDegrees, -kAngle, kAngle},
    d.thigh_angle_min_rad);
  f(DeviceFieldInfo{"thigh_angle_max_rad", "thigh_angle_max_deg", kDegrees, -kAngle, kAngle},
    d.thigh_angle_max_rad);
  f(DeviceFieldInfo{"thigh_velocity_limit_rad_s", "thigh_velocity_limit_deg_s", kDegrees, 0.1,
                    200.0},
    d.thigh_velocity_limit_rad_s);
  f(DeviceFieldInfo{"min_swing_phase", "min_swing_phase", kSi, 0.0, 0.9}, d.min_swing_phase);
  f(DeviceFieldInfo{"fault_recovery_hold_s", "fault_recovery_hold_s", kSi, 0.0, 10.0},
    d.fault_recovery_hold_s);
  f(DeviceFieldInfo{"consistency_window_s", "consistency_window_s", kSi, 0.01, 1.0},
    d.consistency_window_s);
  f(DeviceFieldInfo{"consistency_tolerance_rad", "consistency_tolerance_deg", kDegrees, 0.0, 10.0},
    d.consistency_tolerance_rad);
  f(DeviceFieldInfo{"consistency_tolerance_fraction", "consistency_tolerance_fraction", kSi, 0.0,
                    10.0},
    d.consistency_tolerance_fraction);
  f(DeviceFieldInfo{"quiet_velocity_rad_s", "quiet_velocity_deg_s", kDegrees, 0.0, 10.0},
    d.quiet_velocity_rad_s);
  f(DeviceFieldInfo{"quiet_time_s", "quiet_time_s", kSi, 0.0, 10.0}, d.quiet_time_s);
  f(DeviceFieldInfo{"min_thigh_range_rad", "min_thigh_range_deg", kDegrees, 0.0, 3.0},
    d.min_thigh_range_rad);
  f(DeviceFieldInfo{"default_stride_period_s", "default_stride_period_s", kSi, 0.1, 20.0},
    d.default_stride_period_s);
  f(DeviceFieldInfo{"min_stride_period_s", "min_stride_period_s", kSi, 0.1, 10.0},
    d.min_stride_period_s);
  f(DeviceFieldInfo{"max_stride_period_s", "max_stride_period_s", kSi, 0.1, 20.0},
    d.max_stride_period_s);
}

}  // namespace legtune::control
