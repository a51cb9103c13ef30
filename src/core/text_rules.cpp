#include "legtune/core/text_rules.hpp"

#include <algorithm>

#include "legtune/core/error.hpp"

namespace legtune {

std::size_t character_count(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::optional<Violation> find_text_violation(const TextRule& rule, std::string_view text,
                                             std::string_view field) {
  const std::string name(field.empty() ? rule.field : field);
  const std::size_t chars = character_count(text);
  if (chars < rule.min_chars || chars > rule.max_chars) {
    return Violation{name,
                     name + " = " + quoted_text(text) + " has " + std::to_string(chars) +
                         " characters, outside [" + std::to_string(rule.min_chars) + ", " +
                         std::to_string(rule.max_chars) + "]",
                     true,
                     static_cast<double>(chars),
                     static_cast<double>(rule.min_chars),
                     static_cast<double>(rule.max_chars)};
  }
  if (const std::string problem = text_problem(text, rule.free_text); !problem.empty()) {
    return Violation{name, name + " = " + quoted_text(text) + ": " + problem +
                               (rule.free_text ? " (expected UTF-8 text without control "
                                                 "characters other than newlines and tabs)"
                                               : " (expected UTF-8 text without control "
                                                 "characters)")};
  }
  return std::nullopt;
}

}  // namespace legtune
