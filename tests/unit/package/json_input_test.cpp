// The one reader of untrusted and stored JSON, parse_json: what it refuses while parsing (depth,
// numbers a double would round, duplicate keys, syntax), each refusal naming the file and the
// field.
#include "legtune/package/json_input.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/error_of.hpp"

namespace legtune {
namespace {

using test::error_of;

std::string deep_array(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST(JsonInput, DeepNestingIsRefusedWhileParsing) {
  const std::string e = error_of([] { package::parse_json(deep_array(60000), "deep.json"); });
  EXPECT_NE(e.find("deep.json"), std::string::npos) << e;
  EXPECT_NE(e.find("nesting depth = 65 is outside [1, 64]"), std::string::npos) << e;
  EXPECT_NO_THROW(package::parse_json(deep_array(64), "ok.json"));
  EXPECT_NE(error_of([] { package::parse_json(deep_array(65), "x"); }).find("depth"),
            std::string::npos);
  const std::string nested =
      error_of([] { package::parse_json("{\"a\": {\"b\": [" + deep_array(100) + "]}}", "f"); });
  EXPECT_NE(nested.find("a.b[0]"), std::string::npos) << nested;
}

TEST(JsonInput, NumbersAreNeverRoundedSilently) {
  const std::string big =
      error_of([] { package::parse_json(R"({"parameters": {"push_off_pct": 1e309}})", "p.json"); });
  EXPECT_NE(big.find("p.json: parameters.push_off_pct = 1e309 is outside the range of a double"),
            std::string::npos)
      << big;
  EXPECT_EQ(big.find("json.exception"), std::string::npos) << big;
  const std::string tiny = error_of(
      [] { package::parse_json(R"({"parameters": {"push_off_pct": 1e-400}})", "p.json"); });
  EXPECT_NE(tiny.find("parameters.push_off_pct = 1e-400 is too small for a double"),
            std::string::npos)
      << tiny;
  EXPECT_NE(error_of([] { package::parse_json("[1, 2, 4.9e-324]", "s"); }).find("[2] = 4.9e-324"),
            std::string::npos);  // subnormal: precision lost
  EXPECT_EQ(package::parse_json("[0.0, 0e5, -0.0, 2.2250738585072014e-308]", "ok").size(), 4u);
}

TEST(JsonInput, DuplicateKeysAndSyntaxErrorsNameTheField) {
  const std::string dup =
      error_of([] { package::parse_json(R"({"a": {"b": 1, "b": 2}})", "d.json"); });
  EXPECT_NE(dup.find("d.json: a.b: key appears twice"), std::string::npos) << dup;
  const std::string syntax =
      error_of([] { package::parse_json(R"({"a": {"b": tru}})", "s.json"); });
  EXPECT_NE(syntax.find("s.json: not valid JSON at byte"), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("(at a.b)"), std::string::npos) << syntax;
  EXPECT_EQ(syntax.find("[json.exception"), std::string::npos) << syntax;
  EXPECT_NE(error_of([] { package::parse_json("", "empty.json"); }).find("empty.json"),
            std::string::npos);
}

}  // namespace
}  // namespace legtune
