#include "legtune/control/joint_law.hpp"

#include <algorithm>
#include <cmath>

namespace legtune::control {
namespace {

StatusFlag safe_flag(int joint) noexcept {
  return joint == 0 ? StatusFlag::kKneeSafe : StatusFlag::kAnkleSafe;
}

/// Per-kg impedance → absolute.
ImpedanceParams scaled(const ImpedanceParams& p, double mass_kg) noexcept {
  return {p.stiffness * mass_kg, p.damping * mass_kg, p.equilibrium};
}

/// A mode change starts a blend from the last command: none into safe mode (safety first:
/// damping only, at once), the model ramp out of it, the transition blend otherwise. A mode change
/// in the very tick a new model's ramp starts (a model without the activity the leg was in moves
/// it to the one it holds) keeps the model ramp: a forced change of activity, possibly mid-motion,
/// is as slow as a new model, not as quick as a switch made in quiet standing.
void on_mode_change(JointLawState& law, JointMode mode, const DeviceSettings& d) noexcept {
  if (mode == law.mode) return;
  const bool model_ramp_starting = law.blend.kind == BlendKind::kModelRamp && law.blend.weight == 0.0;
  if (mode == JointMode::kSafe) {
    law.blend = Blend{};
  } else if (law.mode == JointMode::kSafe || model_ramp_starting) {
    law.start_blend(BlendKind::kModelRamp, d.model_ramp_time_s);
  } else {
    law.start_blend(BlendKind::kTransition, d.transition_blend_s);
  }
  law.mode = mode;
}

/// K, P, B of the target, moved along the running blend by dt.
struct Kpb {
  double k, p, b;
};
Kpb blended(const ImpedanceParams& target, Blend& blend, double dt) noexcept {
  Kpb x{target.stiffness, target.stiffness * target.equilibrium, target.damping};
  if (!blend.active()) return x;
  blend.weight = std::min(1.0, blend.weight + dt / blend.duration_s);
  const double w = blend.weight;
  x.k = (1.0 - w) * blend.from_k + w * x.k;
  x.p = (1.0 - w) * blend.from_p + w * x.p;
  x.b = (1.0 - w) * blend.from_b + w * x.b;
  return x;
}

}  // namespace

void JointLawState::start_blend(BlendKind kind, double duration_s) noexcept {
  blend = Blend{kind, last_k, last_p, last_b, 0.0, duration_s};
}

ImpedanceParams joint_target(const JointModelView& m, double mass_kg, const JointLimits& lim,
                             JointMode mode, const GaitState& g, const JointState& x,
                             double hold_equilibrium_rad) noexcept {
  switch (mode) {
    case JointMode::kStance:
      return scaled(evaluate_stance(m.stance, g.phase, g.speed_mps, g.incline_deg), mass_kg);
    case JointMode::kSwing: {
      // PD tracking of θ_d written as an impedance: −K(θ − θ_d) − B(θ̇ − θ̇_d) is the triple
      // (K, B, θ_d + (B/K) θ̇_d), with θ̇_d = dθ_d/ds · ds/dt and ds/dt = 1 / stride period.
      const SwingReference r = evaluate_swing_reference(m.swing, g.phase, g.speed_mps, g.incline_deg);
      const double reference_velocity = r.rate_per_cycle / g.stride_period_s;
      const double k = lim.swing_stiffness_Nm_per_rad, b = lim.swing_damping_Nms_per_rad;
      return {k, b, r.angle + (k > 0.0 ? b / k * reference_velocity : 0.0)};
    }
    case JointMode::kSitStand:
      return scaled(evaluate_sit_stand(m.sit_stand, g.phase, x.velocity_rad_s), mass_kg);
    case JointMode::kSafe:
      break;
  }
  return {0.0, lim.safe_damping_Nms_per_rad, x.angle_usable ? x.angle_rad : hold_equilibrium_rad};
}

JointCommand joint_command(const JointModelView& m, double mass_kg, const DeviceSettings& d,
                           int joint, JointMode mode, const GaitState& g, const JointState& x,
                           double dt, JointLawState& law, std::uint32_t& flags) noexcept {
  const JointLimits& lim = d.joints[static_cast<std::size_t>(joint)];
  const ImpedanceParams target = joint_target(m, mass_kg, lim, mode, g, x, law.last_equilibrium);
  on_mode_change(law, mode, d);
  if (law.blend.active() && law.blend.kind == BlendKind::kModelRamp) {
    flags |= bit(StatusFlag::kModelRamping);
  }
  const Kpb c = blended(target, law.blend, dt);
  // Limits and safety.
  const double equilibrium = c.k > 1e-9 ? c.p / c.k : target.equilibrium;
  const double k = std::clamp(c.k, 0.0, lim.stiffness_limit_Nm_per_rad);
  const double b = std::clamp(c.b, 0.0, lim.damping_limit_Nms_per_rad);
  if (k != c.k || b != c.b) flags |= bit(StatusFlag::kParameterLimited);
  const double theta = x.angle_usable ? x.angle_rad : equilibrium;
  const double theta_dot = x.velocity_usable ? x.velocity_rad_s : 0.0;
  double torque = -k * (theta - equilibrium) - b * theta_dot;
  if (!std::isfinite(torque)) torque = 0.0;  // cannot happen with validated inputs; belt and braces
  const double torque_limited = std::clamp(torque, -lim.torque_limit_Nm, lim.torque_limit_Nm);
  if (torque_limited != torque) flags |= bit(StatusFlag::kTorqueLimited);
  if (mode == JointMode::kSafe) flags |= bit(safe_flag(joint));
  law.last_k = k;
  law.last_p = k * equilibrium;
  law.last_b = b;
  law.last_equilibrium = equilibrium;
  return {k, b, equilibrium, torque_limited, mode};
}

}  // namespace legtune::control
