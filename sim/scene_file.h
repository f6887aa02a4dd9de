// Scene files (TOML, format in docs/scene-format.md) to and from SceneSpec, and the
// semantic check of a spec. Bad files are reported with the file, the key path
// (e.g. `fruits[2].position`), the value and what was expected.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/input/input_error.h"
#include "sim/scene_spec.h"

namespace fragaria::sim {

// One thing wrong with a scene file or spec.
struct SceneProblem {
  std::string file;      // the scene file ("" if the spec came from elsewhere)
  std::string key_path;  // e.g. "fruits[2].position"; "" for the whole file (syntax errors)
  std::string value;     // the offending value as written, or "" if missing
  std::string message;   // what is wrong / what was expected
  int line = 0;          // line of the key in the file, 0 if not known
  // "FILE[:LINE]: KEY = VALUE: MESSAGE" (FILE:LINE:COL for syntax errors)
  std::string to_string() const;
};

// Bad scene input: every problem found, what() lists them one per line.
class SceneFileError : public InputError {
 public:
  explicit SceneFileError(std::vector<SceneProblem> problems);
  const std::vector<SceneProblem>& problems() const { return problems_; }

 private:
  std::vector<SceneProblem> problems_;
};

// Parses TOML text: unknown keys, wrong types, bad enum values and files that do not exist
// (URDF, meshes; resolved relative to the directory of `file`) are problems. Throws
// SceneFileError with all of them. Does not run check_scene. `file` names the text in
// messages and becomes SceneSpec::source_path.
SceneSpec parse_scene(std::string_view toml_text, const std::filesystem::path& file);

// Reads and parses a scene file (parse_scene), then checks it (check_scene); throws
// SceneFileError listing every problem of either stage (an unreadable file is a problem too).
SceneSpec load_scene(const std::filesystem::path& file);

// Every problem of a scene file, in the order of the file's lines: read and parse problems,
// and (unless the file could not be parsed into a meaningful spec: syntax errors, wrong
// types, unknown keys) the check's. Empty: load_scene(file) succeeds.
std::vector<SceneProblem> scene_file_problems(const std::filesystem::path& file);

// Semantic problems of a spec: non-positive sizes and timesteps, non-unit quaternions
// (|q| off 1 by more than 1e-6), joint counts, fruit inside the ridge, ripe fruit out of the
// arm's reach (0.855 m from the shoulder, 0.333 m above the base, with the randomisation's
// worst-case offsets), overlapping fruit, empty or inverted ranges... File = spec.source_path.
std::vector<SceneProblem> check_scene(const SceneSpec& spec);

// The spec as TOML text, every field written; parse_scene of it gives back an equal spec.
std::string scene_to_toml(const SceneSpec& spec);

// Writes scene_to_toml(spec) atomically (temporary file, flush, rename). Throws
// std::runtime_error if it cannot be written.
void save_scene(const SceneSpec& spec, const std::filesystem::path& file);

// Field-by-field equality (source_path is ignored).
bool scene_specs_equal(const SceneSpec& a, const SceneSpec& b);

// The arm's reach used by check_scene: Panda shoulder (joint 2) height above the base and
// the farthest the flange gets from it (0.316 + 0.384 + 0.088 + 0.107 ~ 0.855 m with the
// elbow offsets folded in, franka-panda.md).
inline constexpr double kPandaShoulderHeightM = 0.333;
inline constexpr double kPandaReachM = 0.855;

}  // namespace fragaria::sim
