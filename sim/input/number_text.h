// Numbers as users write them and as fragaria writes them back. Every way a setting comes in
// (TOML files, --set, schedules, the TUI's fields) reads numbers with these, so "0x10",
// "inf", "nan", "1e" and " 5" are refused everywhere alike, and every message and file
// prints a number in its shortest form that reads back to the same value.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace fragaria::input {

// Decimal or scientific notation only: an optional sign, digits with an optional decimal
// point (at least one digit), an optional exponent (e or E, optional sign, digits). Finite
// values only: "1e999" is out of range. Nothing before or after.
std::optional<double> parse_real(std::string_view text);

// A whole number: decimal digits with an optional sign, or a decimal or scientific number
// whose value is whole ("1e6", "2.0"), within the 64-bit range.
std::optional<std::int64_t> parse_integer(std::string_view text);

// Whether `text` has the shape of a number (the grammar of parse_real) whatever its size:
// tells "out of range" from "not a number" in messages.
bool looks_like_number(std::string_view text);

// The shortest text that reads back to the same double, always with a '.' or an exponent
// ("80.0", "0.0003", "1e-09") so that TOML reads it as a float. "nan", "inf", "-inf" for
// the non-finite values (messages only: no setting holds them).
std::string format_real(double v);

}  // namespace fragaria::input
