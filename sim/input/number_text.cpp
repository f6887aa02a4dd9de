#include "sim/input/number_text.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace fragaria::input {
namespace {

bool digit(char c) { return c >= '0' && c <= '9'; }

// The length of the number grammar's match at the start of `s` when it covers all of `s`,
// with the position of the first character after the sign; 0 otherwise.
bool number_shape(std::string_view s, std::size_t& after_sign) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  after_sign = i;
  std::size_t digits = 0;
  while (i < s.size() && digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent = 0;
    while (i < s.size() && digit(s[i])) ++i, ++exponent;
    if (exponent == 0) return false;
  }
  return i == s.size();
}

}  // namespace

bool looks_like_number(std::string_view text) {
  std::size_t after_sign = 0;
  return number_shape(text, after_sign);
}

std::optional<double> parse_real(std::string_view text) {
  std::size_t after_sign = 0;
  if (!number_shape(text, after_sign)) return std::nullopt;
  // from_chars takes no '+'; its '-' is part of the number.
  const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
  const char* end = text.data() + text.size();
  double value = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_integer(std::string_view text) {
  std::size_t after_sign = 0;
  if (!number_shape(text, after_sign)) return std::nullopt;
  const bool plain_digits = text.find_first_of(".eE") == std::string_view::npos;
  if (plain_digits) {
    const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
    const char* end = text.data() + text.size();
    std::int64_t value = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr != end) return std::nullopt;
    return value;
  }
  const auto real = parse_real(text);
  // 2^63 is exactly representable; everything below it that is whole converts exactly.
  constexpr double kLimit = 9223372036854775808.0;
  if (!real || *real != std::floor(*real) || *real >= kLimit || *real < -kLimit) {
    return std::nullopt;
  }
  return static_cast<std::int64_t>(*real);
}

std::string format_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  std::string s(buf, result.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

}  // namespace fragaria::input
