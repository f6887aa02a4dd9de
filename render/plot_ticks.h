// Axis ticks for the figures: "nice" tick values (1, 2, 2.5 or 5 times a power
// of ten) covering a range, and their labels with just enough decimals.
#pragma once

#include <string>
#include <vector>

namespace fragaria::render {

// Ticks inside [lo, hi] spaced by a nice step chosen so that about
// `target_count` ticks fall in the range (at least two when lo < hi).
// lo == hi gives the single tick lo. Throws std::invalid_argument when
// lo > hi or either is not finite.
std::vector<double> nice_ticks(double lo, double hi, int target_count = 5);

// The step nice_ticks uses for that range.
double nice_tick_step(double lo, double hi, int target_count = 5);

// A label for `value` with as many decimals as `step` needs ("0.25", "1e+05"
// style for very large or small steps, "-0" printed as "0").
std::string format_tick(double value, double step);

}  // namespace fragaria::render
