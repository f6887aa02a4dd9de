// Procedural meshes. Bodies of revolution (strawberry, sphere, capsule, cylinder, stalk)
// come from one routine that revolves a profile about z; flat-faced solids (box, ridge,
// leaf) are built face by face with flat normals.
#include "sim/geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace fragaria::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// A point of a revolution profile: radius, height and the outward normal in the (r, z) plane.
struct ProfilePoint {
  double r;
  double z;
  double normal_r;
  double normal_z;
};

void require_positive(double value, const char* what) {
  if (!(value > 0.0)) {
    throw std::invalid_argument(std::string("geometry: ") + what + " must be > 0, got " +
                                std::to_string(value));
  }
}

std::uint32_t add_vertex(TriangleMesh& mesh, const Eigen::Vector3d& position,
                         const Eigen::Vector3d& normal) {
  mesh.vertices.push_back(position.cast<float>());
  mesh.normals.push_back(normal.normalized().cast<float>());
  return static_cast<std::uint32_t>(mesh.vertices.size() - 1);
}

void add_triangle(TriangleMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// Revolves the profile (ordered from the bottom to the top) about z. End points with r = 0
// are poles (one vertex); consecutive points at the same place (a crease, with two normals)
// are not joined by a band.
TriangleMesh revolve(const std::vector<ProfilePoint>& profile, int segments) {
  if (segments < 3) throw std::invalid_argument("geometry: segments must be >= 3");
  TriangleMesh mesh;
  std::vector<std::vector<std::uint32_t>> rings;
  for (const ProfilePoint& p : profile) {
    std::vector<std::uint32_t> ring;
    if (p.r == 0.0) {
      ring.assign(segments, add_vertex(mesh, {0, 0, p.z}, {0, 0, p.normal_z}));
    } else {
      for (int j = 0; j < segments; ++j) {
        const double phi = 2.0 * kPi * j / segments;
        const double c = std::cos(phi), s = std::sin(phi);
        ring.push_back(add_vertex(mesh, {p.r * c, p.r * s, p.z},
                                  {p.normal_r * c, p.normal_r * s, p.normal_z}));
      }
    }
    rings.push_back(std::move(ring));
  }
  for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
    const ProfilePoint& lo = profile[k];
    const ProfilePoint& hi = profile[k + 1];
    if (lo.r == hi.r && lo.z == hi.z) continue;  // a crease
    for (int j = 0; j < segments; ++j) {
      const int jn = (j + 1) % segments;
      const std::uint32_t a = rings[k][j], b = rings[k][jn];
      const std::uint32_t c = rings[k + 1][jn], d = rings[k + 1][j];
      if (lo.r != 0.0) add_triangle(mesh, a, b, c);
      if (hi.r != 0.0) add_triangle(mesh, a, c, d);
    }
  }
  return mesh;
}

// A planar face of a solid: corners counter-clockwise seen from outside, convex.
void add_flat_face(TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& corners) {
  const Eigen::Vector3d normal =
      (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalized();
  std::vector<std::uint32_t> ids;
  for (const auto& c : corners) ids.push_back(add_vertex(mesh, c, normal));
  for (std::size_t i = 1; i + 1 < ids.size(); ++i) add_triangle(mesh, ids[0], ids[i], ids[i + 1]);
}

// A prism along y of the convex cross-section `section` (points in the xz plane,
// counter-clockwise in the (x, z) plane).
TriangleMesh extrude_along_y(const std::vector<Eigen::Vector2d>& section, double length_m) {
  TriangleMesh mesh;
  const double y0 = -0.5 * length_m, y1 = 0.5 * length_m;
  const std::size_t n = section.size();
  // Side of the edge p -> q: p(y1), q(y1), q(y0), p(y0) is counter-clockwise from outside.
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = section[i];
    const Eigen::Vector2d& q = section[(i + 1) % n];
    add_flat_face(mesh,
                  {{p.x(), y1, p.y()}, {q.x(), y1, q.y()}, {q.x(), y0, q.y()}, {p.x(), y0, p.y()}});
  }
  std::vector<Eigen::Vector3d> front, back;  // y = y0 (normal -y) and y = y1 (normal +y)
  for (std::size_t i = 0; i < n; ++i) front.push_back({section[i].x(), y0, section[i].y()});
  for (std::size_t i = n; i-- > 0;) back.push_back({section[i].x(), y1, section[i].y()});
  add_flat_face(mesh, front);
  add_flat_face(mesh, back);
  return mesh;
}

