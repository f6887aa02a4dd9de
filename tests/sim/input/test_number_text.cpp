// Numbers as every way in reads them: decimal and scientific notation only.
#include "sim/input/number_text.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fragaria::input {
namespace {

TEST(ParseReal, DecimalAndScientificOnly) {
  EXPECT_EQ(parse_real("80"), 80.0);
  EXPECT_EQ(parse_real("-5"), -5.0);
  EXPECT_EQ(parse_real("+0.5"), 0.5);
  EXPECT_EQ(parse_real(".5"), 0.5);
  EXPECT_EQ(parse_real("5."), 5.0);
  EXPECT_EQ(parse_real("1e-3"), 1e-3);
  EXPECT_EQ(parse_real("2.5E+2"), 250.0);
  for (const char* bad : {"0x10", "0X1p3", "inf", "-inf", "nan", "NaN", "infinity", "1e", "e5",
                          ".", "-", "", " 5", "5 ", "1,5", "1_000", "12abc", "1e999", "--1"}) {
    EXPECT_FALSE(parse_real(bad)) << bad;
  }
}

TEST(ParseReal, TellsOutOfRangeFromNotANumber) {
  EXPECT_TRUE(looks_like_number("1e999"));
  EXPECT_FALSE(looks_like_number("0x10"));
  EXPECT_FALSE(looks_like_number("nan"));
}

TEST(ParseInteger, WholeNumbersInAnyDecimalForm) {
  EXPECT_EQ(parse_integer("256"), 256);
  EXPECT_EQ(parse_integer("-3"), -3);
  EXPECT_EQ(parse_integer("1e6"), 1000000);
  EXPECT_EQ(parse_integer("2.0"), 2);
  EXPECT_EQ(parse_integer("9223372036854775807"), INT64_MAX);
  EXPECT_FALSE(parse_integer("9223372036854775808"));
  EXPECT_FALSE(parse_integer("9.3e18"));
  EXPECT_FALSE(parse_integer("2.5"));
  EXPECT_FALSE(parse_integer("0x10"));
  EXPECT_FALSE(parse_integer("010x"));
}

TEST(FormatReal, ShortestRoundTripAlwaysAFloat) {
  EXPECT_EQ(format_real(80.0), "80.0");
  EXPECT_EQ(format_real(3e-4), "3e-04");  // the shorter of the two forms
  EXPECT_EQ(format_real(0.08), "0.08");
  EXPECT_EQ(format_real(-1e-9), "-1e-09");  // not %f's -0.000000
  EXPECT_EQ(format_real(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_real(1e5), "1e+05");
  EXPECT_EQ(format_real(256.0), "256.0");
  EXPECT_EQ(parse_real(format_real(0.1 + 0.2)), 0.1 + 0.2);
}

}  // namespace
}  // namespace fragaria::input
