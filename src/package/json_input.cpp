#include "legtune/package/json_input.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "legtune/core/error.hpp"

namespace legtune::package {
namespace {

using nlohmann::json;

/// nlohmann's messages start with "[json.exception.parse_error.101] "; the text after it is kept.
std::string without_exception_tag(const std::string& what) {
  if (what.starts_with("[json.exception.")) {
    const auto end = what.find("] ");
    if (end != std::string::npos) return what.substr(end + 2);
  }
  return what;
}

/// Whether a number's text has a non-zero digit before its exponent (1e-400 does, 0.0e5 not).
bool mantissa_nonzero(const std::string& text) {
  for (char c : text) {
    if (c == 'e' || c == 'E') break;
    if (c >= '1' && c <= '9') return true;
  }
  return false;
}

/// Builds the value like nlohmann's own DOM parser, and checks as it goes.
class CheckingBuilder {
 public:
  CheckingBuilder(json& root, const JsonLimits& limits) : root_(root), limits_(limits) {}

  /// The first refusal, without `where` (field: its path, empty when the text as a whole is at
  /// fault).
  const Violation& error() const { return error_; }

  bool null() { return value(nullptr); }
  bool boolean(bool v) { return value(v); }
  bool number_integer(json::number_integer_t v) { return value(v); }
  bool number_unsigned(json::number_unsigned_t v) { return value(v); }
  bool number_float(json::number_float_t v, const std::string& text) {
    if (v == 0.0 ? mantissa_nonzero(text) : std::fabs(v) < DBL_MIN) {
      return fail(path(), path() + " = " + text + " is too small for a double (magnitudes below " +
                              format_number(DBL_MIN) +
                              " become 0 or lose precision): write 0 if zero is meant");
    }
    return value(v);
  }
  bool string(json::string_t& v) { return value(std::move(v)); }
  bool binary(json::binary_t&) {
    return fail(path(), path() + ": binary values are not JSON text");
  }

  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    Level& level = levels_.back();
    if (!level.keys.insert(k).second)
      return fail(path_with(k),
                  path_with(k) + ": key appears twice in one object (which one is meant?)");
    level.key = k;
    element_ = &(*level.value)[k];
    return true;
  }

  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception& e) {
    const std::string field = levels_.empty() ? std::string() : " (at " + path() + ")";
    if (e.id == 406) {  // number overflow: the lexer read a number a double cannot hold
      return fail(path(), path() + " = " + token +
                              " is outside the range of a double (magnitude at most " +
                              format_number(DBL_MAX) + ")");
    }
    return fail("", "not valid JSON at byte " + std::to_string(position) + field + ": " +
                        without_exception_tag(e.what()));
  }

 private:
  struct Level {
    json* value = nullptr;
    std::string key;  // objects: the current member
    std::set<std::string> keys;
  };

  bool fail(const std::string& field, const std::string& what) {
    if (error_.message.empty()) error_ = Violation{field == kTopLevel ? "" : field, what};
    return false;
  }

  /// Where the next value goes: the root, the end of the open array, or the current member.
  json* place(json&& v) {
    if (levels_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json* top = levels_.back().value;
    if (top->is_array()) {
      top->push_back(std::move(v));
      return &top->back();
    }
    *element_ = std::move(v);
    return element_;
  }

  template <class V>
  bool value(V&& v) {
    place(json(std::forward<V>(v)));
    return true;
  }

  bool open(json&& container) {
    if (levels_.size() >= limits_.max_depth) {
      return fail(path(), outside_message(path() + ": nesting depth",
                                          std::to_string(levels_.size() + 1), 1.0,
                                          static_cast<double>(limits_.max_depth)) +
                              " (objects and arrays inside each other)");
    }
    json* v = place(std::move(container));
    levels_.push_back(Level{v, {}, {}});
    return true;
  }

  bool close() {
    levels_.pop_back();
    return true;
  }

  std::string path() const { return path_with(""); }

  /// The field path of the value being parsed, e.g. "parameters.push_off_pct" or "files[2]".
  std::string path_with(const std::string& last_key) const {
    std::string p;
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      const Level& level = levels_[i];
      const bool innermost = i + 1 == levels_.size();
      if (level.value->is_array()) {
        // An open container is the array's last element; a scalar would be the next one.
        const std::size_t n = level.value->size();
        p.push_back('[');  // (piecewise: GCC 12 warns falsely on "[" + ... + "]")
        p += std::to_string(innermost || n == 0 ? n : n - 1);
        p.push_back(']');
      } else {
        const std::string& k = innermost && !last_key.empty() ? last_key : level.key;
        if (k.empty()) continue;
        if (!p.empty()) p += ".";
        p += k;
      }
    }
    if (p.empty()) return kTopLevel;
    // A path 60,000 levels deep says nothing more than its ends.
    if (p.size() > 120) p = p.substr(0, 60) + "..." + p.substr(p.size() - 40);
    return p;
  }

