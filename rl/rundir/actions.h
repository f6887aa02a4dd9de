// actions.bin: every ended episode's actions, with what rebuilding its reset needs (its seed
// and the live settings that differed from config.toml when it began, and the live changes
// that applied during it), so that an episode of episodes.csv can be replayed exactly
// (`fragaria render --run DIR --episode N`). The same record of one unfinished episode is
// how the TUI hands the world as the trainer has it to `fragaria render`.
//
// The file: "FRAGACT1", then records, each a u32 byte count, the record, and a u32
// FNV-1a checksum of the record (little-endian, float32 actions). A record cut short by a
// crash or still being written is left out by the reader; a damaged one is an error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fragaria::rl {

inline constexpr std::string_view kActionsFile = "actions.bin";
inline constexpr std::string_view kActionsMagic = "FRAGACT1";

struct EpisodeActions {
  struct Change {
    int episode_step = 0;  // applied before the action with this index (0: after the reset)
    std::string key, value;
  };
  std::int64_t episode = 0;  // as episodes.csv numbers it
  std::uint64_t seed = 0;    // the reset's seed
  std::int64_t start_step = 0;
  int action_size = 0;
  // Live settings (key, value) that differed from the run's config.toml at the reset.
  std::vector<std::pair<std::string, std::string>> start_settings;
  std::vector<Change> changes;  // in the order they applied
  std::vector<float> actions;   // steps x action_size, as the environment was given them

  int steps() const {
    return action_size > 0 ? static_cast<int>(actions.size()) / action_size : 0;
  }
};

// One record as it is appended to the file (count, record, checksum).
std::string encode_episode_actions(const EpisodeActions& record);

// The records of `file` whose episode is `episode` (nullopt when there is none). Throws
// std::invalid_argument naming the file and the byte offset when it cannot be read, is not
// an actions file, or holds a damaged record.
std::optional<EpisodeActions> find_episode_actions(const std::filesystem::path& file,
                                                   std::int64_t episode);
// Every whole record of `file`, in file order (the same errors).
std::vector<EpisodeActions> read_episode_actions(const std::filesystem::path& file);

// Writes a file holding only `record` (atomically): the TUI's unfinished episode.
void write_episode_actions_file(const std::filesystem::path& file, const EpisodeActions& record);

}  // namespace fragaria::rl
