// Per-reset randomisation: deterministic, within its ranges, uniform, and a no-op without
// ranges; the layout draw keeps fruit apart.
#include "sim/scene_random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/scene_file.h"

namespace fragaria::sim {
namespace {

SceneSpec three_fruit() {
  SceneSpec spec;
  for (const double y : {-0.2, 0.0, 0.2}) {
    FruitSpec f;
    f.position_m = {0.6, y, 0.3};
    spec.fruits.push_back(f);
  }
  spec.fruits[1].ripe = false;
  spec.leaves.push_back(LeafSpec{});
  return spec;
}

TEST(Randomise, SameSeedSameSceneOtherSeedOtherScene) {
  SceneSpec spec = three_fruit();
  spec.randomisation.fruit_tilt_rad = 0.3;
  spec.randomisation.leaf_offset_m = {0.01, 0.02, 0.0};
  spec.randomisation.redraw_layout_y = true;
  EXPECT_TRUE(scene_specs_equal(randomise(spec, 7), randomise(spec, 7)));
  EXPECT_FALSE(scene_specs_equal(randomise(spec, 7), randomise(spec, 8)));
  EXPECT_FALSE(scene_specs_equal(randomise(spec, 7), spec));
}

TEST(Randomise, NoRangesNoChange) {
  SceneSpec spec = three_fruit();
  spec.randomisation.fruit_offset_m.setZero();
  EXPECT_TRUE(scene_specs_equal(randomise(spec, 123), spec));
}

TEST(Randomise, OffsetsAreUniformWithinTheirRangePerAxis) {
  SceneSpec spec = three_fruit();
  spec.randomisation.fruit_offset_m = {0.05, 0.02, 0.0};
  spec.randomisation.leaf_offset_m = {0.0, 0.0, 0.01};
  const int n = 4000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  for (int seed = 0; seed < n; ++seed) {
    const SceneSpec r = randomise(spec, static_cast<std::uint64_t>(seed));
    for (std::size_t i = 0; i < r.fruits.size(); ++i) {
      const Eigen::Vector3d d = r.fruits[i].position_m - spec.fruits[i].position_m;
      ASSERT_LE(std::abs(d.x()), 0.05);
      ASSERT_LE(std::abs(d.y()), 0.02);
      ASSERT_EQ(d.z(), 0.0);
      // Orientation, size and stalk stay.
      ASSERT_EQ(r.fruits[i].orientation.coeffs(), spec.fruits[i].orientation.coeffs());
      if (i == 0) {
        sum += d;
        sum_sq += d.cwiseProduct(d);
      }
    }
    const Eigen::Vector3d dl = r.leaves[0].position_m - spec.leaves[0].position_m;
    ASSERT_EQ(dl.x(), 0.0);
    ASSERT_LE(std::abs(dl.z()), 0.01);
  }
  // U[-o, o]: mean 0, variance o^2 / 3 (sampling error of the mean o / sqrt(3 n) ~ 0.0005).
  EXPECT_NEAR(sum.x() / n, 0.0, 0.0025);
  EXPECT_NEAR(sum_sq.x() / n, 0.05 * 0.05 / 3.0, 0.05 * 0.05 / 3.0 * 0.06);
  EXPECT_NEAR(sum_sq.y() / n, 0.02 * 0.02 / 3.0, 0.02 * 0.02 / 3.0 * 0.06);
}

TEST(Randomise, TiltIsAboutAHorizontalAxisWithinTheRange) {
  SceneSpec spec = three_fruit();
  spec.randomisation.fruit_offset_m.setZero();
  spec.randomisation.fruit_tilt_rad = 0.4;
  double largest = 0.0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const SceneSpec r = randomise(spec, seed);
    for (const auto& f : r.fruits) {
      // From the identity: the rotation axis lies in the xy plane, the angle within 0.4.
      const Eigen::AngleAxisd aa(f.orientation);
      ASSERT_LE(aa.angle(), 0.4 + 1e-12);
      if (aa.angle() > 1e-6) {
        ASSERT_NEAR(aa.axis().z(), 0.0, 1e-9);
      }
      ASSERT_NEAR(f.orientation.norm(), 1.0, 1e-12);
      largest = std::max(largest, aa.angle());
    }
  }
  EXPECT_GT(largest, 0.39);  // the whole range is used
}

TEST(Randomise, OffsetsKeepCloseFruitApart) {
  // Two upright fruit 0.03 wide, 0.04 apart in y, each moved up to 0.03 per axis: without the
  // check about a third of the draws would overlap (|dy| < 0.03 with dx = dz = 0).
  SceneSpec spec;
  for (const double y : {0.0, 0.04}) {
    FruitSpec f;
    f.position_m = {0.6, y, 0.3};
    spec.fruits.push_back(f);
  }
  spec.randomisation.fruit_offset_m = {0.0, 0.03, 0.0};
  int moved_apart = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const SceneSpec r = randomise(spec, seed);
    const double gap = std::abs(r.fruits[1].position_m.y() - r.fruits[0].position_m.y());
    ASSERT_GE(gap, 0.03) << "seed " << seed;
    ASSERT_LE(std::abs(r.fruits[1].position_m.y() - 0.04), 0.03);
    ASSERT_TRUE(scene_specs_equal(randomise(spec, seed), r));
    moved_apart += gap < 0.04 ? 1 : 0;
  }
  EXPECT_GT(moved_apart, 100);  // fruit still come closer than their spacing often
}