  static constexpr const char* kTopLevel = "top level";

  json& root_;
  JsonLimits limits_;
  std::vector<Level> levels_;
  json* element_ = nullptr;
  Violation error_;
};

}  // namespace

json parse_json(std::string_view text, std::string_view where, const JsonLimits& limits) {
  json root;
  CheckingBuilder builder(root, limits);
  const bool ok = json::sax_parse(text, &builder, json::input_format_t::json, true);
  if (!ok) {
    if (builder.error().message.empty()) throw ViolationError(where, {"", "not valid JSON"});
    throw ViolationError(where, builder.error());
  }
  return root;
}

json load_json_file(const std::filesystem::path& path, const FileKind& kind,
                    const JsonLimits& limits) {
  return parse_json(read_file(path, kind), path.string(), limits);
}

std::string json_excerpt(const json& value, std::size_t max_chars) {
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > max_chars) text = text.substr(0, max_chars) + "...";
  return text;
}

FieldReader::FieldReader(const json& object, std::string_view where, std::string path,
                         bool null_is_absent)
    : object_(object), where_(where), path_(std::move(path)), null_is_absent_(null_is_absent) {
  if (!object_.is_object()) {
    const std::string field = path_.empty() ? "top level" : path_;
    fail({path_, field + ": expected a JSON object, got " + json_excerpt(object_)});
  }
}

void FieldReader::fail(Violation violation) const {
  throw ViolationError(where_, std::move(violation));
}

std::string FieldReader::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void FieldReader::refuse(std::string_view key, std::string_view expected, const json& got) const {
  fail({field(key),
        field(key) + ": expected " + std::string(expected) + ", got " + json_excerpt(got)});
}

const FieldReader& FieldReader::known_keys(std::span<const std::string_view> known) const {
  for (const auto& [key, value] : object_.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    fail({field(key), (path_.empty() ? "" : field(key) + ": ") + "unknown key '" + key +
                          "' (expected one of: " + list + ")"});
  }
  return *this;
}

const json* FieldReader::find(std::string_view key) const {
  const auto it = object_.find(std::string(key));
  if (it == object_.end() || (null_is_absent_ && it->is_null())) return nullptr;
  return &*it;
}

const json& FieldReader::value(std::string_view key, std::string_view expected) const {
  const json* v = find(key);
  if (v == nullptr) {
    fail({field(key),
          field(key) + ": expected " + std::string(expected) + ", got nothing (missing)"});
  }
  return *v;
}

double FieldReader::number(std::string_view key) const {
  const json& v = value(key, "a number");
  if (!v.is_number() || !std::isfinite(v.get<double>())) refuse(key, "a number", v);
  return v.get<double>();
}

std::optional<double> FieldReader::optional_number(std::string_view key) const {
  if (find(key) == nullptr) return std::nullopt;
  return number(key);
}

long long FieldReader::integer(std::string_view key, long long lower, long long upper) const {
  const json& v = value(key, "an integer");
  if (!v.is_number_integer()) refuse(key, "an integer", v);
  // An unsigned value past the signed range would wrap (2^64 - 1 read as -1): refused as written.
  if (v.is_number_unsigned() &&
      v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
    refuse(key, "an integer of at most 9223372036854775807", v);
  const auto x = v.get<long long>();
  if (x < lower || x > upper) {
    const auto lo = static_cast<double>(lower), hi = static_cast<double>(upper);
    fail({field(key), outside_message(field(key), v.dump(), lo, hi), true, static_cast<double>(x),
          lo, hi});
  }
  return x;
}

std::optional<long long> FieldReader::optional_integer(std::string_view key, long long lower,
                                                       long long upper) const {
  if (find(key) == nullptr) return std::nullopt;
  return integer(key, lower, upper);
}

bool FieldReader::boolean(std::string_view key) const {
  const json& v = value(key, "true or false");
  if (!v.is_boolean()) refuse(key, "true or false", v);
  return v.get<bool>();
}

std::optional<bool> FieldReader::optional_boolean(std::string_view key) const {
  if (find(key) == nullptr) return std::nullopt;
  return boolean(key);
}

std::string FieldReader::string(std::string_view key) const {
  const json& v = value(key, "a string");
  if (!v.is_string()) refuse(key, "a string", v);
  return v.get<std::string>();
}

std::string FieldReader::text(std::string_view key, const TextRule& rule) const {
  std::string t = string(key);
  if (auto bad = find_text_violation(rule, t, field(key))) fail(std::move(*bad));
  return t;
}

std::optional<std::string> FieldReader::optional_text(std::string_view key,
                                                      const TextRule& rule) const {
  if (find(key) == nullptr) return std::nullopt;
  return text(key, rule);
}

FieldReader FieldReader::object(std::string_view key) const {
  const json& v = value(key, "an object");
  if (!v.is_object()) refuse(key, "an object", v);
  return FieldReader(v, where_, field(key), null_is_absent_);
}

}  // namespace legtune::package
