// What the tests of training runs share: a scratch folder per test process, a file's bytes,
// and a small configuration (the real protocol with small networks) with overrides.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

#include "rl/experiment/experiment_config.h"

namespace fragaria::rl::test {

inline std::filesystem::path scratch(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("fragaria-" + suite + "-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// scenes/four.toml, 32 hidden units, batches of 16, a buffer of 5000; then `settings`.
inline std::string small_run_config(
    std::initializer_list<std::pair<const char*, std::string>> settings) {
  BoundConfig b;
  b.settings.set("train.scene", "scenes/four.toml", "test");
  b.settings.set("agent.hidden_units", "32", "test");
  b.settings.set("agent.batch_size", "16", "test");
  b.settings.set("agent.buffer_size", "5000", "test");
  for (const auto& [key, value] : settings) b.settings.set(key, value, "test");
  return b.settings.to_toml();
}

}  // namespace fragaria::rl::test
