#include "request_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "http_error.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/json_input.hpp"

namespace legtune::server {

using nlohmann::json;

namespace {

constexpr int kMaxDepth = 16;

std::string name_of(std::string_view prefix, std::string_view key) {
  return std::string(prefix) + std::string(key);
}

const json* member(const json& object, std::string_view key, bool required,
                   std::string_view prefix) {
  const auto it = object.find(std::string(key));
  if (it == object.end() || it->is_null()) {
    if (required) throw_bad_request(name_of(prefix, key), name_of(prefix, key) + " is required");
    return nullptr;
  }
  return &*it;
}

}  // namespace

json parse_body(const std::string& body) {
  if (body.empty()) return json::object();
  // The JSON reader lets some invalid UTF-8 through in strings, and then cannot write them back:
  // an error naming such a key would fail as a 500 instead of reaching the client. The writer's
  // own check refuses them here.
  try {
    (void)json(body).dump();
  } catch (const json::type_error& e) {
    throw_bad_request("body", std::string("the body is not valid UTF-8: ") + e.what());
  }
  // The library's one JSON reader: depth limited while parsing, duplicate keys and numbers a
  // double would round (1e-400 read as 0) refused, each naming the field.
  json j;
  try {
    j = io::parse_json(body, "body", io::JsonLimits{kMaxDepth});
  } catch (const Error& e) {
    // The reader's message may quote the input near the error, possibly cut inside a character.
    throw_bad_request("body", "the body is not valid JSON: " + quoted_text(e.what(), 400));
  }
  if (!j.is_object()) throw_bad_request("body", "the body must be a JSON object");
  return j;
}

void require_known_keys(const json& object, std::initializer_list<std::string_view> allowed,
                        std::string_view prefix) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw_bad_request(name_of(prefix, key), "unknown field " + name_of(prefix, key));
  }
}

std::optional<std::string> text_field(const json& object, const TextRule& rule, bool required,
                                      std::string_view prefix, std::string_view key) {
  const std::string_view k = key.empty() ? rule.field : key;
  const json* v = member(object, k, required, prefix);
  if (v == nullptr) return std::nullopt;
  if (!v->is_string())
    throw_bad_request(name_of(prefix, k), name_of(prefix, k) + " must be a string");
  std::string text = v->get<std::string>();
  if (const auto bad = find_text_violation(rule, text, name_of(prefix, k))) {
    if (!bad->length) throw_bad_request(bad->field, bad->message);
    throw_out_of_range(bad->field, static_cast<double>(bad->count), static_cast<double>(bad->lower),
                       static_cast<double>(bad->upper), bad->message);
  }
  return text;
}

std::optional<std::string> word_field(const json& object, std::string_view key, bool required,
                                      std::size_t max_chars, std::string_view prefix) {
  const json* v = member(object, key, required, prefix);
  if (v == nullptr) return std::nullopt;
  if (!v->is_string())
    throw_bad_request(name_of(prefix, key), name_of(prefix, key) + " must be a string");
  std::string text = v->get<std::string>();
  const auto chars = static_cast<double>(character_count(text));
  const double lower = required ? 1.0 : 0.0;
  if (chars < lower || chars > static_cast<double>(max_chars)) {
    throw_out_of_range(name_of(prefix, key), chars, lower, static_cast<double>(max_chars),
                       name_of(prefix, key) + " must have " + format_number(lower) + " to " +
                           std::to_string(max_chars) + " characters");
  }
  return text;
}

std::optional<double> number_field(const json& object, std::string_view key, bool required,
                                   std::string_view prefix) {
  const json* v = member(object, key, required, prefix);
  if (v == nullptr) return std::nullopt;
  if (!v->is_number() || !std::isfinite(v->get<double>()))
    throw_bad_request(name_of(prefix, key), name_of(prefix, key) + " must be a finite number");
  return v->get<double>();
}

std::optional<long long> integer_field(const json& object, std::string_view key, bool required,
                                       std::string_view prefix) {
  const json* v = member(object, key, required, prefix);
  if (v == nullptr) return std::nullopt;
  if (!v->is_number_integer())
    throw_bad_request(name_of(prefix, key), name_of(prefix, key) + " must be an integer");
  // An unsigned value past the signed range would wrap (2^64 - 1 read as -1): refused as written.
  if (v->is_number_unsigned() &&
      v->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
    throw_bad_request(name_of(prefix, key),
                      name_of(prefix, key) + " = " + v->dump() + " is larger than any allowed value");
  return v->get<long long>();
}

std::optional<bool> bool_field(const json& object, std::string_view key, std::string_view prefix) {
  const json* v = member(object, key, false, prefix);
  if (v == nullptr) return std::nullopt;
  if (!v->is_boolean())
    throw_bad_request(name_of(prefix, key), name_of(prefix, key) + " must be true or false");
  return v->get<bool>();
}

void require_in_range(std::string_view field, double value, double lower, double upper) {
  if (value < lower || value > upper) {
    throw_out_of_range(field, value, lower, upper,
                       std::string(field) + " = " + format_number(value) + " is outside [" +
                           format_number(lower) + ", " + format_number(upper) + "]");
  }
}

}  // namespace legtune::server
