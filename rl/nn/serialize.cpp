// The binary format of serialize.h.
#include "rl/nn/serialize.h"

#include <cstring>
#include <istream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace fragaria::rl::nn {

namespace {

constexpr char kMagic[6] = {'F', 'R', 'A', 'G', 'R', 'L'};

template <class T>
void put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

void put_string(std::ostream& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

template <class T>
T get(std::istream& in, const std::string& what) {
  T value{};
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw std::invalid_argument("binary stream ends inside record '" + what + "'");
  return value;
}

std::string get_string(std::istream& in, const std::string& what) {
  const auto size = get<std::uint64_t>(in, what);
  if (size > (1u << 30)) throw std::invalid_argument("damaged record '" + what + "'");
  std::string s(size, '\0');
  in.read(s.data(), static_cast<std::streamsize>(size));
  if (!in) throw std::invalid_argument("binary stream ends inside record '" + what + "'");
  return s;
}

std::string shape(std::int64_t rows, std::int64_t cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

}  // namespace

BinaryWriter::BinaryWriter(std::ostream& out, const std::string& kind) : out_(out) {
  out_.write(kMagic, sizeof kMagic);
  put<std::uint32_t>(out_, kFormatVersion);
  put_string(out_, kind);
}

void BinaryWriter::tag(const std::string& name, char type) {
  put_string(out_, name);
  put<char>(out_, type);
}

void BinaryWriter::matrix(const std::string& name, const Matrix& m) {
  floats(name, nullptr, m.rows(), m.cols());  // header only, data below (column-major)
  out_.write(reinterpret_cast<const char*>(m.data()),
             static_cast<std::streamsize>(m.size() * sizeof(float)));
}

void BinaryWriter::floats(const std::string& name, const float* data, std::int64_t rows,
                          std::int64_t cols) {
  tag(name, 'M');
  put<std::int64_t>(out_, rows);
  put<std::int64_t>(out_, cols);
  if (data != nullptr)
    out_.write(reinterpret_cast<const char*>(data),
               static_cast<std::streamsize>(rows * cols * sizeof(float)));
}

void BinaryWriter::params(const std::string& prefix, const std::vector<ParamView>& params) {
  i64(prefix + "count", static_cast<std::int64_t>(params.size()));
  for (const auto& p : params) matrix(prefix + p.name, *p.value);
}

void BinaryWriter::i64(const std::string& name, std::int64_t value) {
  tag(name, 'I');
  put(out_, value);
}

void BinaryWriter::f64(const std::string& name, double value) {
  tag(name, 'D');
  put(out_, value);
}

void BinaryWriter::string(const std::string& name, const std::string& value) {
  tag(name, 'S');
  put_string(out_, value);
}

void BinaryWriter::rng(const std::string& name, const std::mt19937_64& rng) {
  std::ostringstream text;
  text << rng;
  string(name, text.str());
}

BinaryReader::BinaryReader(std::istream& in, const std::string& kind) : in_(in) {
  char magic[sizeof kMagic] = {};
  in_.read(magic, sizeof magic);
  if (!in_ || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw std::invalid_argument("not a fragaria learner file (bad magic), expected '" + kind + "'");
  const auto version = get<std::uint32_t>(in_, "version");
  if (version != kFormatVersion)
    throw std::invalid_argument("learner file format version " + std::to_string(version) +
                                ", expected " + std::to_string(kFormatVersion));
  const std::string stored = get_string(in_, "kind");
  if (stored != kind)
    throw std::invalid_argument("learner file holds '" + stored + "', expected '" + kind + "'");
}

void BinaryReader::expect(const std::string& name, char type) {
  const std::string stored = get_string(in_, name);
  if (stored != name)
    throw std::invalid_argument("learner file: found record '" + stored + "', expected '" + name +
                                "'");
  const char t = get<char>(in_, name);
  if (t != type)
    throw std::invalid_argument("learner file: record '" + name + "' has the wrong type");
}

void BinaryReader::floats(const std::string& name, float* data, std::int64_t rows,
                          std::int64_t cols) {
  expect(name, 'M');
  const auto r = get<std::int64_t>(in_, name), c = get<std::int64_t>(in_, name);
  if (r != rows || c != cols)
    throw std::invalid_argument("learner file: record '" + name + "' has shape " + shape(r, c) +
                                ", expected " + shape(rows, cols));
  in_.read(reinterpret_cast<char*>(data),
           static_cast<std::streamsize>(rows * cols * sizeof(float)));
  if (!in_) throw std::invalid_argument("binary stream ends inside record '" + name + "'");
}

void BinaryReader::matrix(const std::string& name, Matrix& m) {
  floats(name, m.data(), m.rows(), m.cols());
}

void BinaryReader::params(const std::string& prefix, const std::vector<ParamView>& params) {
  const std::int64_t count = i64(prefix + "count");
  if (count != static_cast<std::int64_t>(params.size()))
    throw std::invalid_argument("learner file: " + std::to_string(count) + " tensors in '" +
                                prefix + "', expected " + std::to_string(params.size()));
  for (const auto& p : params) matrix(prefix + p.name, *p.value);
}

std::int64_t BinaryReader::i64(const std::string& name) {
  expect(name, 'I');
  return get<std::int64_t>(in_, name);
}

double BinaryReader::f64(const std::string& name) {
  expect(name, 'D');
  return get<double>(in_, name);
}

std::string BinaryReader::string(const std::string& name) {
  expect(name, 'S');
  return get_string(in_, name);
}

void BinaryReader::rng(const std::string& name, std::mt19937_64& rng) {
  std::istringstream text(string(name));
  text >> rng;
  if (!text) throw std::invalid_argument("learner file: record '" + name + "' is not a generator");
}

void read_record_checked(std::istream& in, const std::string& kind,
                         const std::function<void(BinaryReader&)>& check,
                         const std::function<void(BinaryReader&)>& apply) {
  const std::string data{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  {
    std::istringstream first(data);
    BinaryReader reader(first, kind);
    check(reader);
  }
  std::istringstream second(data);
  BinaryReader reader(second, kind);
  apply(reader);
}

}  // namespace fragaria::rl::nn
