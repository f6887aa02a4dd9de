#include "rl/analysis/table_text.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace fragaria::rl {
namespace {

// The shortest decimal digits of |value| and the power of ten of the first digit:
// |value| = d0.d1d2... x 10^exponent.
struct Digits {
  std::string digits;
  int exponent = 0;
};

Digits shortest_digits(double value, const char* what) {
  if (!std::isfinite(value))
    throw std::invalid_argument(std::string(what) + ": not a finite number");
  char buf[64];
  const auto result =
      std::to_chars(buf, buf + sizeof buf, std::fabs(value), std::chars_format::scientific);
  const std::string text(buf, result.ptr);  // "2.785e+02"
  const auto e = text.find('e');
  Digits d;
  for (std::size_t i = 0; i < e; ++i)
    if (text[i] != '.') d.digits += text[i];
  d.exponent = std::atoi(text.c_str() + e + 1);
  return d;
}

// Adds one to the last digit of a string of decimal digits; true when it carries out of
// the first digit ("999" -> "000", true).
bool increment(std::string& digits) {
  for (std::size_t i = digits.size(); i-- > 0;) {
    if (digits[i] < '9') {
      ++digits[i];
      return false;
    }
    digits[i] = '0';
  }
  return true;
}

}  // namespace

std::string fixed_half_away(double value, int decimals) {
  if (decimals < 0) throw std::invalid_argument("fixed_half_away: negative decimals");
  const Digits d = shortest_digits(value, "fixed_half_away");
  // Every digit of |value| as integer part and fraction, then cut at `decimals`.
  std::string integer, fraction;
  if (value == 0.0) {
    integer = "0";
  } else if (d.exponent >= 0) {
    const auto n = static_cast<std::size_t>(d.exponent) + 1;
    integer = d.digits.substr(0, std::min(n, d.digits.size()));
    integer.append(n > d.digits.size() ? n - d.digits.size() : 0, '0');
    fraction = n < d.digits.size() ? d.digits.substr(n) : "";
  } else {
    integer = "0";
    fraction = std::string(static_cast<std::size_t>(-d.exponent - 1), '0') + d.digits;
  }
  const auto keep = static_cast<std::size_t>(decimals);
  const bool round_up = fraction.size() > keep && fraction[keep] >= '5';
  fraction.resize(keep, '0');
  std::string all = integer + fraction;
  if (round_up && increment(all)) all.insert(all.begin(), '1');
  integer = all.substr(0, all.size() - keep);
  fraction = all.substr(all.size() - keep);
  const bool zero = all.find_first_not_of('0') == std::string::npos;
  std::string text = (value < 0 && !zero ? "-" : "") + integer;
  if (keep > 0) text += "." + fraction;
  return text;
}

double rounded_half_away(double value, int decimals) {
  return std::strtod(fixed_half_away(value, decimals).c_str(), nullptr);
}

std::string with_thousands(const std::string& fixed) {
  const std::size_t start = !fixed.empty() && fixed[0] == '-' ? 1 : 0;
  const std::size_t end = std::min(fixed.find('.'), fixed.size());
  std::string out = fixed.substr(0, start);
  for (std::size_t i = start; i < end; ++i) {
    if (i > start && (end - i) % 3 == 0) out += ',';
    out += fixed[i];
  }
  return out + fixed.substr(end);
}

Scientific scientific_half_away(double value, int significant) {
  if (significant < 1) throw std::invalid_argument("scientific_half_away: fewer than 1 digit");
  const auto keep = static_cast<std::size_t>(significant);
  Scientific s;
  std::string digits(keep, '0');
  if (value != 0.0) {
    const Digits d = shortest_digits(value, "scientific_half_away");
    digits = d.digits;
    s.exponent = d.exponent;
    const bool round_up = digits.size() > keep && digits[keep] >= '5';
    digits.resize(keep, '0');
    if (round_up && increment(digits)) {  // 9.995 -> 10.0: one more power of ten
      digits[0] = '1';
      ++s.exponent;
    }
  }
  if (value < 0) s.mantissa.push_back('-');
  s.mantissa.push_back(digits[0]);
  if (keep > 1) {
    s.mantissa.push_back('.');
    s.mantissa.append(digits, 1, std::string::npos);
  }
  return s;
}

}  // namespace fragaria::rl
