#include "rl/experiment/binary_io.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include "rl/experiment/run_files.h"
#include "sim/input/input_error.h"

namespace fragaria::rl {
namespace {
constexpr char kMagic[8] = {'F', 'R', 'A', 'G', 'B', 'L', 'O', 'B'};
constexpr std::uint32_t kVersion = 1;

std::uint64_t checksum(const std::string& data) { return fnv1a_checksum(data); }
}  // namespace

std::uint64_t fnv1a_checksum(std::string_view data) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void write_string(std::ostream& out, const std::string& s) {
  write_pod<std::uint64_t>(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

std::string read_string(std::istream& in) {
  const auto n = read_pod<std::uint64_t>(in);
  if (n > (std::uint64_t{1} << 36)) throw InputError("implausible size");
  std::string s(n, '\0');
  if (n && !in.read(s.data(), static_cast<std::streamsize>(n))) {
    throw InputError("truncated data");
  }
  return s;
}

void BlobFile::save_atomic(const std::filesystem::path& path) const {
  std::ostringstream body;
  body.write(kMagic, sizeof kMagic);
  write_pod(body, kVersion);
  write_pod<std::uint64_t>(body, blobs.size());
  for (const auto& [name, data] : blobs) {
    write_string(body, name);
    write_string(body, data);
  }
  std::string text = std::move(body).str();
  const std::uint64_t sum = checksum(text);
  text.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  write_file_atomic(path, text);
}

BlobFile BlobFile::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() < sizeof kMagic + sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t) ||
      text.compare(0, sizeof kMagic, kMagic, sizeof kMagic) != 0) {
    throw InputError(path.string() + ": not a fragaria checkpoint file");
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, text.data() + text.size() - sizeof stored, sizeof stored);
  text.resize(text.size() - sizeof stored);
  if (checksum(text) != stored) {
    throw InputError(path.string() + ": damaged (checksum mismatch)");
  }
  std::istringstream body(text);
  body.ignore(sizeof kMagic);
  try {
    const auto version = read_pod<std::uint32_t>(body);
    if (version != kVersion) {
      throw InputError("version " + std::to_string(version) + ", expected " +
                                  std::to_string(kVersion));
    }
    BlobFile file;
    const auto count = read_pod<std::uint64_t>(body);
    for (std::uint64_t i = 0; i < count; ++i) {
      std::string name = read_string(body);
      file.blobs[name] = read_string(body);
    }
    return file;
  } catch (const std::invalid_argument& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

const std::string& BlobFile::at(const std::string& name, const std::filesystem::path& what) const {
  const auto it = blobs.find(name);
  if (it == blobs.end()) {
    throw InputError(what.string() + ": has no '" + name + "' section");
  }
  return it->second;
}

}  // namespace fragaria::rl
