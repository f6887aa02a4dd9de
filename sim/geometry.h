// Procedural triangle meshes in their object's own frame (sim::TriangleMesh of
// sim/visual.h): the strawberry, its stalk, a leaf blade, the soil ridge, and the
// primitives used for robot links and collision hulls. Every mesh is closed,
// counter-clockwise seen from outside, with unit outward normals. Lengths in metres.
#pragma once

#include <Eigen/Geometry>

#include "sim/visual.h"

namespace fragaria::sim {

// The strawberry's profile: radius as a fraction of the widest radius at height fraction
// t in [0, 1] from the tip (t = 0) to the top (t = 1). Rounded shoulders near the top, widest
// at t ~ 0.68, tapering to a blunt point at the tip; 0 at both ends.
double strawberry_profile(double t);

// A strawberry body of revolution about local z, centred at half its length: tip at
// z = -length/2, top (calyx) at z = +length/2, widest diameter `diameter_m`.
TriangleMesh make_strawberry(double diameter_m, double length_m, int segments = 24, int rings = 16);

// Cylinder along local z, centred, with flat capped ends.
TriangleMesh make_cylinder(double radius_m, double length_m, int segments = 16);

// A stalk: a thin cylinder from z = 0 (the fruit's top) to z = length_m, along local z.
TriangleMesh make_stalk(double radius_m, double length_m, int segments = 8);

// Box centred at the origin with the given full sizes along x, y, z (flat normals).
TriangleMesh make_box(const Eigen::Vector3d& size_m);

// UV sphere centred at the origin.
TriangleMesh make_sphere(double radius_m, int segments = 16, int rings = 8);

// Capsule along local z, centred: a cylinder of `cylinder_length_m` between two half spheres
// (total length cylinder_length_m + 2 radius_m), like Bullet's btCapsuleShapeZ.
TriangleMesh make_capsule(double radius_m, double cylinder_length_m, int segments = 16,
                          int rings = 8);

// The leaf outline: half width as a fraction of the widest half width at position
// s in [0, 1] along the blade from base (s = 0) to tip (s = 1); ovate, widest near s = 0.4,
// with shallow serrations, 0 at both ends.
double leaf_outline(double s);

// A leaf blade: a thin slab of `thickness_m` along z whose outline in the xy plane is
// leaf_outline, base at x = -length/2, tip at x = +length/2, widest width `width_m` along y.
TriangleMesh make_leaf(double length_m, double width_m, double thickness_m, int segments = 24);

// The ridge: a prism along local y of `length_m`, trapezoid cross-section in xz, bottom
// (z = -height/2) `bottom_width_m` wide, top (z = +height/2) `top_width_m` wide, centred on
// its bounding box (as RidgeSpec::center_m).
TriangleMesh make_ridge(double bottom_width_m, double top_width_m, double height_m,
                        double length_m);

// Volume enclosed by a closed mesh (divergence theorem), and its axis-aligned bounds.
double mesh_volume(const TriangleMesh& mesh);
Eigen::AlignedBox3f mesh_bounds(const TriangleMesh& mesh);

}  // namespace fragaria::sim
