#include "legtune/control/controller_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "legtune/core/error.hpp"

namespace legtune::control {
namespace {

const char* joint_name(int j) {
  return j == 0 ? "knee" : "ankle";
}

/// Records the first broken bound; later checks are skipped once one failed.
class Checker {
 public:
  bool failed() const { return !issue_.ok(); }
  const ValidationIssue& issue() const { return issue_; }

  /// value ∈ [lo, hi] and finite.
  bool in_range(double value, double lo, double hi, const char* fmt, int a = 0, int b = 0) {
    if (failed()) return false;
    if (std::isfinite(value) && value >= lo && value <= hi) return true;
    issue_.status = ModelStatus::kInvalid;
    std::snprintf(issue_.field.data(), issue_.field.size(), fmt, joint_name(a), b);
    issue_.value = value;
    issue_.lo = lo;
    issue_.hi = hi;
    return false;
  }
  bool all_in_range(std::span<const double> v, double lo, double hi, const char* fmt, int j) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!in_range(v[i], lo, hi, fmt, j, static_cast<int>(i))) return false;
    }
    return true;
  }
  bool ascending(std::span<const double> v, const char* fmt, int j) {
    for (std::size_t i = 1; i < v.size(); ++i) {
      if (!in_range(v[i] - v[i - 1], 1e-9, 1e9, fmt, j, static_cast<int>(i))) return false;
    }
    return true;
  }

 private:
  ValidationIssue issue_;
};

constexpr double kAngleBound = 3.2;  // rad: a swing reference beyond ±π is nonsense
// |P| = |K·θ_eq| per kg: the torque offset of the law τ = −Kθ + P − Bθ̇. Able-bodied joint moments
// stay below ~2 N·m/kg; 20 leaves room for any sane fit and catches garbage. (θ_eq itself is not
// bounded: where K is small it is ill-conditioned while the torque is not.)
constexpr double kEquilibriumTorqueBound = 20.0;
constexpr double kCoefficientBound = 1e4;  // per-kg coefficients of a sane fit are ≤ ~1e2
constexpr int kValidationPhasePoints = 21;

void check_stance(Checker& c, const CompiledStance& m, int j) {
  c.in_range(m.order, 0, kMaxPolynomialOrder, "stance[%s].order", j);
  c.in_range(m.speeds_mps.count, 1, kMaxSpeeds, "stance[%s].speeds_mps.size", j);
  c.in_range(m.inclines_deg.count, 1, kMaxInclines, "stance[%s].inclines_deg.size", j);
  if (c.failed()) return;
  const int nodes = m.speeds_mps.count * m.inclines_deg.count;
  const int coeffs = nodes * (m.order + 1);
  c.all_in_range(m.speeds_mps.span(), 0.0, 5.0, "stance[%s].speeds_mps[%d]", j);
  c.all_in_range(m.inclines_deg.span(), -45.0, 45.0, "stance[%s].inclines_deg[%d]", j);
  c.ascending(m.speeds_mps.span(), "stance[%s].speeds_mps[%d] - previous", j);
  c.ascending(m.inclines_deg.span(), "stance[%s].inclines_deg[%d] - previous", j);
  c.in_range(m.toe_off_phase.count, nodes, nodes, "stance[%s].toe_off_phase.size", j);
  c.in_range(m.stiffness.count, coeffs, coeffs, "stance[%s].stiffness.size", j);
  c.in_range(m.equilibrium_torque.count, coeffs, coeffs, "stance[%s].equilibrium_torque.size", j);
  c.in_range(m.damping.count, coeffs, coeffs, "stance[%s].damping.size", j);
  if (c.failed()) return;
  c.all_in_range(m.toe_off_phase.span(), 0.2, 0.95, "stance[%s].toe_off_phase[%d]", j);
  for (const auto* v : {&m.stiffness, &m.equilibrium_torque, &m.damping}) {
    c.all_in_range(v->span(), -kCoefficientBound, kCoefficientBound, "stance[%s].coefficient[%d]",
                   j);
  }
  for (const auto* v : {&m.stiffness_min, &m.damping_min, &m.damping_max}) {
    if (v->count == 0) continue;
    c.in_range(v->count, 2, kMaxConstraintPoints, "stance[%s].constraint.size", j);
    c.all_in_range(v->span(), 0.0, kCoefficientBound, "stance[%s].constraint[%d]", j);
  }
  if (c.failed()) return;
  // The evaluated model at every node and a phase grid: what the leg would command.
  const StanceJointView v = view(m);
  for (int iv = 0; iv < m.speeds_mps.count; ++iv) {
    for (int ig = 0; ig < m.inclines_deg.count; ++ig) {
      const double speed = m.speeds_mps.values[static_cast<std::size_t>(iv)];
      const double incline = m.inclines_deg.values[static_cast<std::size_t>(ig)];
      const double toe_off = evaluate_toe_off(v, speed, incline);
      for (int k = 0; k < kValidationPhasePoints; ++k) {
        const double s = toe_off * k / (kValidationPhasePoints - 1.0);
        const ImpedanceParams p = evaluate_stance(v, s, speed, incline);
        c.in_range(p.stiffness, 1e-6, kCoefficientBound, "stance[%s].K at node %d", j,
                   iv * m.inclines_deg.count + ig);
        c.in_range(p.damping, 0.0, kCoefficientBound, "stance[%s].B at node %d", j,
                   iv * m.inclines_deg.count + ig);
        c.in_range(p.stiffness * p.equilibrium, -kEquilibriumTorqueBound, kEquilibriumTorqueBound,
                   "stance[%s].K*theta_eq at node %d", j, iv * m.inclines_deg.count + ig);
      }
    }
  }
}

