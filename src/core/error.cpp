#include "legtune/core/error.hpp"

#include <algorithm>
#include <charconv>
#include <string>
#include <utility>

namespace legtune {

namespace {

/// Length of the UTF-8 sequence starting at text[i] (1-4), or 0 if it is not valid UTF-8
/// (overlong forms, surrogates and values above U+10FFFF are invalid).
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned cp = 0;
  if ((c & 0xE0) == 0xC0) {
    n = 2, cp = c & 0x1Fu;
  } else if ((c & 0xF0) == 0xE0) {
    n = 3, cp = c & 0x0Fu;
  } else if ((c & 0xF8) == 0xF0) {
    n = 4, cp = c & 0x07u;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3Fu);
  }
  const unsigned min_cp[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < min_cp[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

bool is_control(std::string_view text, std::size_t i, std::size_t length) {
  const auto c = static_cast<unsigned char>(text[i]);
  if (length == 1) return c < 0x20 || c == 0x7F;
  // C1 controls U+0080..U+009F are encoded C2 80..C2 9F.
  return length == 2 && c == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0;
}

std::string hex_byte(unsigned char c) {
  const char* digits = "0123456789abcdef";
  const char text[4] = {'\\', 'x', digits[c >> 4], digits[c & 15]};
  return std::string(text, 4);
}

}  // namespace

std::string quoted_text(std::string_view text, std::size_t max_bytes) {
  std::string out = "'";
  std::size_t i = 0;
  while (i < text.size() && i < max_bytes) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0 || is_control(text, i, n)) {
      for (std::size_t k = 0; k < std::max<std::size_t>(n, 1); ++k)
        out += hex_byte(static_cast<unsigned char>(text[i + k]));
      i += std::max<std::size_t>(n, 1);
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  out += "'";
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string text_problem(std::string_view text, bool allow_newlines) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0) return "byte " + std::to_string(i) + " is not valid UTF-8";
    const bool newline = text[i] == '\n' || text[i] == '\t';
    if (is_control(text, i, n) && !(allow_newlines && newline)) {
      std::string bytes;
      for (std::size_t k = 0; k < n; ++k) bytes += hex_byte(static_cast<unsigned char>(text[i + k]));
      return "byte " + std::to_string(i) + " is the control character " + bytes;
    }
    i += n;
  }
  return {};
}

std::string format_number(double value) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc{}) return "?";
  return std::string(buf, end);
}

std::string outside_message(std::string_view field, std::string_view value, double lower,
                            double upper) {
  return std::string(field) + " = " + std::string(value) + " is outside [" + format_number(lower) +
         ", " + format_number(upper) + "]";
}

std::string outside_message(std::string_view field, double value, double lower, double upper) {
  return outside_message(field, format_number(value), lower, upper);
}

Violation out_of_bounds(std::string_view field, double value, double lower, double upper) {
  return Violation{
      std::string(field), outside_message(field, value, lower, upper), true, value, lower, upper};
}

ViolationError::ViolationError(std::string_view where, Violation violation)
    : Error(where.empty() ? violation.message : std::string(where) + ": " + violation.message),
      violation_(std::move(violation)) {}

void throw_out_of_bounds(std::string_view where, std::string_view field, double value, double lo,
                         double hi) {
  throw ViolationError(where, out_of_bounds(field, value, lo, hi));
}

void throw_unexpected(std::string_view where, std::string_view field, std::string_view expected,
                      std::string_view got) {
  throw Error(std::string(where) + ": " + std::string(field) + ": expected " + std::string(expected) +
              ", got " + std::string(got));
}

}  // namespace legtune
