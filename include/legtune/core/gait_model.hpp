#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "legtune/core/model_fields.hpp"
#include "legtune/core/task.hpp"

// The controller model in evaluation form, shared by its producer (fit), its file (io), its
// consumers (control, assess). Everything is per kg and SI: stiffness N·m/(rad·kg), damping
// N·m·s/(rad·kg), torque N·m/kg, angles rad, speed m/s, incline deg.
//
// Continuity in task: each stance quantity is stored per node of a rectangular (speed × incline)
// grid and interpolated bilinearly, clamped at the grid's edges. Because the weights are
// non-negative and sum to one, every linear constraint that holds at all nodes (K ≥ K_min,
// B_min ≤ B ≤ B_max on the constraint grid) holds everywhere in between (see ARCHITECTURE.md).
//
// Each model is defined once, as a template over how its arrays are stored (Pinocchio's ModelTpl
// habit): GaitModel holds std::vector (built by the fit, read from the model file), the
// controller's compiled model holds fixed-capacity arrays (no heap), and the views hold spans. Their
// fields are listed once, in the visitors of model_fields.hpp, which the model file, the binary
// package, compilation and validation all use (model_check.hpp is the one validator).
//
// The evaluation functions read views, so the same formulas serve every storage. They never
// allocate and never throw.

namespace legtune {

// Array storages. N is the field's capacity on the leg; the heap and view storages ignore it.
template <int N>
using HeapArray = std::vector<double>;
template <int N>
using ArrayView = std::span<const double>;
/// A fixed-capacity array with its used length (the first `count` entries are meaningful).
template <int N>
struct FixedVector {
  std::array<double, N> values{};
  int count = 0;
  std::span<const double> span() const noexcept {
    return {values.data(), static_cast<std::size_t>(count)};
  }
};

/// The values of an array field, whatever its storage.
inline std::span<const double> values_of(const std::vector<double>& v) noexcept { return v; }
inline std::span<const double> values_of(std::span<const double> v) noexcept { return v; }
template <int N>
std::span<const double> values_of(const FixedVector<N>& v) noexcept {
  return v.span();
}

/// Shifted Legendre polynomials P̃_0..P̃_order at x ∈ [0, 1] (P̃_n(x) = P_n(2x − 1)).
void shifted_legendre(double x, int order, double* out) noexcept;
/// Σ c_n P̃_n(x) for the order + 1 coefficients in `coefficients`.
double shifted_legendre_sum(std::span<const double> coefficients, double x) noexcept;
/// Bernstein basis B_0..B_degree of the given degree at x ∈ [0, 1].
void bernstein(double x, int degree, double* out) noexcept;
/// Piecewise-linear value at x ∈ [0, 1] (clamped) of a table on the uniform grid
/// x_i = i / (size − 1): how the evaluator reads its bound tables and how the fits build the same
/// bounds (0 for an empty table, the value itself for one entry).
double table_at(std::span<const double> table, double x) noexcept;
/// Fourier basis of degree 10 at phase s: 1, cos 2πs, sin 2πs, ..., cos 20πs, sin 20πs.
void fourier_basis(double s, double* out) noexcept;

/// Bilinear weights of a task on a rectangular grid, clamped to the grid's range.
struct TaskWeights {
  int speed_lo = 0, speed_hi = 0, incline_lo = 0, incline_hi = 0;
  double speed_t = 0.0, incline_t = 0.0;  ///< fraction towards *_hi
  bool clamped = false;                   ///< the task was outside the range and was clamped
};
TaskWeights task_weights(std::span<const double> speeds_mps, std::span<const double> inclines_deg,
                         double speed_mps, double incline_deg) noexcept;
/// Bilinear combination of per-node values: values[node * stride + offset], node =
/// speed_index * incline_count + incline_index.
double interpolate_nodes(const TaskWeights& w, int incline_count, std::span<const double> values,
                         int stride, int offset) noexcept;

struct ImpedanceParams {
  double stiffness = 0.0;    ///< N·m/(rad·kg)
  double damping = 0.0;      ///< N·m·s/(rad·kg)
  double equilibrium = 0.0;  ///< rad
  /// Torque per kg at angle θ and velocity θ̇: −K(θ − θ_eq) − Bθ̇.
  double torque(double theta, double theta_dot) const noexcept {
    return -stiffness * (theta - equilibrium) - damping * theta_dot;
  }
};

/// Stance impedance of one joint: K(x), P(x) = K·θ_eq, B(x) as shifted-Legendre polynomials in the
/// stance fraction x = s / toe_off ∈ [0, 1], per task-grid node.
template <template <int> class Array>
struct StanceJointModelTpl {
  Joint joint = Joint::kKnee;
  int order = 4;
  Array<kMaxSpeeds> speeds_mps;        ///< ascending grid
  Array<kMaxInclines> inclines_deg;    ///< ascending grid
  Array<kMaxTaskNodes> toe_off_phase;  ///< per node
  /// K, P and B coefficients, per node × (order + 1)
  Array<kMaxTaskNodes * kMaxCoefficients> stiffness, equilibrium_torque, damping;
  /// The constraint vectors the fit enforced, on a uniform grid in x (first at x = 0, last at 1);
  /// evaluation projects onto them as a last line of defence.
  Array<kMaxConstraintPoints> stiffness_min, damping_min, damping_max;