void check_swing(Checker& c, const CompiledSwing& m, int j) {
  c.in_range(m.speed_degree, 0, kMaxBernsteinDegree, "swing[%s].speed_degree", j);
  c.in_range(m.incline_degree, 0, kMaxBernsteinDegree, "swing[%s].incline_degree", j);
  c.in_range(m.speed_max_mps - m.speed_min_mps, 1e-6, 5.0, "swing[%s].speed range width", j);
  c.in_range(m.incline_max_deg - m.incline_min_deg, 1e-6, 90.0, "swing[%s].incline range width", j);
  if (c.failed()) return;
  const int n = kFourierFunctions * (m.speed_degree + 1) * (m.incline_degree + 1);
  c.in_range(m.weights.count, n, n, "swing[%s].weights.size", j);
  c.all_in_range(m.weights.span(), -100.0, 100.0, "swing[%s].weights[%d]", j);
  if (c.failed()) return;
  const SwingJointView v = view(m);
  for (int corner = 0; corner < 4; ++corner) {
    const double speed = corner & 1 ? m.speed_max_mps : m.speed_min_mps;
    const double incline = corner & 2 ? m.incline_max_deg : m.incline_min_deg;
    for (int k = 0; k < 50; ++k) {
      c.in_range(evaluate_swing(v, k / 50.0, speed, incline), -kAngleBound, kAngleBound,
                 "swing[%s].theta_d at corner %d", j, corner);
    }
  }
}

