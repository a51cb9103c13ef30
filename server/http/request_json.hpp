#pragma once
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "legtune/core/text_rules.hpp"

// Reading request bodies: parse_json and FieldReader (legtune/package/json_input.hpp), the
// library's one reader, with its refusal mapped to the API's error: an HttpError naming the field,
// 400 for malformed, missing, unknown or duplicate (an unbounded Violation), 422 for out of bounds
// (a bounded one, with value, lower and upper), so handlers read fields without checking types
// themselves.

namespace legtune::server {

/// The body as a JSON object; an empty body is {}. 400 for invalid JSON, nesting deeper than 16,
/// or anything but an object (field "body"), or a key given twice in one object (field: its
/// path, e.g. "parameters.push_off_pct").
nlohmann::json parse_body(const std::string& body);

/// 400 naming the first key of `object` not in `allowed` (field = prefix + key).
void require_known_keys(const nlohmann::json& object,
                        std::initializer_list<std::string_view> allowed,
                        std::string_view prefix = "");

/// A text field under its library rule (legtune/core/text_rules.hpp), read by the rule's field
/// name or `key`: 400 when missing and required, not a string, not UTF-8 or holding a control
/// character the rule refuses; 422 when its length in characters is outside the rule, with the
/// count as the value and the rule's bounds. Each message names the field, the value and the bound.
std::optional<std::string> text_field(const nlohmann::json& object, const TextRule& rule,
                                      bool required, std::string_view prefix = "",
                                      std::string_view key = {});
/// One of a few fixed words (not free text: the caller compares it with its choices), up to
/// max_chars characters without control characters (400 when missing and required, not a string
/// or holding a control character; 422 when too long or empty, with the length as the value).
std::optional<std::string> word_field(const nlohmann::json& object, std::string_view key,
                                      bool required, std::size_t max_chars,
                                      std::string_view prefix = "");
/// A finite number (400 when missing and required, or not a finite number).
std::optional<double> number_field(const nlohmann::json& object, std::string_view key,
                                   bool required, std::string_view prefix = "");
/// An integer (400 when missing and required, not an integer, or past the signed 64-bit range).
std::optional<long long> integer_field(const nlohmann::json& object, std::string_view key,
                                       bool required, std::string_view prefix = "");
std::optional<bool> bool_field(const nlohmann::json& object, std::string_view key,
                               std::string_view prefix = "");
/// 422 unless lower <= value <= upper.
void require_in_range(std::string_view field, double value, double lower, double upper);

}  // namespace legtune::server
