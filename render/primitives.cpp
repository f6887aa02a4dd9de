#include "render/primitives.h"

#include <cmath>
#include <numbers>

namespace fragaria::render {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A latitude-longitude grid whose vertex (ring, segment) is given by `place`.
template <class Place>
std::shared_ptr<sim::TriangleMesh> lat_long_grid(int rings, int segments, Place place) {
  auto mesh = std::make_shared<sim::TriangleMesh>();
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      Eigen::Vector3f position, normal;
      place(r, s, position, normal);
      mesh->vertices.push_back(position);
      mesh->normals.push_back(normal.normalized());
    }
  const auto index = [&](int r, int s) {
    return static_cast<std::uint32_t>(r * (segments + 1) + s);
  };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      // Ring 0 is the south pole (z = -1): counter-clockwise seen from outside.
      mesh->indices.insert(mesh->indices.end(),
                           {index(r, s), index(r, s + 1), index(r + 1, s + 1)});
      mesh->indices.insert(mesh->indices.end(),
                           {index(r, s), index(r + 1, s + 1), index(r + 1, s)});
    }
  return mesh;
}

}  // namespace

MeshPtr make_sphere(int rings, int segments) {
  return lat_long_grid(rings, segments, [&](int r, int s, Eigen::Vector3f& p, Eigen::Vector3f& n) {
    const float polar = kPi * (static_cast<float>(r) / rings - 0.5f);  // -pi/2..pi/2
    const float azimuth = 2.0f * kPi * static_cast<float>(s) / segments;
    p = {std::cos(polar) * std::cos(azimuth), std::cos(polar) * std::sin(azimuth), std::sin(polar)};
    n = p;
  });
}

MeshPtr make_capsule(float radius, float half_length, int rings, int segments) {
  // Two hemispheres of `rings` rings each, joined by the straight part.
  const int total_rings = 2 * rings + 1;
  return lat_long_grid(
      total_rings, segments, [&](int r, int s, Eigen::Vector3f& p, Eigen::Vector3f& n) {
        const bool upper = r > rings;
        const int hemisphere_ring = upper ? r - 1 : r;  // rings..2*rings map to equator..pole
        const float polar = kPi * (static_cast<float>(hemisphere_ring) / (2 * rings) - 0.5f);
        const float azimuth = 2.0f * kPi * static_cast<float>(s) / segments;
        n = {std::cos(polar) * std::cos(azimuth), std::cos(polar) * std::sin(azimuth),
             std::sin(polar)};
        p = radius * n;
        p.z() += upper ? half_length : -half_length;
      });
}

MeshPtr make_box() {
  auto mesh = std::make_shared<sim::TriangleMesh>();
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2) {
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      normal[axis] = static_cast<float>(side);
      const Eigen::Vector3f u = Eigen::Vector3f::Unit((axis + 1) % 3);
      const Eigen::Vector3f v = normal.cross(u);  // u x v = normal: counter-clockwise
      const auto base = static_cast<std::uint32_t>(mesh->vertices.size());
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        mesh->vertices.push_back(0.5f * (normal + a * u + b * v));
        mesh->normals.push_back(normal);
      }
      mesh->indices.insert(mesh->indices.end(),
                           {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return mesh;
}

MeshPtr make_cylinder(int segments) {
  auto mesh = std::make_shared<sim::TriangleMesh>();
  for (int s = 0; s <= segments; ++s) {
    const float azimuth = 2.0f * kPi * static_cast<float>(s) / segments;
    const Eigen::Vector3f radial(std::cos(azimuth), std::sin(azimuth), 0.0f);
    mesh->vertices.push_back(radial + Eigen::Vector3f(0, 0, -0.5f));
    mesh->normals.push_back(radial);
    mesh->vertices.push_back(radial + Eigen::Vector3f(0, 0, 0.5f));
    mesh->normals.push_back(radial);
  }
  for (int s = 0; s < segments; ++s) {
    const auto i = static_cast<std::uint32_t>(2 * s);
    mesh->indices.insert(mesh->indices.end(), {i, i + 2, i + 3, i, i + 3, i + 1});
  }
  for (int side = -1; side <= 1; side += 2) {
    const Eigen::Vector3f normal(0, 0, static_cast<float>(side));
    const auto centre = static_cast<std::uint32_t>(mesh->vertices.size());
    mesh->vertices.push_back(0.5f * normal);
    mesh->normals.push_back(normal);
    for (int s = 0; s <= segments; ++s) {
      const float azimuth = 2.0f * kPi * static_cast<float>(s) / segments;
      mesh->vertices.push_back({std::cos(azimuth), std::sin(azimuth), 0.5f * side});
      mesh->normals.push_back(normal);
    }
    for (int s = 0; s < segments; ++s) {
      const auto a = centre + 1 + s, b = centre + 2 + s;
      if (side > 0)
        mesh->indices.insert(mesh->indices.end(), {centre, a, b});
      else
        mesh->indices.insert(mesh->indices.end(), {centre, b, a});
    }
  }
  return mesh;
}

}  // namespace fragaria::render
