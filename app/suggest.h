// The nearest of a few names to a mistyped one (`fragaria trian` -> train), by edit
// distance, and the check main() runs before parsing: a word where a subcommand is
// required that names none is an error that suggests the nearest.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace fragaria::app {

// Edits (insert, delete, substitute, or swap two neighbours) that turn `a` into `b`: the
// optimal-string-alignment distance.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `word`, if it is near enough to be a typo of it: at most two
// edits, and fewer than half of the word's letters. Ties go to the first candidate.
std::optional<std::string> nearest_name(const std::string& word,
                                        const std::vector<std::string>& candidates);

// Walks the command words of argv down the subcommands of `cli`; at the first word that
// stands where a subcommand is required and names none, returns the message for it
// ("unknown command 'trian' (did you mean 'train'?) ..."). Empty when there is none.
std::string unknown_command_message(const CLI::App& cli, int argc, const char* const* argv);

}  // namespace fragaria::app
