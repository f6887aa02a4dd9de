// Numbers and vectors as scene files and their problems write them.
#include "sim/scene_text.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace fragaria::sim {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string format_short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string format_vec(const Eigen::Vector3d& v) {
  return "[" + format_double(v.x()) + ", " + format_double(v.y()) + ", " + format_double(v.z()) +
         "]";
}

std::string format_quat(const Eigen::Quaterniond& q) {
  return "[" + format_double(q.w()) + ", " + format_double(q.x()) + ", " + format_double(q.y()) +
         ", " + format_double(q.z()) + "]";
}

}  // namespace fragaria::sim
