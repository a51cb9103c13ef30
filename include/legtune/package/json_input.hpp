#pragma once
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/text_rules.hpp"

// The one reader of JSON that a user or a client hands us or that we stored (profiles, model
// files, device settings, package manifests, the clinic records, requests to the tuning service):
// parse_json, then a FieldReader per object. Compared with nlohmann::json::parse:
//   - nesting deeper than `max_depth` is refused while parsing (a 60,000-deep [[[…]]] would
//     otherwise parse fine and overflow the stack later, when the value is dumped or copied);
//   - a key given twice in one object is refused (nlohmann keeps the last one silently);
//   - a number too large for a double, or so small that it would become 0 or lose precision
//     (1e-400), is refused instead of being rounded silently;
//   - every error is a ViolationError (core/error.hpp) naming the source, the field path (e.g.
//     parameters.push_off_pct, files[2]; its Violation's `field`, empty when the text as a whole
//     is at fault), the value and what was expected, never a bare "[json.exception…]" text.

namespace legtune::package {

struct JsonLimits {
  /// Objects and arrays nested inside each other. Every legtune format needs fewer than 10.
  std::size_t max_depth = 64;
};

/// Parses `text`; throws ViolationError naming `where` and the field.
nlohmann::json parse_json(std::string_view text, std::string_view where,
                          const JsonLimits& limits = {});

/// read_file(path, kind) then parse_json with the path as `where`.
nlohmann::json load_json_file(const std::filesystem::path& path, const FileKind& kind,
                              const JsonLimits& limits = {});

/// A JSON value for a message: its text cut to `max_chars`, control characters escaped.
std::string json_excerpt(const nlohmann::json& value, std::size_t max_chars = 40);

/// Reads the members of one JSON object, each refusal a ViolationError naming `where` and the
/// member's path: unbounded (the request's 400) when a member is missing, of the wrong type or
/// unknown, bounded (422) when an integer or a text's length is outside its interval.
///   "<where>: <path>: expected a number, got \"abc\""
///   "<where>: <path>: expected a string, got nothing (missing)"
///   "<where>: unknown key 'k' (expected one of: a, b)", nested "<where>: <path>: unknown key 'k'
///   (…)"
///   "<where>: <path> = 25 is outside [1, 20]"
/// Missing means absent, or null when the reader was made with `null_is_absent`.
class FieldReader {
 public:
  /// ViolationError naming `path` (or "top level") unless `object` is a JSON object.
  FieldReader(const nlohmann::json& object, std::string_view where, std::string path = {},
              bool null_is_absent = false);

  /// Refuses the first key not in `known`.
  const FieldReader& known_keys(std::span<const std::string_view> known) const;
  const FieldReader& known_keys(std::initializer_list<std::string_view> known) const {
    return known_keys(std::span(known.begin(), known.size()));
  }

  /// The member, or nullptr when it is missing.
  const nlohmann::json* find(std::string_view key) const;
  /// The member of any type; missing is refused as "expected <expected>".
  const nlohmann::json& value(std::string_view key, std::string_view expected) const;
  double number(std::string_view key) const;
  std::optional<double> optional_number(std::string_view key) const;
  /// An integer in [lower, upper]; one past the signed 64-bit range is refused as written.
  long long integer(std::string_view key, long long lower, long long upper) const;
  std::optional<long long> optional_integer(std::string_view key, long long lower,
                                            long long upper) const;
  bool boolean(std::string_view key) const;
  std::optional<bool> optional_boolean(std::string_view key) const;
  /// Any string.
  std::string string(std::string_view key) const;
  /// A string under its text rule (core/text_rules.hpp): its length (bounded) and characters.
  std::string text(std::string_view key, const TextRule& rule) const;
  std::optional<std::string> optional_text(std::string_view key, const TextRule& rule) const;
  /// A member that is itself an object, read with the same `where`.
  FieldReader object(std::string_view key) const;

  const std::string& path() const { return path_; }
  /// The path of a member: "<path>.<key>", or the key at the top level.
  std::string field(std::string_view key) const;
  /// Throws the unbounded "<field>: expected <expected>, got <excerpt of got>".
  [[noreturn]] void refuse(std::string_view key, std::string_view expected,
                           const nlohmann::json& got) const;

 private:
  [[noreturn]] void fail(Violation violation) const;

  const nlohmann::json& object_;
  std::string where_;
  std::string path_;
  bool null_is_absent_;
};

}  // namespace legtune::package
