#include "http/request_json.hpp"

#include <limits>

#include "http/http_error.hpp"
#include "legtune/core/error.hpp"
#include "legtune/package/json_input.hpp"

namespace legtune::server {

using nlohmann::json;

namespace {

constexpr int kMaxDepth = 16;

/// The library's field reader over a request object: null is absent, the prefix ("parameters.")
/// is the object's path, and a refusal is the API's error (violation_status: 422 with the bounds
/// when bounded, else 400), never the library's exception.
template <class Read>
auto read(const json& object, std::string_view prefix, Read read_member) {
  try {
    std::string_view path = prefix;
    if (path.ends_with('.')) path.remove_suffix(1);
    return read_member(package::FieldReader(object, "", std::string(path), true));
  } catch (const ViolationError& e) {
    throw_violation(e.violation());
  }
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
  // double would round (1e-400 read as 0) refused, each naming the field (the body as a whole
  // when the text is at fault).
  json j;
  try {
    j = package::parse_json(body, "body", package::JsonLimits{kMaxDepth});
  } catch (const ViolationError& e) {
    // The reader's message may quote the input near the error, possibly cut inside a character.
    const std::string& field = e.violation().field;
    throw_bad_request(field.empty() ? "body" : field,
                      "the body is not valid JSON: " + quoted_text(e.what(), 400));
  }
  if (!j.is_object()) throw_bad_request("body", "the body must be a JSON object");
  return j;
}

void require_known_keys(const json& object, std::initializer_list<std::string_view> allowed,
                        std::string_view prefix) {
  read(object, prefix, [&](const package::FieldReader& r) { r.known_keys(allowed); });
}

std::optional<std::string> text_field(const json& object, const TextRule& rule, bool required,
                                      std::string_view prefix, std::string_view key) {
  const std::string_view k = key.empty() ? rule.field : key;
  return read(object, prefix, [&](const package::FieldReader& r) {
    return required ? r.text(k, rule) : r.optional_text(k, rule);
  });
}

std::optional<std::string> word_field(const json& object, std::string_view key, bool required,
                                      std::size_t max_chars, std::string_view prefix) {
  const TextRule rule{"word", key, required ? 1u : 0u, max_chars, false};
  return text_field(object, rule, required, prefix);
}

std::optional<double> number_field(const json& object, std::string_view key, bool required,
                                   std::string_view prefix) {
  return read(object, prefix, [&](const package::FieldReader& r) {
    return required ? r.number(key) : r.optional_number(key);
  });
}

std::optional<long long> integer_field(const json& object, std::string_view key, bool required,
                                       std::string_view prefix) {
  constexpr long long lo = std::numeric_limits<long long>::min();
  constexpr long long hi = std::numeric_limits<long long>::max();
  return read(object, prefix, [&](const package::FieldReader& r) {
    return required ? r.integer(key, lo, hi) : r.optional_integer(key, lo, hi);
  });
}

std::optional<bool> bool_field(const json& object, std::string_view key, std::string_view prefix) {
  return read(object, prefix,
              [&](const package::FieldReader& r) { return r.optional_boolean(key); });
}

void require_in_range(std::string_view field, double value, double lower, double upper) {
  if (value < lower || value > upper) throw_violation(out_of_bounds(field, value, lower, upper));
}

}  // namespace legtune::server
