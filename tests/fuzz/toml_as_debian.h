// Included first in every file of the fuzz build (-include): toml++ as Debian builds
// libtomlplusplus.so, with its internal assertions off and no TOML_ASSUME (g++ 12 has no
// __builtin_assume), so that the fuzzer meets the parser fragaria runs with. Without it,
// clang's build stops at toml++'s own `assert(is_bare_key_character(*cp) || ...)` in
// parse_key for a table header such as `[=]` or `[` NUL, which Debian's library (and this
// build) reports as a syntax error.
#pragma once
#define TOML_ASSERT(expr) static_assert(true)
