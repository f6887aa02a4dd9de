// Typo suggestions: the edit distance against values counted by hand, the nearness rule,
// the walk down the subcommands, and `fragaria trian` from the real executable.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <sys/wait.h>

#include "app/suggest.h"

namespace fragaria::app {
namespace {

TEST(Suggest, EditDistance) {
  EXPECT_EQ(edit_distance("trian", "train"), 1u);     // one swap of neighbours
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // k->s, e->i, +g
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("summary", "summary"), 0u);
  // Optimal string alignment never edits a swapped pair again: "ca" -> "abc" takes 3
  // (the unrestricted Damerau distance would be 2).
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);
}

TEST(Suggest, NearestNameOnlyWhenNearEnough) {
  const std::vector<std::string> commands{"scene", "train", "eval",   "report", "summary",
                                          "rollout", "render", "plot", "tui",    "sweep"};
  EXPECT_EQ(nearest_name("trian", commands), "train");
  EXPECT_EQ(nearest_name("sumary", commands), "summary");
  EXPECT_EQ(nearest_name("rendr", commands), "render");
  EXPECT_EQ(nearest_name("tu", commands), "tui");      // 1 edit of 3 letters
  EXPECT_EQ(nearest_name("xyz", commands), std::nullopt);
  EXPECT_EQ(nearest_name("ren", commands), std::nullopt);  // 3 edits from render
  EXPECT_EQ(nearest_name("ab", {"cd"}), std::nullopt);     // 2 of 2 letters: no likeness
}

TEST(Suggest, UnknownCommandMessages) {
  CLI::App cli;
  cli.require_subcommand(1);
  cli.add_subcommand("train");
  cli.add_subcommand("tui");
  CLI::App* scene = cli.add_subcommand("scene");
  scene->require_subcommand(1);
  scene->add_subcommand("check");
  scene->add_subcommand("edit");
  auto message = [&](std::vector<const char*> argv) {
    return unknown_command_message(cli, static_cast<int>(argv.size()), argv.data());
  };
  EXPECT_EQ(message({"fragaria", "trian"}),
            "unknown command 'fragaria trian'; did you mean 'train'? (fragaria --help lists the "
            "commands: train tui scene)");
  EXPECT_EQ(message({"fragaria", "scene", "chek", "f.toml"}),
            "unknown command 'fragaria scene chek'; did you mean 'check'? (fragaria scene --help "
            "lists the commands: check edit)");
  EXPECT_EQ(message({"fragaria", "frobnicate"}),
            "unknown command 'fragaria frobnicate' (fragaria --help lists the commands: train tui "
            "scene)");
  EXPECT_EQ(message({"fragaria", "train", "--steps", "5"}), "");
  EXPECT_EQ(message({"fragaria", "--version"}), "");
  EXPECT_EQ(message({"fragaria", "train", "extra"}), "");  // train has no subcommands
  EXPECT_EQ(message({"fragaria", "scene", "check", "f.toml"}), "");
}

TEST(Suggest, TheExecutableSuggests) {
  const std::string binary = FRAGARIA_BINARY;
  if (binary.empty()) GTEST_SKIP() << "FRAGARIA_BINARY is not built";
  FILE* pipe = popen(("'" + binary + "' trian 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[512];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_NE(out.find("unknown command 'fragaria trian'; did you mean 'train'?"), std::string::npos)
      << out;
}

}  // namespace
}  // namespace fragaria::app