void check_sit_stand(Checker& c, const CompiledSitStand& m, int j) {
  c.in_range(m.order, 0, kMaxPolynomialOrder, "sit_stand[%s].order", j);
  if (c.failed()) return;
  const int n = m.order + 1;
  c.in_range(m.stiffness.count, n, n, "sit_stand[%s].stiffness.size", j);
  c.in_range(m.damping.count, n, n, "sit_stand[%s].damping.size", j);
  c.in_range(m.equilibrium_torque_1.count, n, n, "sit_stand[%s].equilibrium_torque_1.size", j);
  c.in_range(m.equilibrium_torque_2.count, n, n, "sit_stand[%s].equilibrium_torque_2.size", j);
  for (const auto* v :
       {&m.stiffness, &m.damping, &m.equilibrium_torque_1, &m.equilibrium_torque_2}) {
    c.all_in_range(v->span(), -kCoefficientBound, kCoefficientBound,
                   "sit_stand[%s].coefficient[%d]", j);
  }
  c.in_range(m.saturation_velocity_rad_s, 1e-3, 100.0, "sit_stand[%s].saturation_velocity_rad_s",
             j);
  c.in_range(std::abs(m.velocity_direction), 1.0, 1.0, "sit_stand[%s].|velocity_direction|", j);
  c.in_range(m.stiffness_min, 0.0, kCoefficientBound, "sit_stand[%s].stiffness_min", j);
  c.in_range(m.damping_min, 0.0, kCoefficientBound, "sit_stand[%s].damping_min", j);
  c.in_range(m.damping_max, m.damping_min, 1e9, "sit_stand[%s].damping_max", j);
  if (c.failed()) return;
  const SitStandJointView v = view(m);
  for (int k = 0; k <= 20; ++k) {
    for (double w : {-2.0, 0.0, 2.0}) {
      const ImpedanceParams p = evaluate_sit_stand(v, k / 20.0, w);
      c.in_range(p.stiffness, 0.0, kCoefficientBound, "sit_stand[%s].K at phase %d/20", j, k);
      c.in_range(p.damping, 0.0, kCoefficientBound, "sit_stand[%s].B at phase %d/20", j, k);
      c.in_range(p.stiffness * p.equilibrium, -kEquilibriumTorqueBound, kEquilibriumTorqueBound,
                 "sit_stand[%s].K*theta_eq at phase %d/20", j, k);
    }
  }
}

void check_limits(Checker& c, const JointLimits& l, int j) {
  c.in_range(l.torque_limit_Nm, 1.0, 1000.0, "device.%s.torque_limit_Nm", j);
  c.in_range(l.stiffness_limit_Nm_per_rad, 1.0, 1e5, "device.%s.stiffness_limit_Nm_per_rad", j);
  c.in_range(l.damping_limit_Nms_per_rad, 0.1, 1e3, "device.%s.damping_limit_Nms_per_rad", j);
  c.in_range(l.angle_max_rad - l.angle_min_rad, 0.1, 7.0, "device.%s.angle range width", j);
  c.in_range(l.velocity_limit_rad_s, 0.1, 200.0, "device.%s.velocity_limit_rad_s", j);
  c.in_range(l.swing_stiffness_Nm_per_rad, 0.0, l.stiffness_limit_Nm_per_rad,
             "device.%s.swing_stiffness_Nm_per_rad", j);
  c.in_range(l.swing_damping_Nms_per_rad, 0.0, l.damping_limit_Nms_per_rad,
             "device.%s.swing_damping_Nms_per_rad", j);
  c.in_range(l.safe_damping_Nms_per_rad, 0.0, l.damping_limit_Nms_per_rad,
             "device.%s.safe_damping_Nms_per_rad", j);
}

