// Reading the files a user names, and the check TOML text passes before a parser sees it.
#include "sim/input/text_file.h"

#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "sim/input/input_error.h"

namespace fragaria::input {
namespace {
namespace fs = std::filesystem;

std::string refusal(const fs::path& path, std::size_t limit = kMaxInputFileBytes) {
  try {
    read_input_file(path, "scene file", limit);
  } catch (const InputError& e) {
    return e.what();
  }
  return "read";
}

TEST(ReadInputFile, OnlyRegularFilesOfLimitedSize) {
  const fs::path dir = fs::temp_directory_path() / ("fragaria-text-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "a.toml";
  std::ofstream(file) << "name = \"a\"\n";
  EXPECT_EQ(read_input_file(file, "scene file"), "name = \"a\"\n");
  EXPECT_EQ(refusal(file, 4), file.string() + ": larger than 4 bytes, the limit for a scene file");
  EXPECT_EQ(refusal(dir), dir.string() + ": is a folder, not a scene file");
  EXPECT_EQ(refusal(dir / "none.toml"), (dir / "none.toml").string() + ": no such scene file");
  // A device is refused at once instead of read until memory runs out.
  EXPECT_EQ(refusal("/dev/zero"),
            "/dev/zero: not a regular file (a device, pipe or socket cannot be read as a scene "
            "file)");
  fs::remove_all(dir);
}

TEST(TomlGuard, NonAsciiOnlyInStringsAndComments) {
  EXPECT_FALSE(non_ascii_outside_strings("name = \"fraise \xc3\xa2\" # \xc3\xa9t\xc3\xa9\n"));
  EXPECT_FALSE(non_ascii_outside_strings("a = '''\n\xc3\xa2\n'''\nb = \"\"\"x\\\"\xc3\xa2\"\"\"\n"));
  EXPECT_FALSE(non_ascii_outside_strings("\"cl\xc3\xa9\" = 1\n"));  // a quoted key is a string
  // The case that reaches TOML_UNREACHABLE in toml++ 3.3.0: a-circumflex in a number.
  const auto at = non_ascii_outside_strings("position_m = [0.6, 0.0, 0.\xc3\xa2");
  ASSERT_TRUE(at);
  EXPECT_EQ(at->line, 1);
  EXPECT_EQ(at->column, 27);
  // A string that ends at the line's end does not hide what follows.
  const auto next = non_ascii_outside_strings("a = \"open\nb = \xc2\xa0 1\n");
  ASSERT_TRUE(next);
  EXPECT_EQ(next->line, 2);
  EXPECT_EQ(next->column, 5);
  // After a backslash in a basic string: the escaped character, and the first one after a
  // line-ending backslash (toml++ asks whether they are whitespace).
  const auto escaped = non_ascii_outside_strings("a = \"\"\"x\\\xc3\xa2\"\"\"\n");
  ASSERT_TRUE(escaped);
  EXPECT_EQ(escaped->column, 10);
  const auto line_end = non_ascii_outside_strings("a = \"\"\"x\\ \r\n\n \t\xc3\xa2\"\"\"\n");
  ASSERT_TRUE(line_end);
  EXPECT_EQ(line_end->line, 3);
  EXPECT_EQ(line_end->column, 3);
  EXPECT_TRUE(non_ascii_outside_strings("a = \"\\\xc3\xa2\"\n"));
  // Past a line-ending backslash's blanks, the string goes on (and closes) as before.
  EXPECT_FALSE(non_ascii_outside_strings("a = \"\"\"x\\\n  y\xc3\xa2\\\"\"\"\"\n# \xc3\xa2\n"));
  EXPECT_FALSE(non_ascii_outside_strings("a = \"\"\"x\\\n\"\"\"\nb = '\xc3\xa2'\n"));
  EXPECT_TRUE(non_ascii_outside_strings("a = \"\"\"x\\\n\"\"\"\nb = \xc3\xa2\n"));
  try {
    check_toml_text("x = 1\ny = \xe2\x80\x83 1", "f.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), std::string("f.toml:2:5: ") + kNonAsciiMessage);
  }
  // Text the guard passes parses (or fails) cleanly.
  EXPECT_NO_THROW(toml::parse("name = \"fraise \xc3\xa2\"\n"));
}

}  // namespace
}  // namespace fragaria::input
