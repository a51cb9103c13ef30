#pragma once
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "legtune/core/gait_model.hpp"

// The one validator of the controller model. Every loader and writer calls it (the model file,
// the leg's binary package, compilation for the leg, the shared library), so `eval`, `assess`,
// `export`, `controller check`, `replay` and liblegtune_controller.so refuse the same bad model
// with the same message. It checks, in the order of the field lists (model_fields.hpp): every
// size against its rule and the leg's capacities, every value finite and in its field's range;
// then the relations between fields (ascending grids, ranges of positive width, damping_max ≥
// damping_min, |velocity_direction| = 1) and the evaluated model over the whole task grid: stance
// K > 0, B ≥ 0, |K·θ_eq| bounded, a bounded swing reference, sit-stand K, B ≥ 0 and |K·θ_eq|
// bounded. Fixed-size and allocation-free, so it runs anywhere (the leg's loader, firmware).

namespace legtune {

enum class ModelStatus { kValid, kInvalid };

/// The first problem validation found: the field, its value and the bound it broke. Fixed-size
/// and allocation-free (the leg's loader fills it): the leg's form of a bounded Violation
/// (core/error.hpp), described with the same outside_message().
struct ValidationIssue {
  ModelStatus status = ModelStatus::kValid;
  std::array<char, 96> field{};  ///< e.g. "stance.knee.toe_off_phase[3]"
  double value = 0.0, lo = 0.0, hi = 0.0;
  bool ok() const noexcept { return status == ModelStatus::kValid; }
};

/// |P| = |K·θ_eq| per kg, the torque offset of the law τ = −Kθ + P − Bθ̇: able-bodied joint moments
/// stay below ~2 N·m/kg; 20 leaves room for any sane fit and catches garbage. (θ_eq itself is not
/// bounded: where K is small it is ill-conditioned while the torque is not.)
inline constexpr double kEquilibriumTorqueBound = 20.0;
/// |θ_d| of a swing reference, rad: beyond ±π is nonsense.
inline constexpr double kSwingAngleBound = 3.2;

/// Validates the per-kg model (any storage, through its view).
ValidationIssue validate(const GaitModelView& model) noexcept;
template <template <int> class A>
ValidationIssue validate(const GaitModelTpl<A>& model) noexcept {
  return validate(view(model));
}

/// outside_message() of the issue: "<field> = <value> is outside [<lo>, <hi>]" ("" when ok).
std::string describe(const ValidationIssue& issue);
/// Throws legtune::Error("<where>: <describe(issue)>") if `issue` is not ok.
void require_valid(const ValidationIssue& issue, std::string_view where);

namespace detail {
/// Records the first broken bound; later checks are skipped once one failed.
class Checker {
 public:
  bool failed() const noexcept { return !issue_.ok(); }
  const ValidationIssue& issue() const noexcept { return issue_; }
  /// value finite and in [lo, hi]; the field's name is printf(fmt, args...), formatted on failure.
  template <class... Args>
  bool in_range(double value, double lo, double hi, const char* fmt, Args... args) noexcept {
    if (failed()) return false;
    if (std::isfinite(value) && value >= lo && value <= hi) return true;
    if constexpr (sizeof...(Args) == 0) {
      std::snprintf(issue_.field.data(), issue_.field.size(), "%s", fmt);
    } else {
      std::snprintf(issue_.field.data(), issue_.field.size(), fmt, args...);
    }
    fail(value, lo, hi);
    return false;
  }

 private:
  void fail(double value, double lo, double hi) noexcept;
  ValidationIssue issue_;
};
}  // namespace detail

}  // namespace legtune