void check_device(Checker& c, const DeviceSettings& d) {
  for (int j = 0; j < 2; ++j) check_limits(c, d.joints[static_cast<std::size_t>(j)], j);
  c.in_range(d.stale_input_timeout_s, 1e-3, 1.0, "device.stale_input_timeout_s");
  c.in_range(d.model_ramp_time_s, 1e-3, 5.0, "device.model_ramp_time_s");
  c.in_range(d.transition_blend_s, 1e-3, 1.0, "device.transition_blend_s");
  c.in_range(d.load_off_N, -100.0, 2000.0, "device.load_off_N");
  c.in_range(d.load_on_N, d.load_off_N + 1.0, 3000.0, "device.load_on_N (must exceed load_off_N)");
  c.in_range(d.load_max_N - d.load_min_N, 100.0, 1e5, "device.load range width");
  c.in_range(d.thigh_angle_max_rad - d.thigh_angle_min_rad, 0.5, 7.0, "device.thigh range width");
  c.in_range(d.thigh_velocity_limit_rad_s, 0.1, 200.0, "device.thigh_velocity_limit_rad_s");
  c.in_range(d.min_swing_phase, 0.0, 0.9, "device.min_swing_phase");
  c.in_range(d.fault_recovery_hold_s, 0.0, 10.0, "device.fault_recovery_hold_s");
  c.in_range(d.consistency_window_s, 0.01, 1.0, "device.consistency_window_s");
  c.in_range(d.consistency_tolerance_rad, 0.0, 10.0, "device.consistency_tolerance_rad");
  c.in_range(d.consistency_tolerance_fraction, 0.0, 10.0, "device.consistency_tolerance_fraction");
  c.in_range(d.quiet_velocity_rad_s, 0.0, 10.0, "device.quiet_velocity_rad_s");
  c.in_range(d.quiet_time_s, 0.0, 10.0, "device.quiet_time_s");
  c.in_range(d.min_thigh_range_rad, 0.0, 3.0, "device.min_thigh_range_rad");
  c.in_range(d.min_stride_period_s, 0.1, 10.0, "device.min_stride_period_s");
  c.in_range(d.max_stride_period_s, d.min_stride_period_s, 20.0, "device.max_stride_period_s");
  c.in_range(d.default_stride_period_s, d.min_stride_period_s, d.max_stride_period_s,
             "device.default_stride_period_s");
}

template <int N>
void copy_into(FixedVector<N>& out, const std::vector<double>& in, const std::string& field) {
  if (in.size() > static_cast<std::size_t>(N)) {
    throw_out_of_bounds("compile_controller_model", field + ".size()",
                        static_cast<double>(in.size()), 0, N);
  }
  std::copy(in.begin(), in.end(), out.values.begin());
  out.count = static_cast<int>(in.size());
}

}  // namespace

StanceJointView view(const CompiledStance& m) noexcept {
  return {m.order,
          m.speeds_mps.span(),
          m.inclines_deg.span(),
          m.toe_off_phase.span(),
          m.stiffness.span(),
          m.equilibrium_torque.span(),
          m.damping.span(),
          m.stiffness_min.span(),
          m.damping_min.span(),
          m.damping_max.span()};
}

SwingJointView view(const CompiledSwing& m) noexcept {
  return {m.speed_degree,    m.incline_degree,  m.speed_min_mps, m.speed_max_mps,
          m.incline_min_deg, m.incline_max_deg, m.weights.span()};
}

SitStandJointView view(const CompiledSitStand& m) noexcept {
  return {m.order,
          m.stiffness.span(),
          m.damping.span(),
          m.equilibrium_torque_1.span(),
          m.equilibrium_torque_2.span(),
          m.saturation_velocity_rad_s,
          m.velocity_direction,
          m.velocity_dependent,
          m.stiffness_min,
          m.damping_min,
          m.damping_max};
}

ValidationIssue validate(const ControllerModel& model) noexcept {
  Checker c;
  c.in_range(model.user_mass_kg, kMinUserMassKg, kMaxUserMassKg, "user_mass_kg");
  check_device(c, model.device);
  for (int j = 0; j < 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    check_stance(c, model.stance[jj], j);
    check_swing(c, model.swing[jj], j);
    check_sit_stand(c, model.sit_stand[jj], j);
  }
  const SitStandPhaseMap& map = model.sit_stand_phase;
  c.in_range(map.thigh_seated_rad, -3.2, 3.2, "sit_stand_phase.thigh_seated_rad");
  c.in_range(map.thigh_standing_rad, -3.2, 3.2, "sit_stand_phase.thigh_standing_rad");
  c.in_range(std::abs(map.thigh_seated_rad - map.thigh_standing_rad), 0.1, 6.4,
             "sit_stand_phase.|seated - standing|");
  return c.issue();
}

