// Numbers and vectors as scene files and their problems write them.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace fragaria::sim {

// Shortest text that reads back to the same double, always with a '.' or an exponent so
// that TOML reads it as a float.
std::string format_double(double v);
// For messages: 4 significant digits.
std::string format_short(double v);
// [x, y, z] and [w, x, y, z], each number as format_double.
std::string format_vec(const Eigen::Vector3d& v);
std::string format_quat(const Eigen::Quaterniond& q);

}  // namespace fragaria::sim
