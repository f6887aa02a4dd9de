// `fragaria scene check FILE`: validates a scene file. Prints every problem (file, key
// path, value, message), one per line, and exits 2 if there is any; otherwise prints a
// one-line summary and exits 0.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "sim/scene_file.h"

namespace fragaria::app {
namespace {

int check_scene_file(const std::string& file) {
  const std::vector<sim::SceneProblem> problems = sim::scene_file_problems(file);
  if (!problems.empty()) {
    for (const auto& p : problems) std::printf("%s\n", p.to_string().c_str());
    std::printf("%s: %zu problem%s\n", file.c_str(), problems.size(),
                problems.size() == 1 ? "" : "s");
    return 2;
  }
  const sim::SceneSpec spec = sim::load_scene(file);
  const int ripe = spec.ripe_count();
  const int unripe = static_cast<int>(spec.fruits.size()) - ripe;
  std::printf("%s: ok: scene \"%s\", %d ripe and %d unripe fruit, %zu leaves, %s, robot %s\n",
              file.c_str(), spec.name.c_str(), ripe, unripe, spec.leaves.size(),
              spec.ridge.enabled ? "a ridge" : "no ridge", spec.robot.urdf.c_str());
  return 0;
}

}  // namespace

void add_scene_command(CLI::App& cli, Runner& run) {
  CLI::App* scene = cli.add_subcommand("scene", "Scene files (TOML, docs/scene-format.md)");
  scene->require_subcommand(1);
  CLI::App* check = scene->add_subcommand(
      "check", "Validate a scene file: print every problem and exit 2, or a summary and exit 0");
  auto file = std::make_shared<std::string>();
  check->add_option("FILE", *file, "the scene file")->required();
  check->callback([&run, file] { run = [file] { return check_scene_file(*file); }; });
}

}  // namespace fragaria::app
