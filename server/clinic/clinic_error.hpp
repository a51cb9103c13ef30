#pragma once
#include <exception>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "clinic/clinic_db.hpp"
#include "legtune/core/error.hpp"
#include "legtune/tuning/profile.hpp"

// How the clinic's services refuse a request: what kind of refusal it is, the sentence, the
// request field at fault and the facts the client needs to recover (what was recorded since a
// stale revision, the broken rule's bounds, …). Nothing here knows HTTP: routes/clinic_error.cpp
// is the one mapping to the API's status and body (docs/api.md, "Errors").

namespace legtune::server {

enum class ClinicErrorKind {
  kBadRequest,     ///< the request breaks a rule that has no bounds
  kNotFound,       ///< no such iteration, profile, preset, assessment or trial
  kConflict,       ///< the records forbid it now (a stale revision, a closed assessment, …)
  kUnprocessable,  ///< a value the rules or the data cannot take
  kUnavailable,    ///< the baseline model is not ready
};

/// The client's revision was not the latest one: what was recorded since.
struct StaleRevision {
  long long sent = 0, current = 0;
  std::vector<IterationRecord> since;  ///< the iterations after `sent`, oldest first
  tuning::ClinicalParameters seen;     ///< the parameters at `sent` (the baseline's: zero)
  tuning::Profile recorded;            ///< the latest recorded profile
};
/// The value refused where no bounds apply (a preset whose value the request does not hold).
struct RefusedValue {
  double value = 0.0;
};
/// The trial's presentation not yet put on the leg.
struct MissingPresentation {
  std::string name;
};
/// The trial's record that a correction without `replace` would overwrite.
struct AlreadyRecorded {
  std::string recorded_utc;
};
/// The baseline's state and progress while it is not ready.
struct NotReady {
  std::string state;
  double progress = 0.0;
};

/// Violation: a bounded rule (its value and bounds).
using ClinicErrorFacts = std::variant<std::monostate, Violation, RefusedValue, StaleRevision,
                                      MissingPresentation, AlreadyRecorded, NotReady>;

class ClinicError : public std::exception {
 public:
  ClinicError(ClinicErrorKind kind, std::string message, std::string field = "",
              ClinicErrorFacts facts = {})
      : kind_(kind),
        message_(std::move(message)),
        field_(std::move(field)),
        facts_(std::move(facts)) {}
  /// A rule's violation named as the request's field (`prefix` + its field): unprocessable with
  /// its bounds when it is bounded, else a bad request.
  static ClinicError of(const Violation& violation, std::string_view prefix = "");

  ClinicErrorKind kind() const { return kind_; }
  const std::string& message() const { return message_; }
  /// The request field at fault ("" when none is).
  const std::string& field() const { return field_; }
  const ClinicErrorFacts& facts() const { return facts_; }
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  ClinicErrorKind kind_;
  std::string message_, field_;
  ClinicErrorFacts facts_;
};

}  // namespace legtune::server
