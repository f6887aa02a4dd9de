// Unit triangle meshes for drawing (figures, the demo scene, tests): scale and
// place them with a VisualInstance. Counter-clockwise triangles seen from
// outside, unit normals.
#pragma once

#include <memory>

#include "sim/visual.h"

namespace fragaria::render {

using MeshPtr = std::shared_ptr<const sim::TriangleMesh>;

// Sphere of radius 1 centred at the origin.
MeshPtr make_sphere(int rings = 16, int segments = 24);
// Cube from -0.5 to 0.5 on each axis (scale = full extents), flat-shaded faces.
MeshPtr make_box();
// Cylinder of radius 1 along z from -0.5 to 0.5, with caps.
MeshPtr make_cylinder(int segments = 24);
// Capsule along z: radius `radius`, straight part from -half_length to +half_length.
MeshPtr make_capsule(float radius, float half_length, int rings = 8, int segments = 20);

}  // namespace fragaria::render
