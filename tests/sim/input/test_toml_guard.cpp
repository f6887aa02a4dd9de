// The guard in front of toml++ (sim/input/text_file.h), shown against the undefined behaviour
// it prevents. This test is built with toml++ compiled into it (TOML_HEADER_ONLY=1, not
// Debian's libtomlplusplus.so) and with -fsanitize=undefined -fno-sanitize-recover, so that
// toml++ 3.3.0 reaching TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace aborts the
// process instead of doing whatever the optimised library happens to do (Debian's build
// reports a plausible syntax error for `0.â`, by chance). The raw parser dies on each case;
// fragaria's reader (Settings::load_toml, the one every config goes through) refuses it with
// the line and column. Without the guard the reader's tests abort.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "sim/input/input_error.h"
#include "sim/input/settings.h"
#include "sim/input/text_file.h"

namespace fragaria::input {
namespace {

struct Case {
  std::string text;
  int line, column;
};

// Each reaches the unreachable in toml++ 3.3.0 (checked by RawParserReachesUnreachable).
const std::vector<Case>& cases() {
  static const std::vector<Case> all{
      {"[scene]\nposition_m = [0.6, 0.0, 0.\xc3\xa2\n", 2, 27},     // in a number
      {"[scene]\n\xc3\xa2 = 1\n", 2, 1},                                // a bare key
      {"[sc\xc3\xa2ne]\n", 1, 4},                                       // a table's name
      {"[scene]\nname = \"\"\"\\\xc3\xa2\"\"\"\n", 2, 12},              // escaped in """
      {"[scene]\nname = \"\"\"x\\\n\n  \xc3\xa2 \"\"\"\n", 4, 3},       // after a line-ending backslash
      {"[scene]\nname = \"\"\"x\\ \xc3\xa2\"\"\"\n", 2, 14},            // after '\ '
  };
  return all;
}

struct Scene {
  std::string name = "four";
  double x = 0;
  template <class V>
  void for_each_field(V& v) {
    v.field("name", name);
    v.field("x", x);
  }
};

struct TomlGuardReader : ::testing::Test {
  Scene scene;
  Settings settings;
  TomlGuardReader() { settings.section("scene", scene); }
};

TEST(TomlGuard, RawParserReachesUnreachable) {
#if TOML_LIB_MAJOR == 3 && TOML_LIB_MINOR == 3 && TOML_LIB_PATCH == 0
  for (const Case& c : cases()) {
    EXPECT_DEATH(
        {
          try {
            (void)toml::parse(c.text, std::string_view("raw.toml"));
          } catch (const toml::parse_error&) {
          }
        },
        "unreachable program point")
        << c.text;
  }
#else
  GTEST_SKIP() << "toml++ " << TOML_LIB_MAJOR << "." << TOML_LIB_MINOR << "." << TOML_LIB_PATCH
               << ", not 3.3.0: see whether the guard is still needed";
#endif
}

TEST_F(TomlGuardReader, ReaderRefusesWithLineAndColumn) {
  for (const Case& c : cases()) {
    try {
      settings.load_toml(c.text, "cfg.toml");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "cfg.toml:" + std::to_string(c.line) + ":" +
                                           std::to_string(c.column) + ": " + kNonAsciiMessage)
          << c.text;
    }
  }
}

// Every character of U+00A1..U+049F (where the unreachable lies): refused outside strings,
// and read without undefined behaviour in every kind of string and in a comment.
TEST_F(TomlGuardReader, EveryCharacterOfTheRange) {
  for (char32_t cp = 0xA1; cp <= 0x49F; ++cp) {
    std::string ch;
    ch += static_cast<char>(0xC0 | (cp >> 6));
    ch += static_cast<char>(0x80 | (cp & 0x3F));
    EXPECT_THROW(settings.load_toml("[scene]\nx = 1 " + ch + "\n", "a.toml"), InputError);
    EXPECT_THROW(settings.load_toml("[scene]\nx = " + ch + "\n", "a.toml"), InputError);
    for (const std::string& value :
         {"\"" + ch + "\"", "'" + ch + "'", "\"\"\"\n" + ch + "\\t\"\"\"", "'''\\" + ch + "'''",
          "\"\"\"a\\\n  b" + ch + "\"\"\""}) {
      settings.load_toml("[scene]\nname = " + value + " # " + ch + "\n", "b.toml");
      EXPECT_NE(scene.name.find(ch), std::string::npos) << value;
    }
  }
}

}  // namespace
}  // namespace fragaria::input
