#include "rl/rundir/actions.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "rl/experiment/binary_io.h"
#include "rl/experiment/run_files.h"

namespace fragaria::rl {
namespace {

constexpr std::uint32_t kRecordVersion = 1;
// Far above any episode (max_steps is at most a few thousand, 7 floats a step).
constexpr std::uint32_t kMaxRecordBytes = 64u << 20;

std::string record_body(const EpisodeActions& r) {
  std::ostringstream out;
  write_pod(out, kRecordVersion);
  write_pod(out, r.episode);
  write_pod(out, r.seed);
  write_pod(out, r.start_step);
  write_pod<std::int32_t>(out, r.action_size);
  write_pod<std::uint64_t>(out, r.start_settings.size());
  for (const auto& [key, value] : r.start_settings) {
    write_string(out, key);
    write_string(out, value);
  }
  write_pod<std::uint64_t>(out, r.changes.size());
  for (const auto& c : r.changes) {
    write_pod<std::int32_t>(out, c.episode_step);
    write_string(out, c.key);
    write_string(out, c.value);
  }
  write_vector(out, r.actions);
  return std::move(out).str();
}

EpisodeActions parse_body(const std::string& body) {
  std::istringstream in(body);
  if (read_pod<std::uint32_t>(in) != kRecordVersion)
    throw std::invalid_argument("a record of another version");
  EpisodeActions r;
  r.episode = read_pod<std::int64_t>(in);
  r.seed = read_pod<std::uint64_t>(in);
  r.start_step = read_pod<std::int64_t>(in);
  r.action_size = read_pod<std::int32_t>(in);
  const auto settings = read_pod<std::uint64_t>(in);
  if (settings > body.size()) throw std::invalid_argument("implausible size");
  for (std::uint64_t i = 0; i < settings; ++i) {
    std::string key = read_string(in);
    r.start_settings.emplace_back(std::move(key), read_string(in));
  }
  const auto changes = read_pod<std::uint64_t>(in);
  if (changes > body.size()) throw std::invalid_argument("implausible size");
  for (std::uint64_t i = 0; i < changes; ++i) {
    EpisodeActions::Change c;
    c.episode_step = read_pod<std::int32_t>(in);
    c.key = read_string(in);
    c.value = read_string(in);
    r.changes.push_back(std::move(c));
  }
  r.actions = read_vector<float>(in);
  if (r.action_size < 1 || r.actions.size() % static_cast<std::size_t>(r.action_size) != 0)
    throw std::invalid_argument("actions do not fill whole steps");
  if (in.peek() != std::char_traits<char>::eof()) throw std::invalid_argument("trailing bytes");
  return r;
}

// Calls `each(record)` for every whole record; stops early when it returns false.
template <class Each>
void scan(const std::filesystem::path& file, Each each) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open the actions record");
  std::string magic(kActionsMagic.size(), '\0');
  if (!in.read(magic.data(), static_cast<std::streamsize>(magic.size())) || magic != kActionsMagic)
    throw std::invalid_argument(file.string() + ": not an actions record (no " +
                                std::string(kActionsMagic) + " header)");
  std::uint64_t offset = kActionsMagic.size();
  while (true) {
    std::uint32_t size = 0;
    if (!in.read(reinterpret_cast<char*>(&size), sizeof size)) return;  // the end (or torn)
    if (size > kMaxRecordBytes)
      throw std::invalid_argument(file.string() + ": byte " + std::to_string(offset) +
                                  ": damaged record (size " + std::to_string(size) + ")");
    std::string body(size, '\0');
    std::uint64_t sum = 0;
    if (!in.read(body.data(), size) || !in.read(reinterpret_cast<char*>(&sum), sizeof sum))
      return;  // a record still being written, or cut short by a crash
    if (sum != fnv1a_checksum(body))
      throw std::invalid_argument(file.string() + ": byte " + std::to_string(offset) +
                                  ": damaged record (checksum)");
    EpisodeActions record;
    try {
      record = parse_body(body);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file.string() + ": byte " + std::to_string(offset) + ": " +
                                  e.what());
    }
    if (!each(std::move(record))) return;
    offset += sizeof size + size + sizeof sum;
  }
}

}  // namespace

std::string encode_episode_actions(const EpisodeActions& record) {
  const std::string body = record_body(record);
  const auto size = static_cast<std::uint32_t>(body.size());
  const std::uint64_t sum = fnv1a_checksum(body);
  std::string out(reinterpret_cast<const char*>(&size), sizeof size);
  out += body;
  out.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return out;
}

std::optional<EpisodeActions> find_episode_actions(const std::filesystem::path& file,
                                                   std::int64_t episode) {
  std::optional<EpisodeActions> found;
  scan(file, [&](EpisodeActions r) {
    if (r.episode != episode) return true;
    found = std::move(r);
    return false;
  });
  return found;
}

std::vector<EpisodeActions> read_episode_actions(const std::filesystem::path& file) {
  std::vector<EpisodeActions> out;
  scan(file, [&](EpisodeActions r) {
    out.push_back(std::move(r));
    return true;
  });
  return out;
}

void write_episode_actions_file(const std::filesystem::path& file, const EpisodeActions& record) {
  write_file_atomic(file, std::string(kActionsMagic) + encode_episode_actions(record));
}

}  // namespace fragaria::rl
