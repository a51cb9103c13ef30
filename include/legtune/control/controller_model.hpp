#pragma once
#include <array>
#include <cstddef>

#include "legtune/control/device_settings.hpp"
#include "legtune/core/gait_model.hpp"

// The compiled form of a GaitModel that the real-time controller runs: every array has a
// compile-time maximum size, so the model is one plain value (no heap, no Eigen, no JSON) that can
// be copied into a preallocated slot and swapped between ticks. It is built and validated once,
// outside the loop, and evaluated through the same core evaluate_* functions as GaitModel (through
// views), so there is one copy of each formula in the tree.

namespace legtune::control {

inline constexpr int kMaxSpeeds = 5;
inline constexpr int kMaxInclines = 7;
inline constexpr int kMaxTaskNodes = kMaxSpeeds * kMaxInclines;
inline constexpr int kMaxCoefficients = kMaxPolynomialOrder + 1;
inline constexpr int kMaxConstraintPoints = 128;
inline constexpr int kMaxSwingWeights =
    kFourierFunctions * (kMaxBernsteinDegree + 1) * (kMaxBernsteinDegree + 1);

/// A fixed-capacity array with its used length (the first `count` entries are meaningful).
template <int N>
struct FixedVector {
  std::array<double, N> values{};
  int count = 0;
  std::span<const double> span() const noexcept {
    return {values.data(), static_cast<std::size_t>(count)};
  }
};

struct CompiledStance {
  int order = 4;
  FixedVector<kMaxSpeeds> speeds_mps;
  FixedVector<kMaxInclines> inclines_deg;
  FixedVector<kMaxTaskNodes> toe_off_phase;
  FixedVector<kMaxTaskNodes * kMaxCoefficients> stiffness, equilibrium_torque, damping;
  FixedVector<kMaxConstraintPoints> stiffness_min, damping_min, damping_max;
};

struct CompiledSwing {
  int speed_degree = 2, incline_degree = 3;
  double speed_min_mps = 0.8, speed_max_mps = 1.2, incline_min_deg = -10.0, incline_max_deg = 10.0;
  FixedVector<kMaxSwingWeights> weights;
};

struct CompiledSitStand {
  int order = 4;
  FixedVector<kMaxCoefficients> stiffness, damping, equilibrium_torque_1, equilibrium_torque_2;
  double saturation_velocity_rad_s = 1.0, velocity_direction = 1.0;
  bool velocity_dependent = true;
  double stiffness_min = 0.0, damping_min = 0.0, damping_max = 1e9;
};

/// The user's mass the controller accepts, kg (a validated bound of every compiled model; the
/// tuning interface checks a patient's mass against it when the patient is created).
inline constexpr double kMinUserMassKg = 20.0;
inline constexpr double kMaxUserMassKg = 250.0;

/// Everything the leg needs to run: the per-kg model, the user's mass that scales it to absolute
/// values, and the device settings it was validated with.
struct ControllerModel {
  std::array<CompiledStance, 2> stance;       ///< knee, ankle (prosthesis_index)
  std::array<CompiledSwing, 2> swing;         ///< knee, ankle
  std::array<CompiledSitStand, 2> sit_stand;  ///< knee, ankle
  SitStandPhaseMap sit_stand_phase;
  double user_mass_kg = 75.0;
  DeviceSettings device;
};

StanceJointView view(const CompiledStance& m) noexcept;
SwingJointView view(const CompiledSwing& m) noexcept;
SitStandJointView view(const CompiledSitStand& m) noexcept;

enum class ModelStatus { kValid, kInvalid };

/// The first problem validation found: the field, its value and the bound it broke. Fixed-size so
/// that validate() allocates nothing and can run anywhere (the ABI's loader, firmware).
struct ValidationIssue {
  ModelStatus status = ModelStatus::kValid;
  std::array<char, 96> field{};
  double value = 0.0, lo = 0.0, hi = 0.0;
  bool ok() const noexcept { return status == ModelStatus::kValid; }
};

/// Checks every size, every value's finiteness and range, and the evaluated model: K > 0, B ≥ 0,
/// finite θ_eq in stance over the whole task grid, a bounded swing reference, sit-stand K ≥ 0.
ValidationIssue validate(const ControllerModel& model) noexcept;

/// Throws legtune::Error naming the field, the value and the bound if `issue` is not ok.
void require_valid(const ValidationIssue& issue, const char* where);

/// Copies a GaitModel into the fixed-size form and validates it. Throws legtune::Error naming the
/// field, the value and the bound (sizes above the compile-time maxima, invalid values).
ControllerModel compile_controller_model(const GaitModel& model, double user_mass_kg,
                                         const DeviceSettings& device = {});

/// The trained task range (the stance grid's extent, over both joints' common range).
struct TaskRange {
  double speed_min_mps, speed_max_mps, incline_min_deg, incline_max_deg;
};
TaskRange trained_range(const ControllerModel& model) noexcept;

}  // namespace legtune::control