void require_valid(const ValidationIssue& issue, const char* where) {
  if (issue.ok()) return;
  throw_out_of_bounds(where, issue.field.data(), issue.value, issue.lo, issue.hi);
}

ControllerModel compile_controller_model(const GaitModel& g, double user_mass_kg,
                                         const DeviceSettings& device) {
  ControllerModel m;
  m.user_mass_kg = user_mass_kg;
  m.device = device;
  m.sit_stand_phase = g.sit_stand_phase;
  for (std::size_t j = 0; j < 2; ++j) {
    const std::string name = joint_name(static_cast<int>(j));
    const StanceJointModel& s = g.stance[j];
    CompiledStance& cs = m.stance[j];
    cs.order = s.order;
    const std::string st = "stance[" + name + "].";
    copy_into(cs.speeds_mps, s.speeds_mps, st + "speeds_mps");
    copy_into(cs.inclines_deg, s.inclines_deg, st + "inclines_deg");
    copy_into(cs.toe_off_phase, s.toe_off_phase, st + "toe_off_phase");
    copy_into(cs.stiffness, s.stiffness, st + "stiffness");
    copy_into(cs.equilibrium_torque, s.equilibrium_torque, st + "equilibrium_torque");
    copy_into(cs.damping, s.damping, st + "damping");
    copy_into(cs.stiffness_min, s.stiffness_min, st + "stiffness_min");
    copy_into(cs.damping_min, s.damping_min, st + "damping_min");
    copy_into(cs.damping_max, s.damping_max, st + "damping_max");

    const SwingJointModel& w = g.swing[j];
    CompiledSwing& cw = m.swing[j];
    cw.speed_degree = w.speed_degree;
    cw.incline_degree = w.incline_degree;
    cw.speed_min_mps = w.speed_min_mps;
    cw.speed_max_mps = w.speed_max_mps;
    cw.incline_min_deg = w.incline_min_deg;
    cw.incline_max_deg = w.incline_max_deg;
    copy_into(cw.weights, w.weights, "swing[" + name + "].weights");

    const SitStandJointModel& t = g.sit_stand[j];
    CompiledSitStand& ct = m.sit_stand[j];
    const std::string ss = "sit_stand[" + name + "].";
    ct.order = t.order;
    copy_into(ct.stiffness, t.stiffness, ss + "stiffness");
    copy_into(ct.damping, t.damping, ss + "damping");
    copy_into(ct.equilibrium_torque_1, t.equilibrium_torque_1, ss + "equilibrium_torque_1");
    copy_into(ct.equilibrium_torque_2, t.equilibrium_torque_2, ss + "equilibrium_torque_2");
    ct.saturation_velocity_rad_s = t.saturation_velocity_rad_s;
    ct.velocity_direction = t.velocity_direction;
    ct.velocity_dependent = t.velocity_dependent;
    ct.stiffness_min = t.stiffness_min;
    ct.damping_min = t.damping_min;
    ct.damping_max = t.damping_max;
  }
  require_valid(validate(m), "compile_controller_model");
  return m;
}

TaskRange trained_range(const ControllerModel& model) noexcept {
  TaskRange r{-1e9, 1e9, -1e9, 1e9};
  for (const CompiledStance& s : model.stance) {
    if (s.speeds_mps.count == 0 || s.inclines_deg.count == 0) continue;
    const auto last_v = static_cast<std::size_t>(s.speeds_mps.count - 1);
    const auto last_g = static_cast<std::size_t>(s.inclines_deg.count - 1);
    r.speed_min_mps = std::max(r.speed_min_mps, s.speeds_mps.values[0]);
    r.speed_max_mps = std::min(r.speed_max_mps, s.speeds_mps.values[last_v]);
    r.incline_min_deg = std::max(r.incline_min_deg, s.inclines_deg.values[0]);
    r.incline_max_deg = std::min(r.incline_max_deg, s.inclines_deg.values[last_g]);
  }
  return r;
}

}  // namespace legtune::control
