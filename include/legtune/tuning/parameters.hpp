#pragma once
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "legtune/core/error.hpp"
#include "legtune/fit/model_piece.hpp"

// The five clinical tuning parameters of the paper's tuning interface, in clinical units as the
// clinician sees them (% change from normative, degrees). This header's kParameters table is the
// single source of truth for keys, units, bounds, defaults and help texts: the profile files, the
// command line and the interface all read it. Conversion to SI (percent_to_scale, deg_to_rad in
// core/units.hpp) happens where a parameter is applied to the training set.

namespace legtune::tuning {

enum class ParameterId {
  kStanceFlexionResistance,
  kSwingKneeFlexion,
  kPushOff,
  kSitToStand,
  kStandToSit,
};

/// The five values, each in the unit its name carries. Default: all zero (the untuned,
/// normative controller).
struct ClinicalParameters {
  double stance_flexion_resistance_pct = 0.0;
  double swing_knee_flexion_deg = 0.0;
  double push_off_pct = 0.0;
  double sit_to_stand_pct = 0.0;
  double stand_to_sit_pct = 0.0;

  bool operator==(const ClinicalParameters&) const = default;
};

struct ParameterInfo {
  ParameterId id;
  std::string_view key;    ///< file / command-line / JSON key, with its unit
  std::string_view label;  ///< short name for the interface
  std::string_view unit;   ///< "%" or "deg"
  double lower;            ///< inclusive bounds, in `unit`
  double upper;
  double default_value;
  /// The resolution a value is recorded at, in `unit`: a value set from outside (set_value, the
  /// service's requests) is rounded to a multiple of it (snap_to_step), so what a screen shows at
  /// this resolution is exactly what was recorded and exported. The bounds are multiples of it.
  double step;
  std::string_view effect;       ///< what it changes in the model (training data or constraints)
  std::string_view help;         ///< help text for the interface, in the clinician's words
  std::string_view preset_stem;  ///< preset names: <stem>-high, <stem>-low
  double ClinicalParameters::*member;
  /// The model pieces a change of this parameter dirties: a tuning session re-solves exactly the
  /// pieces of the parameters that changed (and the interface can say what will be regenerated).
  fit::PieceSet dirties;
  /// The parameter this one is linked to: with split sit-stand off it takes that parameter's value;
  /// with split on it may differ from it by at most kMaxSitStandSeparationPct.
  std::optional<ParameterId> linked_to = std::nullopt;
};

/// Bounds: ±50 % to +60 % for torques and stiffness, −10° to +30° for swing flexion, the paper's
/// heuristic "safe but extreme" ranges; the ±60 separation rule from Reznick et al. (the
/// interpolation between the two sit-stand scales misbehaves above 60 points of separation).
inline constexpr std::array<ParameterInfo, 5> kParameters{{
    {ParameterId::kStanceFlexionResistance, "stance_flexion_resistance_pct",
     "Stance flexion resistance", "%", -50.0, 60.0, 0.0, 0.5,
     "scales K_min,hs, the knee's minimum stiffness over weight acceptance, in the knee stance "
     "fits; a negative setting also caps K there at the same heel-strike value",
     "How firmly the knee resists bending just after heel strike. Raise it if the knee feels "
     "like it gives way at loading; lower it if early stance feels stiff or jarring.",
     "stance-flexion-resistance", &ClinicalParameters::stance_flexion_resistance_pct,
     {fit::ModelPiece::kKneeStance}},
    {ParameterId::kSwingKneeFlexion, "swing_knee_flexion_deg", "Swing knee flexion", "deg", -10.0,
     30.0, 0.0, 0.5,
     "adds a smooth bump psi_Flx (peak = the value, at each trajectory's peak swing flexion, zero "
     "in stance) to the knee training trajectories of every walking task",
     "Extra knee bend during swing, in degrees at the peak. Raise it for more toe clearance "
     "(tripping, scuffing); lower it if the foot swings too high or swing feels slow.",
     "swing-knee-flexion", &ClinicalParameters::swing_knee_flexion_deg,
     {fit::ModelPiece::kKneeSwing}},
    {ParameterId::kPushOff, "push_off_pct", "Push-off", "%", -50.0, 60.0, 0.0, 0.5,
     "scales the level-ground ankle torque around its push-off peak (bump gamma_Pot) and adds the "
     "change psi_Pot to the reference ankle torque of every walking task",
     "Ankle push-off power at the end of stance. Raise it for a stronger step-off and longer "
     "steps; lower it if push-off feels abrupt or propels too hard.",
     "push-off", &ClinicalParameters::push_off_pct, {fit::ModelPiece::kAnkleStance}},
    {ParameterId::kSitToStand, "sit_to_stand_pct", "Sit-to-stand support", "%", -50.0, 60.0, 0.0, 0.5,
     "scales the sit-to-stand reference knee torque in the sit-stand fit",
     "Knee support while rising from a chair. Raise it if standing up is hard work; lower it if "
     "the knee extends too forcefully.",
     "sit-to-stand", &ClinicalParameters::sit_to_stand_pct, {fit::ModelPiece::kKneeSitStand}},
    {ParameterId::kStandToSit, "stand_to_sit_pct", "Stand-to-sit support", "%", -50.0, 60.0, 0.0, 0.5,
     "scales the stand-to-sit reference knee torque in the sit-stand fit; the two sit-stand scales "
     "are interpolated over the last 10 % of standing and the first 10 % of sitting",
     "Knee support while sitting down. Raise it for a slower, more controlled descent; lower it "
     "if sitting down feels blocked. Differs from sit-to-stand only with split sit-stand on.",
     "stand-to-sit", &ClinicalParameters::stand_to_sit_pct, {fit::ModelPiece::kKneeSitStand},
     ParameterId::kSitToStand},
}};

/// Each row at the index of its ParameterId, so an id indexes per-parameter arrays.
consteval bool ids_in_table_order() {
  for (std::size_t i = 0; i < kParameters.size(); ++i)
    if (static_cast<std::size_t>(kParameters[i].id) != i) return false;
  return true;
}
static_assert(ids_in_table_order(), "kParameters' rows must be in ParameterId order");

/// Every bound and default a multiple of its step: a snapped value inside the bounds stays inside.
consteval bool bounds_on_steps() {
  auto on_step = [](double v, double step) {
    const double n = v / step;
    return n == static_cast<double>(static_cast<long long>(n));
  };
  for (const auto& info : kParameters)
    if (!(info.step > 0.0) || !on_step(info.lower, info.step) || !on_step(info.upper, info.step) ||
        !on_step(info.default_value, info.step))
      return false;
  return true;
}
static_assert(bounds_on_steps(), "a parameter's bounds and default must be multiples of its step");

/// |sit_to_stand_pct − stand_to_sit_pct| may not exceed this (percentage points): the separation of
/// a linked parameter from the one it is linked to.
inline constexpr double kMaxSitStandSeparationPct = 60.0;

/// A link names another parameter, in the same unit, dirtying the same pieces, itself not linked: so
/// following every link once settles every value.
consteval bool links_well_formed() {
  for (const auto& info : kParameters) {
    if (!info.linked_to) continue;
    const ParameterInfo* leader = nullptr;
    for (const auto& other : kParameters)
      if (other.id == *info.linked_to) leader = &other;
    if (leader == nullptr || leader == &info || leader->linked_to || leader->unit != info.unit ||
        !(leader->dirties == info.dirties))
      return false;
  }
  return true;
}
static_assert(links_well_formed(), "a linked parameter must name an unlinked one of its kind");

/// The activity a parameter tunes, from the pieces it dirties: sit-stand when it changes the
/// sit-stand model, walking otherwise (its activity_key is the API's `group`).
ModelActivity parameter_activity(const ParameterInfo& info);

const ParameterInfo& parameter_info(ParameterId id);
/// `value` rounded to the nearest multiple of the parameter's step (halves away from zero). A
/// value outside the bounds, or not finite, is returned as it is, for the validator to name as
/// it was entered.
double snap_to_step(const ParameterInfo& info, double value);
/// nullptr when `key` is not a parameter key.
const ParameterInfo* find_parameter(std::string_view key);
/// The parameter `info` is linked to (its linked_to), nullptr when it is not linked.
const ParameterInfo* linked_parameter(const ParameterInfo& info);

/// A link of the table: `follower`'s linked_to is `leader`.
struct ParameterLink {
  const ParameterInfo& follower;
  const ParameterInfo& leader;
};
/// Every link of the table, in table order: what the link and separation rules walk.
std::span<const ParameterLink> parameter_links();

inline double value_of(const ClinicalParameters& p, const ParameterInfo& info) {
  return p.*(info.member);
}
inline double& value_of(ClinicalParameters& p, const ParameterInfo& info) {
  return p.*(info.member);
}

/// The first rule a set of values breaks, as data (core/error.hpp's Violation, always bounded):
/// the key at fault, its value and the interval it must lie in (the table's bounds, or for the
/// separation rule the interval around sit_to_stand_pct), and the message validate() throws
/// (without its `where` prefix): "<key> = <value> is outside [<lower>, <upper>]", or the rule
/// broken. nullopt when every value is finite, within its bounds and the separation rule holds.
std::optional<Violation> find_violation(const ClinicalParameters& parameters);

/// Throws ViolationError (find_violation's Violation) naming `where`, the key, the value and the
/// bound for the first value that is not finite, outside its bounds, or breaks the sit-stand
/// separation rule.
void validate(const ClinicalParameters& parameters, std::string_view where);

/// Comma-separated list of the keys (for "unknown key" messages).
std::string_view parameter_keys_text();
/// The refusal of `key` as a parameter, reported as `field`: "unknown parameter <key> (known: …)".
Violation unknown_parameter(std::string_view field, std::string_view key);

}  // namespace legtune::tuning
