// Reading the text files a user names (scenes, configs, schedules, a run's config.toml) and
// the check that TOML text must pass before a TOML parser sees it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace fragaria::input {

// Far above any scene, configuration or schedule (a scene of a thousand fruit is ~300 KB),
// and small enough that a wrong path to a large file fails at once.
inline constexpr std::size_t kMaxInputFileBytes = 8u << 20;

// The whole of `path`, which must be a regular file (not a folder, device, pipe or socket:
// `scene check /dev/zero` fails at once) of at most `max_bytes`. Throws InputError
// "PATH: REASON", the reason naming the file as `what` ("scene file", "schedule").
std::string read_input_file(const std::filesystem::path& path, std::string_view what,
                            std::size_t max_bytes = kMaxInputFileBytes);

struct TextPosition {
  int line = 0;    // 1-based
  int column = 0;  // 1-based, in bytes
};

// TOML allows characters outside ASCII only in strings and comments. toml++ 3.3.0 (Debian 12)
// asks whether such a character is whitespace in more places than that, and for U+00A1..
// U+0499 that question reaches undefined behaviour (TOML_UNREACHABLE in
// is_non_ascii_horizontal_whitespace): outside strings (`x = [0.6, 0.â`), after a backslash
// in a multi-line basic string ("""\â""") and as the first character after a line-ending
// backslash. So TOML text is checked with this before it is parsed: a character outside
// ASCII outside a string or comment, or as the first character other than blanks after a
// backslash in a basic string (TOML has no such escape), is refused. Returns the first such
// character's position, or nothing when there is none.
std::optional<TextPosition> non_ascii_outside_strings(std::string_view toml_text);

// The message for such a character, after "ORIGIN:LINE:COLUMN: ".
inline constexpr const char* kNonAsciiMessage =
    "a character outside ASCII outside a string or comment, or after a backslash (TOML "
    "allows them only in strings and comments)";

// The same as a check: throws InputError "ORIGIN:LINE:COLUMN: " + kNonAsciiMessage.
void check_toml_text(std::string_view toml_text, std::string_view origin);

}  // namespace fragaria::input
