#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "legtune/core/error.hpp"

// One rule per free-text field of the records (patients, sessions, profiles, blinded trials):
// its length in characters, what that means in bytes, and which control characters it may hold.
// The library owns the rules; the tuning interface's server checks every request's text against
// them before anything is recorded, and publishes them (GET /api/parameters, "text_rules") so the
// page limits its inputs to the same numbers.
//
// - Characters are Unicode code points of valid UTF-8 (a byte sequence that is not UTF-8 breaks
//   the rule). A character is at most 4 bytes, so a rule of N characters bounds the text to 4·N
//   bytes: the byte bound follows from the character bound and is never a second, tighter limit.
// - A single-line field (a name) holds no control characters at all (C0, DEL, C1: a name can never
//   move the cursor or recolour a terminal); free text (notes, observations) may also hold
//   newlines and tabs.

namespace legtune {

struct TextRule {
  std::string_view id;     ///< unique: "patient.name", "profile.notes", …
  std::string_view field;  ///< the field's name in a request and in messages
  std::size_t min_chars;
  std::size_t max_chars;
  bool free_text;  ///< newlines and tabs allowed
  constexpr std::size_t max_bytes() const { return 4 * max_chars; }
};

inline constexpr TextRule kPatientNameRule{"patient.name", "name", 1, 200, false};
inline constexpr TextRule kPatientNotesRule{"patient.notes", "notes", 0, 10000, true};
inline constexpr TextRule kSessionDateRule{"session.date", "date", 0, 40, false};
inline constexpr TextRule kClinicianRule{"session.clinician", "clinician", 1, 200, false};
inline constexpr TextRule kSessionNotesRule{"session.notes", "notes", 0, 10000, true};
/// Also the names that refer to a profile (a preset's, an assessment's conditions).
inline constexpr TextRule kProfileNameRule{"profile.name", "name", 1, 100, false};
inline constexpr TextRule kProfileNotesRule{"profile.notes", "notes", 0, 10000, true};
inline constexpr TextRule kObservationsRule{"trial.observations", "observations", 0, 2000, true};
inline constexpr TextRule kCalibrationNotesRule{"calibration.notes", "notes", 0, 2000, true};

inline constexpr std::array kTextRules{kPatientNameRule,  kPatientNotesRule, kSessionDateRule,
                                       kClinicianRule,    kSessionNotesRule, kProfileNameRule,
                                       kProfileNotesRule, kObservationsRule, kCalibrationNotesRule};

/// The number of UTF-8 lead bytes of `text`: its code points when it is valid UTF-8.
std::size_t character_count(std::string_view text);

/// The first break of `rule` by `text`, or nullopt: the field (as named by the caller), the
/// message (field, the value quoted with control characters escaped, what is wrong and the bound)
/// and, for a length (`bounded`), the count of characters and the rule's bounds. `field` names it
/// (default: the rule's own field name; a request passes its path, e.g.
/// "measures.first.observations").
std::optional<Violation> find_text_violation(const TextRule& rule, std::string_view text,
                                             std::string_view field = {});

}  // namespace legtune
