#include "legtune/core/model_check.hpp"

#include <algorithm>
#include <type_traits>

#include "legtune/core/error.hpp"

namespace legtune {
namespace detail {

void Checker::fail(double value, double lo, double hi) noexcept {
  issue_.status = ModelStatus::kInvalid;
  issue_.value = value;
  issue_.lo = lo;
  issue_.hi = hi;
}

}  // namespace detail

namespace {

using detail::Checker;

constexpr int kValidationPhasePoints = 21;

const char* joint_name(int j) { return j == 0 ? "knee" : "ankle"; }

/// The sizes a piece's size rules ask for, from its already-checked leading fields.
struct Sizes {
  int nodes = 0, coefficients = 0, swing_weights = 0, table = 0;
};

/// Checks one field of a piece against its FieldInfo: a scalar's range; an array's size rule and
/// every value's range (and ascending order for the task grids).
struct FieldChecker {
  Checker& c;
  const char* piece;
  int joint;
  const Sizes& sizes;

  template <class T>
  void operator()(const FieldInfo& f, const T& x) const noexcept {
    const int n = static_cast<int>(f.key.size());
    const char* key = f.key.data();
    const char* jn = joint_name(joint);
    if constexpr (std::is_arithmetic_v<T>) {
      c.in_range(static_cast<double>(x), f.lo, f.hi, "%s.%s.%.*s", piece, jn, n, key);
    } else {
      const std::span<const double> v = values_of(x);
      const auto [lo, hi] = size_bounds(f.size, static_cast<int>(v.size()));
      c.in_range(static_cast<double>(v.size()), lo, hi, "%s.%s.%.*s.size", piece, jn, n, key);
      for (std::size_t i = 0; i < v.size(); ++i) {
        c.in_range(v[i], f.lo, f.hi, "%s.%s.%.*s[%d]", piece, jn, n, key, static_cast<int>(i));
      }
      const bool grid = f.size == FieldSize::kSpeedGrid || f.size == FieldSize::kInclineGrid;
      for (std::size_t i = 1; grid && i < v.size(); ++i) {
        c.in_range(v[i] - v[i - 1], 1e-9, 1e9, "%s.%s.%.*s[%d] - previous", piece, jn, n, key,
                   static_cast<int>(i));
      }
    }
  }

