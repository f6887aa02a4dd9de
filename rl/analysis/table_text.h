// Numbers as printed tables print them (docs/statistics.md, "Rounding"): rounded half away
// from zero, on the value's shortest decimal form (the fewest digits that read back to the
// same double). So 278.5 prints as 279 and 0.0445 as 0.045, as a reader rounding the
// printed value would, where printf rounds the binary value half to even (278) or below
// the tie (0.044).
#pragma once

#include <string>

namespace fragaria::rl {

// `value` to `decimals` places (0 or more), e.g. "279", "-16.54"; never "-0.000".
// Throws std::invalid_argument for NaN or infinity.
std::string fixed_half_away(double value, int decimals);

// The number that fixed_half_away(value, decimals) prints.
double rounded_half_away(double value, int decimals);

// Thousands separated by commas in the integer part: "21992" -> "21,992", "-1234.5" -> "-1,234.5".
std::string with_thousands(const std::string& fixed);

// `value` to `significant` digits (1 or more), half away from zero: "5.19" and -3 for
// 0.005185. Zero gives "0.00" (as many zeros) and 0. Throws for NaN or infinity.
struct Scientific {
  std::string mantissa;
  int exponent = 0;
};
Scientific scientific_half_away(double value, int significant);

}  // namespace fragaria::rl
