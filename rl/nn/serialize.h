// A small versioned binary format for parameters, optimiser state, generators and counters.
//
// A stream starts with the magic "FRAGRL" and a format version; then come named records:
// matrices (name, rows, cols, little-endian float32 data), scalars, strings. Reading names the
// record it expects, so a file from a different network (another K, another hidden size, a
// different variant) is refused with a message naming the record and both shapes.
#pragma once

#include "rl/nn/layers.h"

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <random>
#include <string>
#include <vector>

namespace fragaria::rl::nn {

inline constexpr std::uint32_t kFormatVersion = 1;

class BinaryWriter {
 public:
  /// Writes the magic, the format version and a `kind` label ("agent tqc", "replay").
  BinaryWriter(std::ostream& out, const std::string& kind);
  void matrix(const std::string& name, const Matrix& m);
  void params(const std::string& prefix, const std::vector<ParamView>& params);
  void i64(const std::string& name, std::int64_t value);
  void f64(const std::string& name, double value);
  void string(const std::string& name, const std::string& value);
  void rng(const std::string& name, const std::mt19937_64& rng);
  /// Raw float32 rows (for the replay buffer's large columns), with a name and shape.
  void floats(const std::string& name, const float* data, std::int64_t rows, std::int64_t cols);

 private:
  void tag(const std::string& name, char type);
  std::ostream& out_;
};

/// Every read throws std::invalid_argument (naming the record) on a wrong magic, version,
/// kind, name, type or shape, or a truncated stream.
class BinaryReader {
 public:
  BinaryReader(std::istream& in, const std::string& kind);
  /// Reads into m, which must already have the stored shape.
  void matrix(const std::string& name, Matrix& m);
  void params(const std::string& prefix, const std::vector<ParamView>& params);
  std::int64_t i64(const std::string& name);
  double f64(const std::string& name);
  std::string string(const std::string& name);
  void rng(const std::string& name, std::mt19937_64& rng);
  /// Reads into data, whose shape rows x cols must match the stored one.
  void floats(const std::string& name, float* data, std::int64_t rows, std::int64_t cols);

 private:
  void expect(const std::string& name, char type);
  std::istream& in_;
};

// Reads one whole record of `kind` twice: first with `check` (into a scratch
// object), so that a damaged or mismatched stream throws before anything
// changes, then with `apply`.
void read_record_checked(std::istream& in, const std::string& kind,
                         const std::function<void(BinaryReader&)>& check,
                         const std::function<void(BinaryReader&)>& apply);

}  // namespace fragaria::rl::nn
