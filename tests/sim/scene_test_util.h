// Helpers of the scene tests: a temporary folder holding scene files, a stand-in robot
// description and small mesh files, removed at the end of the test.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace fragaria::sim::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device entropy;
    path_ = std::filesystem::temp_directory_path() /
            ("fragaria-scene-test-" + std::to_string(entropy()) + std::to_string(entropy()));
    std::filesystem::create_directories(path_ / "robots");
    // The project's robot: `scene check` reads the URDF a scene names.
    std::filesystem::copy_file(std::filesystem::path(FRAGARIA_SOURCE_DIR) / "scenes/robots/panda.urdf",
                               path_ / "robots/panda.urdf");
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }
  // A copy of a file of the source tree.
  std::filesystem::path copy(const std::filesystem::path& source, const std::string& name) const {
    const auto file = path_ / name;
    std::filesystem::copy_file(source, file, std::filesystem::copy_options::overwrite_existing);
    return file;
  }

 private:
  std::filesystem::path path_;
};

inline std::filesystem::path source_dir() {
  return FRAGARIA_SOURCE_DIR;
}

}  // namespace fragaria::sim::testing
