// The one exception type for bad user input: a malformed or out-of-range setting, a scene or
// config file that cannot be read, a missing run directory, a refused command-line value.
// app/main.cpp maps it to exit code 2; every other exception is exit code 1. Internal
// invariants (shapes that do not match, a state that cannot happen) throw std::logic_error or
// std::invalid_argument instead, never this, so that a fault of ours never reads as the
// user's. The message names the origin (file and line, --set, schedule line), the key or
// option, the value and what was expected.
#pragma once

#include <stdexcept>
#include <string>

namespace fragaria {

class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

}  // namespace fragaria
