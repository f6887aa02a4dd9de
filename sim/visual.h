// What the renderer needs to draw a picking world: triangle meshes in their
// local frames, each placed in the world with a pose, a scale and a material.
// Plain values (Eigen only); no Bullet. Lengths in metres.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

namespace fragaria::sim {

// What a surface is made of; the renderer picks colours from this.
enum class Material : std::uint8_t {
  RipeFruit,    // red
  UnripeFruit,  // green
  Stalk,
  Leaf,
  Soil,         // the ridge, brown
  Floor,
  ArmLink,      // light grey
  Hand,
  Finger,       // dark
  Other,
  Marker,       // magenta: drawn over a scene to point something out (items with problems)
};

// An indexed triangle mesh with per-vertex normals, in the object's own frame.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;  // same count as vertices, unit length
  std::vector<std::uint32_t> indices;    // three per triangle, counter-clockwise
  // Per-vertex colours (sRGB, 0..1) from a mesh file's materials or vertex colours; empty,
  // or a negative red, where the body's material colour applies.
  std::vector<Eigen::Vector3f> colours;
};

// One drawn object: mesh (shared between instances), world pose, per-axis scale.
struct VisualInstance {
  std::shared_ptr<const TriangleMesh> mesh;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();  // local -> world
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();         // applied before pose
  Material material = Material::Other;
  int object_id = -1;  // the world's id of the body it belongs to (-1: none)
};

}  // namespace fragaria::sim