  std::pair<double, double> size_bounds(FieldSize rule, int size) const noexcept {
    switch (rule) {
      case FieldSize::kScalar:
        break;
      case FieldSize::kSpeedGrid:
        return {1, kMaxSpeeds};
      case FieldSize::kInclineGrid:
        return {1, kMaxInclines};
      case FieldSize::kPerNode:
        return {sizes.nodes, sizes.nodes};
      case FieldSize::kPerNodeCoefficients:
        return {sizes.coefficients, sizes.coefficients};
      case FieldSize::kConstraintTable:
        // The first table (stiffness_min) sets the size: none, or at least both ends of x ∈ [0, 1].
        if (size != sizes.table) return {sizes.table, sizes.table};
        return size == 0 ? std::pair<double, double>{0, 0}
                         : std::pair<double, double>{2, kMaxConstraintPoints};
      case FieldSize::kSwingWeights:
        return {sizes.swing_weights, sizes.swing_weights};
      case FieldSize::kCoefficients:
        return {sizes.coefficients, sizes.coefficients};
    }
    return {0, 0};
  }
};

int clamped(int x, int hi) { return std::clamp(x, 0, hi); }

void check_stance(Checker& c, const StanceJointView& m, int j) {
  Sizes sizes;
  const int speeds = clamped(static_cast<int>(m.speeds_mps.size()), kMaxSpeeds);
  const int inclines = clamped(static_cast<int>(m.inclines_deg.size()), kMaxInclines);
  sizes.nodes = speeds * inclines;
  sizes.coefficients = sizes.nodes * (clamped(m.order, kMaxPolynomialOrder) + 1);
  sizes.table = static_cast<int>(m.stiffness_min.size());
  visit_stance_fields(FieldChecker{c, "stance", j, sizes}, m);
  if (c.failed()) return;
  // The evaluated model at every node and a phase grid: what the leg would command.
  for (int iv = 0; iv < speeds; ++iv) {
    for (int ig = 0; ig < inclines; ++ig) {
      const double speed = m.speeds_mps[static_cast<std::size_t>(iv)];
      const double incline = m.inclines_deg[static_cast<std::size_t>(ig)];
      const double toe_off = evaluate_toe_off(m, speed, incline);
      const int node = iv * inclines + ig;
      for (int k = 0; k < kValidationPhasePoints; ++k) {
        const double s = toe_off * k / (kValidationPhasePoints - 1.0);
        const ImpedanceParams p = evaluate_stance(m, s, speed, incline);
        c.in_range(p.stiffness, 1e-6, kCoefficientBound, "stance.%s.K at node %d", joint_name(j),
                   node);
        c.in_range(p.damping, 0.0, kCoefficientBound, "stance.%s.B at node %d", joint_name(j),
                   node);
        c.in_range(p.stiffness * p.equilibrium, -kEquilibriumTorqueBound, kEquilibriumTorqueBound,
                   "stance.%s.K*theta_eq at node %d", joint_name(j), node);
      }
    }
  }
}

void check_swing(Checker& c, const SwingJointView& m, int j) {
  Sizes sizes;
  sizes.swing_weights = kFourierFunctions * (clamped(m.speed_degree, kMaxBernsteinDegree) + 1) *
                        (clamped(m.incline_degree, kMaxBernsteinDegree) + 1);
  visit_swing_fields(FieldChecker{c, "swing", j, sizes}, m);
  c.in_range(m.speed_max_mps - m.speed_min_mps, 1e-6, 5.0, "swing.%s.speed range width",
             joint_name(j));
  c.in_range(m.incline_max_deg - m.incline_min_deg, 1e-6, 90.0, "swing.%s.incline range width",
             joint_name(j));
  if (c.failed()) return;
  for (int corner = 0; corner < 4; ++corner) {
    const double speed = corner & 1 ? m.speed_max_mps : m.speed_min_mps;
    const double incline = corner & 2 ? m.incline_max_deg : m.incline_min_deg;
    for (int k = 0; k < 50; ++k) {
      c.in_range(evaluate_swing(m, k / 50.0, speed, incline), -kSwingAngleBound, kSwingAngleBound,
                 "swing.%s.theta_d at corner %d", joint_name(j), corner);
    }
  }
}

void check_sit_stand(Checker& c, const SitStandJointView& m, int j) {
  Sizes sizes;
  sizes.coefficients = clamped(m.order, kMaxPolynomialOrder) + 1;
  visit_sit_stand_fields(FieldChecker{c, "sit_stand", j, sizes}, m);
  c.in_range(std::abs(m.velocity_direction), 1.0, 1.0, "sit_stand.%s.|velocity_direction|",
             joint_name(j));
  c.in_range(m.damping_max, m.damping_min, 1e9, "sit_stand.%s.damping_max_Nms_per_rad_kg",
             joint_name(j));
  if (c.failed()) return;
  for (int k = 0; k <= 20; ++k) {
    for (double w : {-2.0, 0.0, 2.0}) {
      const ImpedanceParams p = evaluate_sit_stand(m, k / 20.0, w);
      c.in_range(p.stiffness, 0.0, kCoefficientBound, "sit_stand.%s.K at phase %d/20",
                 joint_name(j), k);
      c.in_range(p.damping, 0.0, kCoefficientBound, "sit_stand.%s.B at phase %d/20",
                 joint_name(j), k);
      c.in_range(p.stiffness * p.equilibrium, -kEquilibriumTorqueBound, kEquilibriumTorqueBound,
                 "sit_stand.%s.K*theta_eq at phase %d/20", joint_name(j), k);
    }
  }
}

/// The phase map's fields, named without a joint.
struct PhaseMapChecker {
  Checker& c;
  void operator()(const FieldInfo& f, double x) const noexcept {
    c.in_range(x, f.lo, f.hi, "sit_stand_phase.%.*s", static_cast<int>(f.key.size()),
               f.key.data());
  }
};

}  // namespace

ValidationIssue validate(const GaitModelView& model) noexcept {
  Checker c;
  const ModelActivities& a = model.activities;
  c.in_range(static_cast<double>(a.walking) + static_cast<double>(a.sit_stand), 1.0, 2.0,
             "activities.walking + activities.sit_stand (a model needs at least one)");
  // The pieces of an activity the model does not hold are empty and not checked.
  for (int j = 0; j < 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (a.walking) {
      check_stance(c, model.stance[jj], j);
      check_swing(c, model.swing[jj], j);
    }
    if (a.sit_stand) check_sit_stand(c, model.sit_stand[jj], j);
  }
  if (!a.sit_stand) return c.issue();
  const SitStandPhaseMap& map = model.sit_stand_phase;
  visit_phase_map_fields(PhaseMapChecker{c}, map);
  c.in_range(std::abs(map.thigh_seated_rad - map.thigh_standing_rad), 0.1, 2 * kThighAngleBound,
             "sit_stand_phase.|seated - standing|");
  return c.issue();
}

std::string describe(const ValidationIssue& issue) {
  if (issue.ok()) return "";
  return outside_message(issue.field.data(), issue.value, issue.lo, issue.hi);
}

void require_valid(const ValidationIssue& issue, std::string_view where) {
  if (!issue.ok()) throw Error(std::string(where) + ": " + describe(issue));
}

}  // namespace legtune
