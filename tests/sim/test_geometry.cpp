// Procedural meshes: volumes and extents against closed forms computed by hand, and
// orientation (unit normals that agree with the triangles' winding, pointing outward).
#include "sim/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fragaria::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Every stored normal is unit; every triangle's winding normal points the same way as the
// normals of its three vertices; and, for convex shapes around `centre`, outward.
void expect_oriented(const TriangleMesh& mesh, bool convex,
                     const Eigen::Vector3f& centre = Eigen::Vector3f::Zero()) {
  ASSERT_EQ(mesh.vertices.size(), mesh.normals.size());
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  for (const auto& n : mesh.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-5f);
  int degenerate = 0;
  for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
    const auto& a = mesh.vertices[mesh.indices[i]];
    const auto& b = mesh.vertices[mesh.indices[i + 1]];
    const auto& c = mesh.vertices[mesh.indices[i + 2]];
    const Eigen::Vector3f winding = (b - a).cross(c - a);
    if (winding.norm() < 1e-12f) {
      ++degenerate;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      ASSERT_GT(winding.normalized().dot(mesh.normals[mesh.indices[i + k]]), 0.0f)
          << "triangle " << i / 3;
    }
    if (convex) {
      const Eigen::Vector3f centroid = (a + b + c) / 3.0f;
      ASSERT_GT(winding.dot(centroid - centre), 0.0f) << "triangle " << i / 3;
    }
  }
  EXPECT_EQ(degenerate, 0);
}

void expect_bounds(const TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                   double tol) {
  const Eigen::AlignedBox3f box = mesh_bounds(mesh);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(box.min()[k], lo[k], tol) << "axis " << k;
    EXPECT_NEAR(box.max()[k], hi[k], tol) << "axis " << k;
  }
}

// Area of a regular n-gon inscribed in a circle of radius r: (n/2) r^2 sin(2 pi / n).
double polygon_area(double r, int n) {
  return 0.5 * n * r * r * std::sin(2.0 * kPi / n);
}

TEST(Geometry, BoxVolumeBoundsAndNormals) {
  const TriangleMesh box = make_box({0.1, 0.2, 0.3});
  EXPECT_EQ(box.indices.size(), 36u);
  EXPECT_NEAR(mesh_volume(box), 0.1 * 0.2 * 0.3, 1e-9);
  expect_bounds(box, {-0.05, -0.1, -0.15}, {0.05, 0.1, 0.15}, 1e-7);
  expect_oriented(box, true);
}

TEST(Geometry, CylinderIsAnExtrudedPolygon) {
  const int n = 12;
  const TriangleMesh cyl = make_cylinder(0.05, 0.2, n);
  // 12 x 2 side triangles + 12 per cap.
  EXPECT_EQ(cyl.indices.size(), 3u * (2 * n + 2 * n));
  EXPECT_NEAR(mesh_volume(cyl), polygon_area(0.05, n) * 0.2, 1e-8);
  expect_bounds(cyl, {-0.05, -0.05, -0.1}, {0.05, 0.05, 0.1}, 1e-6);  // a vertex every 30 deg
  expect_oriented(cyl, true);
}

TEST(Geometry, StalkStartsAtTheFruitTop) {
  const TriangleMesh stalk = make_stalk(0.002, 0.06, 8);
  expect_bounds(stalk, {-0.002, -0.002, 0.0}, {0.002, 0.002, 0.06}, 1e-6);
  EXPECT_NEAR(mesh_volume(stalk), polygon_area(0.002, 8) * 0.06, 1e-12);
}

TEST(Geometry, SphereApproachesFourThirdsPiRCubed) {
  const TriangleMesh coarse = make_sphere(0.1, 16, 8);
  const TriangleMesh fine = make_sphere(0.1, 96, 48);
  const double exact = 4.0 / 3.0 * kPi * 1e-3;
  EXPECT_LT(mesh_volume(coarse), exact);  // inscribed
  // Exactly: a stack of 8 frusta of regular 16-gon pyramids between the rings at polar
  // angles pi k / 8, each (h / 3)(A1 + A2 + sqrt(A1 A2)).
  double frusta = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double a1 = polygon_area(0.1 * std::sin(kPi * k / 8), 16);
    const double a2 = polygon_area(0.1 * std::sin(kPi * (k + 1) / 8), 16);
    const double h = 0.1 * (std::cos(kPi * k / 8) - std::cos(kPi * (k + 1) / 8));
    frusta += h / 3.0 * (a1 + a2 + std::sqrt(a1 * a2));
  }
  EXPECT_NEAR(mesh_volume(coarse), frusta, 1e-9);
  EXPECT_NEAR(mesh_volume(fine), exact, 0.003 * exact);
  expect_bounds(coarse, {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, 1e-6);
  expect_oriented(coarse, true);
}

