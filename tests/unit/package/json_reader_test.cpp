#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "legtune/core/error.hpp"
#include "legtune/package/json_input.hpp"

// The one reader of untrusted and stored JSON: parse_json refuses a key given twice at any depth,
// and FieldReader names each refused member by its path, with the interval when a bound is broken.

namespace legtune::package {
namespace {

using nlohmann::json;

/// The violation `f` throws (a ViolationError), or a failure.
Violation violation_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ViolationError& e) {
    return e.violation();
  }
  ADD_FAILURE() << "expected a ViolationError";
  return {};
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(JsonReader, ADuplicateKeyInANestedObjectIsRefusedNamingItsPath) {
  const std::string text = R"({"a": {"list": [1, {"k": 1, "k": 2}]}})";
  const Violation v = violation_of([&] { (void)parse_json(text, "f.json"); });
  EXPECT_EQ(v.field, "a.list[1].k");
  EXPECT_FALSE(v.bounded);
  EXPECT_EQ(message_of([&] { (void)parse_json(text, "f.json"); }),
            "f.json: a.list[1].k: key appears twice in one object (which one is meant?)");
  // The same key in two different objects is not a duplicate.
  EXPECT_NO_THROW((void)parse_json(R"({"a": {"k": 1}, "b": {"k": 1}})", "f.json"));
  // A syntax error names no field: the text as a whole is at fault.
  EXPECT_EQ(violation_of([] { (void)parse_json("{\"a\": }", "f.json"); }).field, "");
}

TEST(JsonReader, ARefusedMemberIsNamedByItsFieldPath) {
  const json j = json::parse(R"({"parameters": {"push_off_pct": "ten"}, "name": 7})");
  const FieldReader r(j, "p.json");
  const FieldReader parameters = r.object("parameters");
  Violation v = violation_of([&] { (void)parameters.number("push_off_pct"); });
  EXPECT_EQ(v.field, "parameters.push_off_pct");
  EXPECT_FALSE(v.bounded);
  EXPECT_EQ(message_of([&] { (void)parameters.number("push_off_pct"); }),
            "p.json: parameters.push_off_pct: expected a number, got \"ten\"");
  EXPECT_EQ(message_of([&] { (void)r.string("name"); }), "p.json: name: expected a string, got 7");
  EXPECT_EQ(message_of([&] { (void)parameters.number("swing_knee_flexion_deg"); }),
            "p.json: parameters.swing_knee_flexion_deg: expected a number, got nothing (missing)");
  v = violation_of([&] { parameters.known_keys({"swing_knee_flexion_deg"}); });
  EXPECT_EQ(v.field, "parameters.push_off_pct");
  EXPECT_EQ(v.message,
            "parameters.push_off_pct: unknown key 'push_off_pct' (expected one of: "
            "swing_knee_flexion_deg)");
  EXPECT_EQ(violation_of([&] { (void)r.object("name"); }).field, "name");
  // Where nothing is the source (a request), the message is the field's alone.
  EXPECT_EQ(message_of([&] { (void)FieldReader(j, "").object("name"); }),
            "name: expected an object, got 7");
}

TEST(JsonReader, AnIntegerMustLieInItsInterval) {
  const json j = json::parse(R"({"low": 1, "high": 20, "over": 21, "under": 0, "half": 1.5,
                                 "huge": 18446744073709551615})");
  const FieldReader r(j, "w");
  EXPECT_EQ(r.integer("low", 1, 20), 1);  // both ends belong to the interval
  EXPECT_EQ(r.integer("high", 1, 20), 20);
  const Violation over = violation_of([&] { (void)r.integer("over", 1, 20); });
  EXPECT_TRUE(over.bounded);
  EXPECT_EQ(over.field, "over");
  EXPECT_EQ(over.value, 21.0);
  EXPECT_EQ(over.lower, 1.0);
  EXPECT_EQ(over.upper, 20.0);
  EXPECT_EQ(over.message, "over = 21 is outside [1, 20]");
  EXPECT_EQ(message_of([&] { (void)r.integer("under", 1, 20); }),
            "w: under = 0 is outside [1, 20]");
  EXPECT_FALSE(violation_of([&] { (void)r.integer("half", 1, 20); }).bounded);
  // Past the signed range: refused as written, never wrapped to -1.
  const std::string huge = message_of([&] { (void)r.integer("huge", 0, 5); });
  EXPECT_NE(huge.find("18446744073709551615"), std::string::npos) << huge;
  EXPECT_EQ(huge.find("-1"), std::string::npos) << huge;
  EXPECT_FALSE(r.optional_integer("absent", 1, 20).has_value());
}

TEST(JsonReader, ATextMayHoldUpToItsRulesCharacters) {
  constexpr TextRule kRule{"test.word", "word", 1, 3, false};
  // "é" is two bytes and one character: three of them are within 3 characters.
  const json j = json::parse(R"({"ok": "abc", "accents": "\u00e9\u00e9\u00e9", "long": "abcd",
                                 "empty": "", "bell": "a\u0007"})");
  const FieldReader r(j, "w");
  EXPECT_EQ(r.text("ok", kRule), "abc");
  EXPECT_EQ(r.text("accents", kRule), "\xc3\xa9\xc3\xa9\xc3\xa9");
  const Violation v = violation_of([&] { (void)r.text("long", kRule); });
  EXPECT_TRUE(v.bounded);
  EXPECT_EQ(v.field, "long");
  EXPECT_EQ(v.value, 4.0);
  EXPECT_EQ(v.lower, 1.0);
  EXPECT_EQ(v.upper, 3.0);
  EXPECT_EQ(violation_of([&] { (void)r.text("empty", kRule); }).value, 0.0);
  EXPECT_FALSE(violation_of([&] { (void)r.text("bell", kRule); }).bounded);  // content, not length
}

TEST(JsonReader, NullIsMissingOnlyWhenTheReaderSaysSo) {
  const json j = json::parse(R"({"x": null})");
  EXPECT_FALSE(FieldReader(j, "w", "", true).optional_number("x").has_value());
  EXPECT_EQ(message_of([&] { (void)FieldReader(j, "w").optional_number("x"); }),
            "w: x: expected a number, got null");
}

}  // namespace
}  // namespace legtune::package