// Exponents of the strawberry profile t^a (1 - t)^b: a near 1 gives the conical, slightly
// blunt tip, b = 0.42 the rounded shoulders; widest at a / (a + b) = 0.68.
constexpr double kBerryTipExponent = 0.9;
constexpr double kBerryShoulderExponent = 0.42;

double berry_raw(double t) {
  return std::pow(t, kBerryTipExponent) * std::pow(1.0 - t, kBerryShoulderExponent);
}
double berry_norm() {
  const double t_max = kBerryTipExponent / (kBerryTipExponent + kBerryShoulderExponent);
  return berry_raw(t_max);
}

}  // namespace

double strawberry_profile(double t) {
  if (t <= 0.0 || t >= 1.0) return 0.0;
  return berry_raw(t) / berry_norm();
}

TriangleMesh make_strawberry(double diameter_m, double length_m, int segments, int rings) {
  require_positive(diameter_m, "strawberry diameter");
  require_positive(length_m, "strawberry length");
  if (rings < 3) throw std::invalid_argument("geometry: rings must be >= 3");
  const double radius = 0.5 * diameter_m;
  std::vector<ProfilePoint> profile;
  profile.push_back({0.0, -0.5 * length_m, 0.0, -1.0});
  for (int k = 1; k < rings; ++k) {
    // Cosine spacing: denser samples near the tip and the top, where the profile bends most.
    const double t = 0.5 * (1.0 - std::cos(kPi * k / rings));
    const double r = radius * strawberry_profile(t);
    const double df_dt =
        strawberry_profile(t) * (kBerryTipExponent / t - kBerryShoulderExponent / (1.0 - t));
    const double dr_dz = radius * df_dt / length_m;
    const double norm = std::hypot(1.0, dr_dz);
    profile.push_back({r, -0.5 * length_m + t * length_m, 1.0 / norm, -dr_dz / norm});
  }
  profile.push_back({0.0, 0.5 * length_m, 0.0, 1.0});
  return revolve(profile, segments);
}

TriangleMesh make_cylinder(double radius_m, double length_m, int segments) {
  require_positive(radius_m, "cylinder radius");
  require_positive(length_m, "cylinder length");
  const double h = 0.5 * length_m;
  return revolve({{0, -h, 0, -1},
                  {radius_m, -h, 0, -1},
                  {radius_m, -h, 1, 0},
                  {radius_m, h, 1, 0},
                  {radius_m, h, 0, 1},
                  {0, h, 0, 1}},
                 segments);
}

TriangleMesh make_stalk(double radius_m, double length_m, int segments) {
  TriangleMesh mesh = make_cylinder(radius_m, length_m, segments);
  for (auto& v : mesh.vertices) v.z() += static_cast<float>(0.5 * length_m);
  return mesh;
}

TriangleMesh make_box(const Eigen::Vector3d& size_m) {
  require_positive(size_m.x(), "box size x");
  require_positive(size_m.y(), "box size y");
  require_positive(size_m.z(), "box size z");
  const double hx = 0.5 * size_m.x(), hz = 0.5 * size_m.z();
  return extrude_along_y({{-hx, -hz}, {hx, -hz}, {hx, hz}, {-hx, hz}}, size_m.y());
}

TriangleMesh make_sphere(double radius_m, int segments, int rings) {
  require_positive(radius_m, "sphere radius");
  if (rings < 2) throw std::invalid_argument("geometry: rings must be >= 2");
  std::vector<ProfilePoint> profile;
  for (int k = 0; k <= rings; ++k) {
    const double polar = kPi * (1.0 - static_cast<double>(k) / rings);  // pi (bottom) .. 0
    const double r = k == 0 || k == rings ? 0.0 : radius_m * std::sin(polar);
    profile.push_back({r, radius_m * std::cos(polar), std::sin(polar), std::cos(polar)});
  }
  return revolve(profile, segments);
}

TriangleMesh make_capsule(double radius_m, double cylinder_length_m, int segments, int rings) {
  require_positive(radius_m, "capsule radius");
  if (!(cylinder_length_m >= 0.0)) throw std::invalid_argument("geometry: capsule length < 0");
  if (rings < 2) throw std::invalid_argument("geometry: rings must be >= 2");
  const double h = 0.5 * cylinder_length_m;
  std::vector<ProfilePoint> profile;
  // Bottom half sphere (polar angle pi .. pi/2), then the top one (pi/2 .. 0); the cylinder
  // is the band between the two equators.
  for (int half = 0; half < 2; ++half) {
    const double centre_z = half == 0 ? -h : h;
    for (int k = 0; k <= rings; ++k) {
      const double polar = kPi * (1.0 - 0.5 * half - 0.5 * static_cast<double>(k) / rings);
      const bool pole = (half == 0 && k == 0) || (half == 1 && k == rings);
      if (half == 1 && k == 0 && cylinder_length_m == 0.0) continue;  // same equator twice
      const double r = pole ? 0.0 : radius_m * std::sin(polar);
      profile.push_back(
          {r, centre_z + radius_m * std::cos(polar), std::sin(polar), std::cos(polar)});
    }
  }
  return revolve(profile, segments);
}