  int nodes() const {
    return static_cast<int>(values_of(speeds_mps).size() * values_of(inclines_deg).size());
  }
};

/// Swing kinematics of one joint (Embry et al. 2018): θ_d(s, v, γ) = Σ_k b_k(s) c_k(v, γ), b_k the
/// degree-10 Fourier basis, c_k = Σ_ab W[k][a][b] B_a(v̂) B_b(γ̂) with Bernstein polynomials of
/// the normalized speed and incline over [min, max] of the trained range.
template <template <int> class Array>
struct SwingJointModelTpl {
  Joint joint = Joint::kKnee;
  int speed_degree = 2;
  int incline_degree = 3;
  double speed_min_mps = 0.8, speed_max_mps = 1.2;
  double incline_min_deg = -10.0, incline_max_deg = 10.0;
  Array<kMaxSwingWeights> weights;  ///< 21 × (speed_degree + 1) × (incline_degree + 1), row-major
};

/// Sit-stand impedance of one joint (Welker et al. 2023), phase s ∈ [0, 1] from the thigh angle
/// (0 seated, 1 standing): K, B, P₁ = K·e₁, P₂ = K·e₂ shifted-Legendre polynomials in s;
/// θ_eq(s, θ̇) = e₁ + f(θ̇)e₂ with f = clamp(direction·θ̇ / saturation_velocity, 0, 1).
template <template <int> class Array>
struct SitStandJointModelTpl {
  Joint joint = Joint::kKnee;
  int order = 4;
  Array<kMaxCoefficients> stiffness, damping, equilibrium_torque_1, equilibrium_torque_2;
  double saturation_velocity_rad_s = 1.0;
  double velocity_direction = 1.0;  ///< +1: f active when θ̇ > 0 (knee flexing, sitting down)
  bool velocity_dependent = true;   ///< false for the ankle (f ≡ 0)
  double stiffness_min = 0.0, damping_min = 0.0, damping_max = 1e9;
};

struct SitStandPhaseMap {
  double thigh_seated_rad = 1.5;    ///< thigh angle that maps to s = 0
  double thigh_standing_rad = 0.0;  ///< thigh angle that maps to s = 1
  /// s = (seated − thigh) / (seated − standing), clamped to [0, 1]; 0 for a degenerate map or a
  /// non-finite angle. Inline: the sit-stand fit maps every sample of every repetition.
  double phase(double thigh_rad) const noexcept {
    const double span = thigh_seated_rad - thigh_standing_rad;
    if (!(std::abs(span) > 1e-9) || !std::isfinite(thigh_rad)) return 0.0;
    return std::clamp((thigh_seated_rad - thigh_rad) / span, 0.0, 1.0);
  }
};

/// A knee piece and an ankle piece, each naming its joint.
template <class Piece>
std::array<Piece, 2> knee_and_ankle() {
  std::array<Piece, 2> pieces{};
  pieces[0].joint = Joint::kKnee;
  pieces[1].joint = Joint::kAnkle;
  return pieces;
}

/// The two activities a model may hold: walking (stance impedance and swing kinematics over the
/// walking tasks) and sit-stand (sit-stand impedance and its phase map).
enum class ModelActivity : std::uint8_t { kWalking, kSitStand };
inline constexpr std::array<ModelActivity, 2> kModelActivities = {ModelActivity::kWalking,
                                                                  ModelActivity::kSitStand};

/// "walking" | "sit_stand": the activity's key in files and in the service's JSON.
constexpr std::string_view activity_key(ModelActivity activity) {
  return activity == ModelActivity::kWalking ? "walking" : "sit_stand";
}
/// "walking" | "sit-stand": the activity in a sentence.
constexpr std::string_view activity_name(ModelActivity activity) {
  return activity == ModelActivity::kWalking ? "walking" : "sit-stand";
}

/// The activities a model holds (fields: visit_activity_fields).
struct ModelActivities {
  bool walking = true;    ///< stance impedance and swing kinematics (walking tasks)
  bool sit_stand = true;  ///< sit-stand impedance and its phase map
  constexpr bool holds(ModelActivity activity) const {
    return activity == ModelActivity::kWalking ? walking : sit_stand;
  }
  bool operator==(const ModelActivities&) const = default;
};

template <template <int> class Array>
struct GaitModelTpl {
  ModelActivities activities;
  std::array<StanceJointModelTpl<Array>, 2> stance = knee_and_ankle<StanceJointModelTpl<Array>>();
  std::array<SwingJointModelTpl<Array>, 2> swing = knee_and_ankle<SwingJointModelTpl<Array>>();
  std::array<SitStandJointModelTpl<Array>, 2> sit_stand =
      knee_and_ankle<SitStandJointModelTpl<Array>>();
  SitStandPhaseMap sit_stand_phase;
};

/// Empties the pieces of each activity `m.activities` says the model does not hold, as the fitter
/// leaves them: a reader calls it so a model never carries a piece it claims not to have.
template <template <int> class Array>
void clear_unheld_pieces(GaitModelTpl<Array>& m) {
  if (!m.activities.walking) {
    m.stance = knee_and_ankle<StanceJointModelTpl<Array>>();
    m.swing = knee_and_ankle<SwingJointModelTpl<Array>>();
  }
  if (!m.activities.sit_stand) {
    m.sit_stand = knee_and_ankle<SitStandJointModelTpl<Array>>();
    m.sit_stand_phase = SitStandPhaseMap{};
  }
}

/// The heap-backed model (fit, model file, assessment).
using StanceJointModel = StanceJointModelTpl<HeapArray>;
using SwingJointModel = SwingJointModelTpl<HeapArray>;
using SitStandJointModel = SitStandJointModelTpl<HeapArray>;
using GaitModel = GaitModelTpl<HeapArray>;
// Non-owning views: what the evaluation formulas and the validator read.
using StanceJointView = StanceJointModelTpl<ArrayView>;
using SwingJointView = SwingJointModelTpl<ArrayView>;
using SitStandJointView = SitStandJointModelTpl<ArrayView>;
using GaitModelView = GaitModelTpl<ArrayView>;

namespace detail {
/// dst = src, field by field between storages: scalars copied; a view takes the values of src; a
/// fixed-capacity array copies them (the validator has checked every size against the capacities;
/// the min() only keeps a copy in bounds should a caller skip it).
struct AssignField {
  template <class D, class S>
  void operator()(const FieldInfo&, D& dst, const S& src) const noexcept {
    if constexpr (std::is_arithmetic_v<S>) {
      dst = src;
    } else if constexpr (std::is_same_v<D, std::span<const double>>) {
      dst = values_of(src);
    } else {
      const std::span<const double> v = values_of(src);
      const auto n = std::min(v.size(), dst.values.size());
      std::copy_n(v.begin(), n, dst.values.begin());
      dst.count = static_cast<int>(n);
    }
  }
};
}  // namespace detail

template <template <int> class A>
StanceJointView view(const StanceJointModelTpl<A>& m) noexcept {
  StanceJointView v;
  v.joint = m.joint;
  visit_stance_fields(detail::AssignField{}, v, m);
  return v;
}
template <template <int> class A>
SwingJointView view(const SwingJointModelTpl<A>& m) noexcept {
  SwingJointView v;
  v.joint = m.joint;
  visit_swing_fields(detail::AssignField{}, v, m);
  return v;
}
template <template <int> class A>
SitStandJointView view(const SitStandJointModelTpl<A>& m) noexcept {
  SitStandJointView v;
  v.joint = m.joint;
  visit_sit_stand_fields(detail::AssignField{}, v, m);
  return v;
}
template <template <int> class A>
GaitModelView view(const GaitModelTpl<A>& m) noexcept {
  GaitModelView v;
  v.activities = m.activities;
  for (std::size_t j = 0; j < 2; ++j) {
    v.stance[j] = view(m.stance[j]);
    v.swing[j] = view(m.swing[j]);
    v.sit_stand[j] = view(m.sit_stand[j]);
  }
  v.sit_stand_phase = m.sit_stand_phase;
  return v;
}

/// Index of a prosthesis joint in the arrays above (knee 0, ankle 1).
constexpr int prosthesis_index(Joint joint) { return joint == Joint::kAnkle ? 1 : 0; }

/// Stance impedance at phase s ∈ [0, 1) and task (v, γ). s beyond the task's toe-off evaluates at
/// toe-off. K and B are projected onto their constraint vectors (piecewise-linear in x).
ImpedanceParams evaluate_stance(const StanceJointView& m, double s, double speed_mps,
                                double incline_deg) noexcept;
/// The same without the final projection onto the constraint vectors: what the fit produced. Used
/// by tests that prove the fit satisfies the constraints (not the clamp), and by reports.
ImpedanceParams evaluate_stance_unprojected(const StanceJointView& m, double s, double speed_mps,
                                            double incline_deg) noexcept;
/// Interpolated toe-off phase at a task.
double evaluate_toe_off(const StanceJointView& m, double speed_mps, double incline_deg) noexcept;
/// Swing reference angle (rad) at phase s and task, task clamped to the trained range.
double evaluate_swing(const SwingJointView& m, double s, double speed_mps,
                      double incline_deg) noexcept;
/// The swing reference and its derivative in phase, dθ_d/ds (rad per cycle): the controller's
/// reference velocity is dθ_d/ds · ds/dt.
struct SwingReference {
  double angle = 0.0;           ///< rad
  double rate_per_cycle = 0.0;  ///< rad per unit phase
};
SwingReference evaluate_swing_reference(const SwingJointView& m, double s, double speed_mps,
                                        double incline_deg) noexcept;
/// Sit-stand impedance at phase s ∈ [0, 1] and joint velocity θ̇ (rad/s).
ImpedanceParams evaluate_sit_stand(const SitStandJointView& m, double s,
                                   double joint_velocity_rad_s) noexcept;

inline ImpedanceParams evaluate_stance(const StanceJointModel& m, double s, double v,
                                       double g) noexcept {
  return evaluate_stance(view(m), s, v, g);
}
inline ImpedanceParams evaluate_stance_unprojected(const StanceJointModel& m, double s, double v,
                                                   double g) noexcept {
  return evaluate_stance_unprojected(view(m), s, v, g);
}
inline double evaluate_toe_off(const StanceJointModel& m, double v, double g) noexcept {
  return evaluate_toe_off(view(m), v, g);
}
inline double evaluate_swing(const SwingJointModel& m, double s, double v, double g) noexcept {
  return evaluate_swing(view(m), s, v, g);
}
inline ImpedanceParams evaluate_sit_stand(const SitStandJointModel& m, double s,
                                          double w) noexcept {
  return evaluate_sit_stand(view(m), s, w);
}

}  // namespace legtune
