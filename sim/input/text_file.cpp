#include "sim/input/text_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

#include "sim/input/input_error.h"

namespace fragaria::input {
namespace fs = std::filesystem;

std::string read_input_file(const fs::path& path, std::string_view what, std::size_t max_bytes) {
  const std::string kind(what);
  const auto refuse = [&](const std::string& reason) {
    return InputError(path.string() + ": " + reason);
  };
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw refuse("no such " + kind);
  if (fs::is_directory(status)) throw refuse("is a folder, not a " + kind);
  if (!fs::is_regular_file(status)) {
    throw refuse("not a regular file (a device, pipe or socket cannot be read as a " + kind +
                 ")");
  }
  const auto too_big = [&] {
    const bool mib = max_bytes >= (1u << 20) && max_bytes % (1u << 20) == 0;
    const std::string limit =
        mib ? std::to_string(max_bytes >> 20) + " MiB" : std::to_string(max_bytes) + " bytes";
    return refuse("larger than " + limit + ", the limit for a " + kind);
  };
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) throw too_big();
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                        &std::fclose);
  if (!file) throw refuse("cannot open the " + kind + " (" + std::strerror(errno) + ")");
  // Read at most one byte past the limit: a file that grows, or a regular file whose size
  // the file system does not report (/proc), still stops there.
  std::string text;
  char buf[1 << 16];
  while (true) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, file.get());
    text.append(buf, n);
    if (text.size() > max_bytes) throw too_big();
    if (n < sizeof buf) break;
  }
  if (std::ferror(file.get())) throw refuse("cannot read the " + kind);
  return text;
}

std::optional<TextPosition> non_ascii_outside_strings(std::string_view s) {
  enum class In { Code, Comment, Basic, Literal, MultiBasic, MultiLiteral };
  In in = In::Code;
  int line = 1;
  std::size_t line_start = 0;
  const auto starts = [&](std::size_t i, std::string_view what) {
    return s.compare(i, what.size(), what) == 0;
  };
  const auto at = [&](std::size_t i) {
    return TextPosition{line, static_cast<int>(i - line_start) + 1};
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      // A single-line string or a comment ends here (an unterminated string is the parser's
      // to report; what follows is code again).
      if (in == In::Comment || in == In::Basic || in == In::Literal) in = In::Code;
      continue;
    }
    switch (in) {
      case In::Code:
        if (static_cast<unsigned char>(c) >= 0x80) return at(i);
        if (c == '#') {
          in = In::Comment;
        } else if (starts(i, "\"\"\"")) {
          in = In::MultiBasic;
          i += 2;
        } else if (starts(i, "'''")) {
          in = In::MultiLiteral;
          i += 2;
        } else if (c == '"') {
          in = In::Basic;
        } else if (c == '\'') {
          in = In::Literal;
        }
        break;
      case In::Comment:
        break;
      case In::Basic:
        if (c == '\\') {
          if (i + 1 < s.size() && s[i + 1] != '\n') ++i;  // an escaped character
          if (static_cast<unsigned char>(s[i]) >= 0x80) return at(i);  // no such escape
        } else if (c == '"') {
          in = In::Code;
        }
        break;
      case In::Literal:
        if (c == '\'') in = In::Code;
        break;
      case In::MultiBasic:
        if (c == '\\') {
          // toml++ asks whether the character after a backslash is whitespace, and after a
          // line-ending backslash whether each character is, up to the first that is not:
          // that one must be ASCII (TOML has no escape outside ASCII either).
          std::size_t j = i + 1;
          while (j < s.size() && (s[j] == ' ' || s[j] == '\t' || s[j] == '\r' || s[j] == '\n')) {
            if (s[j] == '\n') {
              ++line;
              line_start = j + 1;
            }
            ++j;
          }
          if (j < s.size() && static_cast<unsigned char>(s[j]) >= 0x80) return at(j);
          i = j == i + 1 ? j : j - 1;  // past the escaped character or the skipped blanks
        } else if (starts(i, "\"\"\"")) {
          // Up to two more quotes may close it ("""a""""" is a, then "").
          i += 2;
          while (i + 1 < s.size() && s[i + 1] == '"') ++i;
          in = In::Code;
        }
        break;
      case In::MultiLiteral:
        if (starts(i, "'''")) {
          i += 2;
          while (i + 1 < s.size() && s[i + 1] == '\'') ++i;
          in = In::Code;
        }
        break;
    }
  }
  return std::nullopt;
}

void check_toml_text(std::string_view toml_text, std::string_view origin) {
  if (const auto at = non_ascii_outside_strings(toml_text)) {
    throw InputError(std::string(origin) + ":" + std::to_string(at->line) + ":" +
                     std::to_string(at->column) + ": " + kNonAsciiMessage);
  }
}

}  // namespace fragaria::input
