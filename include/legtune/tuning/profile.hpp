#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "legtune/core/text_rules.hpp"
#include "legtune/tuning/parameters.hpp"

// A tuning profile: what a clinician saves for one user. On disk it is versioned JSON
// (io/profile_file.hpp).

namespace legtune::tuning {

/// Settings behind the interface's "advanced options" dialog (Reznick et al., Fig. 5b).
struct AdvancedSettings {
  /// Off (the default): one sit-stand value; stand_to_sit_pct follows sit_to_stand_pct and must
  /// equal it. On: the two directions are tuned separately, within the separation rule.
  bool split_sit_stand = false;

  bool operator==(const AdvancedSettings&) const = default;
};

struct Profile {
  std::string name;
  ClinicalParameters parameters;
  std::string notes;  ///< free text
  AdvancedSettings advanced;

  bool operator==(const Profile&) const = default;
};

/// The first break of the name or notes rule (core/text_rules.hpp: kProfileNameRule, a name shown
/// in the interface, the terminal and the package manifest; kProfileNotesRule, free text), naming
/// the field ("name" or "notes"), the value and the bound; nullopt when both hold. The one check of
/// those rules: validate() and the tuning interface (before anything is recorded) use it.
std::optional<Violation> find_text_violation(const Profile& profile);

/// find_violation(parameters) plus the split rule: with split_sit_stand off, a stand_to_sit_pct
/// that differs from sit_to_stand_pct is a violation whose interval is that one value.
std::optional<Violation> find_violation(const Profile& profile);

/// validate(parameters), the split rule, then the name and notes rules above: with split_sit_stand
/// off, stand_to_sit_pct must equal sit_to_stand_pct. Throws ViolationError naming `where`, the
/// key, the value and the bound.
void validate(const Profile& profile, std::string_view where);

/// Parameter values by key, in the order given.
using ParameterChanges = std::vector<std::pair<std::string, double>>;

/// `profile` with `split` (when given) and then every change applied (rounded to its parameter's
/// step, snap_to_step), or the first rule the
/// result breaks: an unknown key (unbounded), a value outside its bounds, the separation rule or
/// the split rule (bounded, find_violation). With split off, a change of sit_to_stand_pct without
/// one of stand_to_sit_pct sets both directions (the rule set_value applies one key at a time).
/// The one place a request's parameters become a profile (the tuning service's adapter).
std::variant<Profile, Violation> apply_changes(const Profile& profile,
                                               const ParameterChanges& changes,
                                               std::optional<bool> split = std::nullopt);

/// What set_value did besides setting the value (for the command line to report).
enum class SetEffect { kSet, kSetAndLinked };

/// Sets one parameter by key, enforcing the split rule: with split off, setting
/// sit_to_stand_pct also sets stand_to_sit_pct (kSetAndLinked), and setting stand_to_sit_pct to
/// anything else than sit_to_stand_pct is an error. Checks the value's bounds, then records it
/// rounded to the parameter's step (snap_to_step); the separation rule
/// is checked by validate() once all changes are made. Unknown key → Error.
SetEffect set_value(Profile& profile, std::string_view key, double value);

/// Turns split sit-stand on or off. Turning it off links stand_to_sit_pct to sit_to_stand_pct
/// (kSetAndLinked when that changed the value).
SetEffect set_split_sit_stand(Profile& profile, bool split);

}  // namespace legtune::tuning
