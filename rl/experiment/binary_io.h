// Little helpers to write and read plain values to binary streams, and a
// container of named blobs (the checkpoint file format).
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>
#include "sim/input/input_error.h"

namespace fragaria::rl {

template <class T>
void write_pod(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
T read_pod(std::istream& in) {
  static_assert(std::is_trivially_copyable_v<T>);
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) {
    throw InputError("truncated data");
  }
  return v;
}

// FNV-1a, 64 bit: enough to tell a torn or damaged record or file from a good one.
std::uint64_t fnv1a_checksum(std::string_view data);

void write_string(std::ostream& out, const std::string& s);
std::string read_string(std::istream& in);

template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  write_pod<std::uint64_t>(out, v.size());
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
}

template <class T>
std::vector<T> read_vector(std::istream& in) {
  const auto n = read_pod<std::uint64_t>(in);
  if (n > (std::uint64_t{1} << 34) / sizeof(T)) throw InputError("implausible size");
  std::vector<T> v(n);
  if (n && !in.read(reinterpret_cast<char*>(v.data()), sizeof(T) * n)) {
    throw InputError("truncated data");
  }
  return v;
}

// A file of named blobs: "FRAGBLOB", version, then (name, size, bytes)... and
// a trailing checksum, so that a damaged file is recognised as such.
class BlobFile {
 public:
  std::map<std::string, std::string> blobs;

  void save_atomic(const std::filesystem::path& path) const;
  // Throws std::invalid_argument naming the file when it is missing or damaged.
  static BlobFile load(const std::filesystem::path& path);
  // The named blob; throws std::invalid_argument naming `what` if absent.
  const std::string& at(const std::string& name, const std::filesystem::path& what) const;
};

}  // namespace fragaria::rl