double leaf_outline(double s) {
  if (s <= 0.0 || s >= 1.0) return 0.0;
  // Ovate blade (s^0.6 (1 - s): widest at s = 0.375) with 9 shallow teeth.
  auto smooth = [](double x) { return std::pow(x, 0.6) * (1.0 - x); };
  static const double norm = smooth(0.375);
  const double teeth = 1.0 - 0.06 * std::abs(std::sin(9.0 * kPi * s));
  return smooth(s) / norm * teeth;
}

TriangleMesh make_leaf(double length_m, double width_m, double thickness_m, int segments) {
  require_positive(length_m, "leaf length");
  require_positive(width_m, "leaf width");
  require_positive(thickness_m, "leaf thickness");
  if (segments < 3) throw std::invalid_argument("geometry: segments must be >= 3");
  // Outline, counter-clockwise seen from +z: base, along the -y edge to the tip, back along +y.
  std::vector<Eigen::Vector2d> outline;
  outline.push_back({-0.5 * length_m, 0.0});
  for (int i = 1; i < segments; ++i) {
    const double s = static_cast<double>(i) / segments;
    outline.push_back({-0.5 * length_m + s * length_m, -0.5 * width_m * leaf_outline(s)});
  }
  outline.push_back({0.5 * length_m, 0.0});
  for (int i = segments - 1; i >= 1; --i) {
    const double s = static_cast<double>(i) / segments;
    outline.push_back({-0.5 * length_m + s * length_m, 0.5 * width_m * leaf_outline(s)});
  }
  const int n = static_cast<int>(outline.size());  // 2 * segments
  const double zt = 0.5 * thickness_m;
  TriangleMesh mesh;
  // Top and bottom faces: the outline is monotone in x, so strips between the two edges
  // triangulate it without fans across the teeth. Index of the -y edge point i: i; of the
  // +y edge point i: n - i (0 and segments are the base and the tip).
  for (int face = 0; face < 2; ++face) {
    const double z = face == 0 ? zt : -zt;
    const Eigen::Vector3d normal(0, 0, face == 0 ? 1.0 : -1.0);
    std::vector<std::uint32_t> ids;
    for (const auto& p : outline) ids.push_back(add_vertex(mesh, {p.x(), p.y(), z}, normal));
    auto lower = [&](int i) { return ids[i]; };
    auto upper = [&](int i) { return ids[i == 0 ? 0 : n - i]; };
    auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      if (face == 0)
        add_triangle(mesh, a, b, c);
      else
        add_triangle(mesh, a, c, b);
    };
    tri(lower(0), lower(1), upper(1));
    for (int i = 1; i + 1 < segments; ++i) {
      tri(lower(i), lower(i + 1), upper(i + 1));
      tri(lower(i), upper(i + 1), upper(i));
    }
    tri(lower(segments - 1), ids[segments], upper(segments - 1));
  }
  // Rim: one flat quad per outline edge.
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = outline[i];
    const Eigen::Vector2d& q = outline[(i + 1) % n];
    add_flat_face(
        mesh, {{p.x(), p.y(), -zt}, {q.x(), q.y(), -zt}, {q.x(), q.y(), zt}, {p.x(), p.y(), zt}});
  }
  return mesh;
}

TriangleMesh make_ridge(double bottom_width_m, double top_width_m, double height_m,
                        double length_m) {
  require_positive(bottom_width_m, "ridge bottom width");
  require_positive(top_width_m, "ridge top width");
  require_positive(height_m, "ridge height");
  require_positive(length_m, "ridge length");
  const double b = 0.5 * bottom_width_m, t = 0.5 * top_width_m, h = 0.5 * height_m;
  return extrude_along_y({{-b, -h}, {b, -h}, {t, h}, {-t, h}}, length_m);
}

double mesh_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const Eigen::Vector3d a = mesh.vertices[mesh.indices[i]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[mesh.indices[i + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[mesh.indices[i + 2]].cast<double>();
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

Eigen::AlignedBox3f mesh_bounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3f box;
  for (const auto& v : mesh.vertices) box.extend(v);
  return box;
}

}  // namespace fragaria::sim
