// Checks of numeric command-line values with messages that name the value and the range (CLI11's
// own range validators print the type's limits).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <regex>
#include <string>

namespace fragaria::app {

// An integer >= min (seeds: 0, counts: 1); "-1" given to an unsigned option is refused here
// rather than wrapping around.
inline CLI::Validator integer_at_least(std::int64_t min, const std::string& what) {
  return CLI::Validator(
      [min, what](std::string& text) -> std::string {
        std::size_t used = 0;
        long long value = 0;
        try {
          value = std::stoll(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size())
          return "'" + text + "': expected a whole number (" + what + ")";
        if (value < min)
          return std::to_string(value) + ": expected " + std::to_string(min) + " or more (" +
                 what + ")";
        return {};
      },
      ">=" + std::to_string(min));
}

// A text matching `pattern` (ECMAScript regex), e.g. a Slurm time limit.
inline CLI::Validator matches(const std::string& pattern, const std::string& what) {
  return CLI::Validator(
      [re = std::regex(pattern), what](std::string& text) -> std::string {
        if (std::regex_match(text, re)) return {};
        return "'" + text + "': expected " + what;
      },
      what);
}

}  // namespace fragaria::app
