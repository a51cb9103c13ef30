#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

// "Could not run" errors. An invalid input (bad file, value out of bounds, wrong shape) is an
// exception of this type whose message names where, the field, the value and what was expected.
// A fit that ran but is poor or infeasible is not an error: it is a status in its result.

namespace legtune {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A value that breaks a rule, as data: the field at fault (a path, e.g.
/// "parameters.push_off_pct"), the message without the caller's `where`, and, when the rule is an
/// interval (`bounded`), the value and the interval it must lie in. Parameter, text and JSON field
/// rules all report one.
struct Violation {
  std::string field;
  std::string message;
  bool bounded = false;
  double value = 0.0, lower = 0.0, upper = 0.0;
};

/// "<field> = <value> is outside [<lower>, <upper>]": the one message for a broken bound. `value`
/// as written (a request's integer past a double's precision stays as sent).
std::string outside_message(std::string_view field, std::string_view value, double lower,
                            double upper);
std::string outside_message(std::string_view field, double value, double lower, double upper);
/// The bounded Violation of `field` = `value` outside [lower, upper], with outside_message.
Violation out_of_bounds(std::string_view field, double value, double lower, double upper);

/// An Error that carries its Violation: "<where>: <message>" (the message alone when `where` is
/// empty), so a caller can map it (the tuning service: 422 when bounded, else 400) without parsing
/// text.
class ViolationError : public Error {
 public:
  ViolationError(std::string_view where, Violation violation);
  const Violation& violation() const noexcept { return violation_; }

 private:
  Violation violation_;
};

/// Throws ViolationError(where, out_of_bounds(field, value, lo, hi)).
[[noreturn]] void throw_out_of_bounds(std::string_view where, std::string_view field, double value,
                                      double lo, double hi);

/// Throws Error("<where>: <field>: expected <expected>, got <got>").
[[noreturn]] void throw_unexpected(std::string_view where, std::string_view field,
                                   std::string_view expected, std::string_view got);

/// `text` quoted for a message: control characters and bytes that are not UTF-8 as \xNN (so a
/// name can never move the cursor or recolour a terminal), cut to `max_bytes` with "...".
std::string quoted_text(std::string_view text, std::size_t max_bytes = 60);

/// The first problem of `text` as UTF-8 without control characters, or "" if there is none:
/// "byte 3 is not valid UTF-8", "byte 0 is the control character \x1b". `allow_newlines` lets
/// \n and \t through (free text).
std::string text_problem(std::string_view text, bool allow_newlines);

/// Shortest round-trip text of a double, for messages and files.
std::string format_number(double value);

}  // namespace legtune