TEST(Geometry, CapsuleIsCylinderPlusSphere) {
  const double r = 0.06, l = 0.2;
  const TriangleMesh capsule = make_capsule(r, l, 96, 32);
  const double exact = kPi * r * r * l + 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(mesh_volume(capsule), exact, 0.003 * exact);
  expect_bounds(capsule, {-r, -r, -(0.5 * l + r)}, {r, r, 0.5 * l + r}, 1e-6);
  expect_oriented(make_capsule(r, l), true);
  // A capsule without its cylinder is a sphere.
  EXPECT_NEAR(mesh_volume(make_capsule(r, 0.0, 96, 32)), 4.0 / 3.0 * kPi * r * r * r,
              0.003 * 4.0 / 3.0 * kPi * r * r * r);
}

TEST(Geometry, RidgeIsATrapezoidPrism) {
  const TriangleMesh ridge = make_ridge(0.30, 0.16, 0.28, 1.4);
  // ((0.30 + 0.16) / 2) x 0.28 x 1.4
  EXPECT_NEAR(mesh_volume(ridge), 0.23 * 0.28 * 1.4, 1e-8);
  expect_bounds(ridge, {-0.15, -0.7, -0.14}, {0.15, 0.7, 0.14}, 1e-6);
  expect_oriented(ridge, true);
  // The top face is 0.16 wide: its vertices sit at x = +-0.08.
  for (const auto& v : ridge.vertices) {
    if (v.z() > 0.1f) {
      EXPECT_NEAR(std::abs(v.x()), 0.08f, 1e-6f);
    }
  }
}

TEST(Geometry, StrawberryProfileIsRoundAtTheTopAndTapersToTheTip) {
  EXPECT_EQ(strawberry_profile(0.0), 0.0);
  EXPECT_EQ(strawberry_profile(1.0), 0.0);
  double widest_t = 0.0, widest = 0.0;
  for (int i = 1; i < 1000; ++i) {
    const double t = i / 1000.0;
    if (strawberry_profile(t) > widest) {
      widest = strawberry_profile(t);
      widest_t = t;
    }
  }
  EXPECT_NEAR(widest, 1.0, 1e-4);
  EXPECT_GT(widest_t, 0.6);  // widest in the upper part, near the shoulders
  EXPECT_LT(widest_t, 0.75);
  // Rounded shoulders: still wide close to the top; tapering: narrow close to the tip.
  EXPECT_GT(strawberry_profile(0.95), 0.5);
  EXPECT_LT(strawberry_profile(0.05), 0.2);
  EXPECT_GT(strawberry_profile(0.95), 3.0 * strawberry_profile(0.05));
}

TEST(Geometry, StrawberryVolumeMatchesTheIntegralOfItsProfile) {
  const double d = 0.03, l = 0.04;
  // V = integral of pi r(z)^2 dz, by the midpoint rule on the profile.
  double integral = 0.0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {
    const double t = (i + 0.5) / steps;
    const double r = 0.5 * d * strawberry_profile(t);
    integral += kPi * r * r * (l / steps);
  }
  // A 3 x 4 cm strawberry holds about 15 cm^3 (a cylinder of the same size would be 28).
  EXPECT_GT(integral, 12e-6);
  EXPECT_LT(integral, 19e-6);
  const TriangleMesh fine = make_strawberry(d, l, 128, 96);
  EXPECT_NEAR(mesh_volume(fine), integral, 0.01 * integral);
  const TriangleMesh berry = make_strawberry(d, l);
  EXPECT_NEAR(mesh_volume(berry), integral, 0.05 * integral);
  expect_bounds(berry, {-0.015, -0.015, -0.02}, {0.015, 0.015, 0.02}, 0.0005);
  expect_oriented(berry, true);
}

TEST(Geometry, LeafIsAThinBladeWithItsOutline) {
  const double length = 0.08, width = 0.05, thickness = 0.002;
  const int segments = 24;
  const TriangleMesh leaf = make_leaf(length, width, thickness, segments);
  // Area of the sampled outline (symmetric about x): 2 x the trapezoid rule on half widths.
  double area = 0.0;
  for (int i = 0; i < segments; ++i) {
    const double w0 = 0.5 * width * leaf_outline(static_cast<double>(i) / segments);
    const double w1 = 0.5 * width * leaf_outline(static_cast<double>(i + 1) / segments);
    area += 2.0 * 0.5 * (w0 + w1) * (length / segments);
  }
  EXPECT_NEAR(mesh_volume(leaf), area * thickness, 1e-3 * area * thickness);
  // An ovate leaf covers a bit more than half of its bounding rectangle.
  EXPECT_GT(area, 0.5 * length * width);
  EXPECT_LT(area, 0.75 * length * width);
  expect_bounds(leaf, {-0.04, -0.025, -0.001}, {0.04, 0.025, 0.001}, 0.0015);
  expect_oriented(leaf, false);
  EXPECT_GT(mesh_volume(leaf), 0.0);  // closed and outward overall
}

TEST(Geometry, RejectsNonPositiveSizes) {
  EXPECT_THROW(make_box({0.1, 0.0, 0.1}), std::invalid_argument);
  EXPECT_THROW(make_strawberry(-0.03, 0.04), std::invalid_argument);
  EXPECT_THROW(make_ridge(0.3, 0.2, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(make_cylinder(0.1, 0.1, 2), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::sim