TEST(DrawLayout, YWithinTheRangeFruitApartOthersStay) {
  SceneSpec spec = three_fruit();
  for (int k = 0; k < 5; ++k) {
    FruitSpec f;
    f.position_m = {0.6, 0.0, 0.3};
    spec.fruits.push_back(f);  // all at y = 0 until drawn
  }
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const SceneSpec r = draw_layout(spec, seed);
    ASSERT_EQ(r.fruits.size(), spec.fruits.size());
    for (std::size_t i = 0; i < r.fruits.size(); ++i) {
      const auto& f = r.fruits[i];
      ASSERT_EQ(f.position_m.x(), 0.6);
      ASSERT_EQ(f.position_m.z(), 0.3);
      if (!f.ripe) {
        ASSERT_EQ(f.position_m.y(), 0.0);  // the unripe fruit is not redrawn
        continue;
      }
      ASSERT_GE(f.position_m.y(), -0.25);
      ASSERT_LT(f.position_m.y(), 0.25);
      // Upright fruit 0.03 wide at the same x and z must be 0.03 apart in y.
      for (std::size_t j = 0; j < i; ++j) {
        ASSERT_GE(std::abs(f.position_m.y() - r.fruits[j].position_m.y()), 0.03)
            << "seed " << seed << " fruit " << i << " and " << j;
      }
    }
    ASSERT_TRUE(scene_specs_equal(draw_layout(spec, seed), r));
  }
}

// Each of the authors' switches alone.
TEST(Randomise, OffsetsNotKeptApartWhenSwitchedOff) {
  SceneSpec spec;
  for (const double y : {0.0, 0.04}) {
    FruitSpec f;
    f.position_m = {0.6, y, 0.3};
    spec.fruits.push_back(f);
  }
  spec.randomisation.fruit_offset_m = {0.0, 0.03, 0.0};
  spec.randomisation.offset_keep_apart = false;
  int overlapping = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const SceneSpec r = randomise(spec, seed);
    overlapping += std::abs(r.fruits[1].position_m.y() - r.fruits[0].position_m.y()) < 0.03;
  }
  // |0.04 + b - a| < 0.03 for independent a, b ~ U(-0.03, 0.03): b - a < -0.01, a triangle
  // of area 0.5 x 0.05^2 / 0.06^2 = 0.347 of the draws (173 of 500, sd 11).
  EXPECT_GT(overlapping, 140);
  EXPECT_LT(overlapping, 206);
}

TEST(Randomise, UnripeShareTheLastOfTheirDraws) {
  SceneSpec spec = three_fruit();
  FruitSpec green;
  green.ripe = false;
  green.position_m = {0.6, 0.4, 0.3};
  spec.fruits.push_back(green);
  spec.randomisation.unripe_shared_offset = true;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const SceneSpec r = randomise(spec, seed);
    const Eigen::Vector3d a = r.fruits[1].position_m - spec.fruits[1].position_m;
    const Eigen::Vector3d b = r.fruits[3].position_m - spec.fruits[3].position_m;
    ASSERT_LT((a - b).norm(), 1e-15);
    ASSERT_LE(a.cwiseAbs().maxCoeff(), 0.05);
    ASSERT_GT((r.fruits[0].position_m - spec.fruits[0].position_m - a).norm(), 0.0);
  }
}

TEST(Randomise, UprightAgainAboutTheTargetPoint) {
  SceneSpec spec = three_fruit();
  spec.randomisation.fruit_offset_m.setZero();
  spec.randomisation.reset_orientation = true;
  FruitSpec& f = spec.fruits[0];
  f.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  f.target_offset_m = {0.1, 0.0, 0.2};
  const Eigen::Vector3d target = f.target_point_m();
  const SceneSpec r = randomise(spec, 1);
  EXPECT_TRUE(r.fruits[0].orientation.isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_LT((r.fruits[0].target_point_m() - target).norm(), 1e-12);
  EXPECT_LT((r.fruits[0].position_m - (target - Eigen::Vector3d(0.1, 0.0, 0.2))).norm(), 1e-12);
}

TEST(DrawLayout, SortedNearestTheOriginFirstByTargetPoint) {
  SceneSpec spec = three_fruit();
  for (int k = 0; k < 3; ++k) spec.fruits.push_back(spec.fruits[0]);
  for (FruitSpec& f : spec.fruits) f.target_offset_m = {0.0, 0.01, 0.2};
  spec.randomisation.layout_sorted = true;
  spec.randomisation.layout_keep_apart = false;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const SceneSpec r = draw_layout(spec, seed);
    double last = 0.0;
    for (const FruitSpec& f : r.fruits) {
      if (!f.ripe) continue;
      const Eigen::Vector3d t = f.target_point_m();
      ASSERT_GE(t.norm(), last);  // nearest first, in file order
      ASSERT_GE(t.y(), -0.25);    // the draw places the target point
      ASSERT_LE(t.y(), 0.25);
      ASSERT_NEAR(t.z(), 0.5, 1e-12);
      last = t.norm();
    }
  }
}

}  // namespace
}  // namespace fragaria::sim
