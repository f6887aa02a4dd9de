// Rounding as printed tables round: half away from zero on the shortest decimal form.
// Every expected text is worked by hand; the printf column shows where it differs.
#include "rl/analysis/table_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace fragaria::rl {
namespace {

std::string printf_fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

TEST(TableText, HalfAwayFromZero) {
  // The paper's example: 278.5 prints as 279 (printf rounds the tie to even: 278).
  EXPECT_EQ(fixed_half_away(278.5, 0), "279");
  EXPECT_EQ(printf_fixed(278.5, 0), "278");
  EXPECT_EQ(fixed_half_away(-278.5, 0), "-279");
  EXPECT_EQ(fixed_half_away(2.5, 0), "3");
  EXPECT_EQ(fixed_half_away(0.5, 0), "1");
  EXPECT_EQ(fixed_half_away(0.125, 2), "0.13");
  EXPECT_EQ(printf_fixed(0.125, 2), "0.12");
  // 0.0445 and 20.865 are stored just below the tie; their shortest form is the tie.
  EXPECT_EQ(fixed_half_away(0.0445, 3), "0.045");
  EXPECT_EQ(printf_fixed(0.0445, 3), "0.044");
  EXPECT_EQ(fixed_half_away(20.865, 2), "20.87");
  EXPECT_EQ(printf_fixed(20.865, 2), "20.86");
  // Below and above the tie, and carries.
  EXPECT_EQ(fixed_half_away(0.1534999, 3), "0.153");
  EXPECT_EQ(fixed_half_away(0.15350001, 3), "0.154");
  EXPECT_EQ(fixed_half_away(0.9995, 3), "1.000");
  EXPECT_EQ(fixed_half_away(9.9996, 3), "10.000");
  EXPECT_EQ(fixed_half_away(999.5, 0), "1000");
  EXPECT_EQ(fixed_half_away(-16.5449, 2), "-16.54");
  // Zero and what rounds to it has no sign.
  EXPECT_EQ(fixed_half_away(-0.0004, 3), "0.000");
  EXPECT_EQ(fixed_half_away(0.0, 2), "0.00");
  EXPECT_EQ(fixed_half_away(-0.0, 0), "0");
  EXPECT_EQ(fixed_half_away(1e-7, 3), "0.000");
  EXPECT_EQ(fixed_half_away(5e-4, 3), "0.001");
  EXPECT_EQ(fixed_half_away(-5e-4, 3), "-0.001");
  EXPECT_EQ(fixed_half_away(123456789.0, 0), "123456789");
  EXPECT_EQ(fixed_half_away(1.5e20, 0), "150000000000000000000");
  EXPECT_EQ(fixed_half_away(3.0, 2), "3.00");
  EXPECT_DOUBLE_EQ(rounded_half_away(0.8505, 3), 0.851);
  EXPECT_DOUBLE_EQ(rounded_half_away(26.4449, 1), 26.4);
  EXPECT_THROW(fixed_half_away(std::numeric_limits<double>::quiet_NaN(), 2), std::invalid_argument);
  EXPECT_THROW(fixed_half_away(INFINITY, 2), std::invalid_argument);
}

TEST(TableText, ThousandsSeparators) {
  EXPECT_EQ(with_thousands("21992"), "21,992");
  EXPECT_EQ(with_thousands("44"), "44");
  EXPECT_EQ(with_thousands("100"), "100");
  EXPECT_EQ(with_thousands("-100"), "-100");
  EXPECT_EQ(with_thousands("-1234.5678"), "-1,234.5678");
  EXPECT_EQ(with_thousands("1234567"), "1,234,567");
}

TEST(TableText, SignificantDigits) {
  auto s = scientific_half_away(0.005185, 3);  // the tie: up
  EXPECT_EQ(s.mantissa, "5.19");
  EXPECT_EQ(s.exponent, -3);
  s = scientific_half_away(7.2349e-4, 3);
  EXPECT_EQ(s.mantissa, "7.23");
  EXPECT_EQ(s.exponent, -4);
  s = scientific_half_away(9.995e-5, 3);  // carries into the next power of ten
  EXPECT_EQ(s.mantissa, "1.00");
  EXPECT_EQ(s.exponent, -4);
  s = scientific_half_away(1.41e-97, 3);
  EXPECT_EQ(s.mantissa, "1.41");
  EXPECT_EQ(s.exponent, -97);
  s = scientific_half_away(1.0, 3);
  EXPECT_EQ(s.mantissa, "1.00");
  EXPECT_EQ(s.exponent, 0);
  s = scientific_half_away(-0.25, 1);
  EXPECT_EQ(s.mantissa, "-3");
  EXPECT_EQ(s.exponent, -1);
  s = scientific_half_away(0.0, 3);
  EXPECT_EQ(s.mantissa, "0.00");
  EXPECT_EQ(s.exponent, 0);
}

}  // namespace
}  // namespace fragaria::rl
