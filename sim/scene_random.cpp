// Per-reset randomisation. Each purpose (layout, fruit offsets, tilts, leaves) has its own
// generator derived from the seed, so that switching one on or off leaves the others'
// draws unchanged. Uniform numbers are made from the generator's bits directly (not with
// std::uniform_real_distribution, whose algorithm differs between standard libraries).
#include "sim/scene_random.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace fragaria::sim {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): spreads a seed and a purpose into a generator seed.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Uniform {
 public:
  Uniform(std::uint64_t seed, std::uint64_t purpose) : rng_(mix(mix(seed) ^ purpose)) {}
  // U[0, 1) with 53 random bits.
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double between(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // U[-r, r] per axis (exactly zero where r is zero).
  Eigen::Vector3d offset(const Eigen::Vector3d& range) {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = range[k] * (2.0 * unit() - 1.0);
    return v;
  }

 private:
  std::mt19937_64 rng_;
};

constexpr std::uint64_t kLayout = 1, kFruitOffset = 2, kFruitTilt = 3, kLeafOffset = 4,
                        kRedrawLayout = 5;
constexpr int kLayoutTries = 200, kOffsetTries = 100;

double extent_along(const FruitSpec& f, const Eigen::Vector3d& u) {
  const Eigen::Vector3d local = f.orientation.normalized().conjugate() * u;
  const Eigen::Vector3d semi(0.5 * f.diameter_m, 0.5 * f.diameter_m, 0.5 * f.length_m);
  return semi.cwiseProduct(local).norm();
}

bool overlaps(const FruitSpec& a, const FruitSpec& b) {
  const Eigen::Vector3d between = a.position_m - b.position_m;
  const double d = between.norm();
  if (d == 0.0) return true;
  const Eigen::Vector3d u = between / d;
  return d < extent_along(a, u) + extent_along(b, u);
}

}  // namespace

SceneSpec draw_layout(const SceneSpec& spec, std::uint64_t seed) {
  SceneSpec out = spec;
  const RandomisationSpec& z = spec.randomisation;
  Uniform draw(seed, kLayout);
  std::vector<bool> placed(out.fruits.size(), false);
  for (std::size_t i = 0; i < out.fruits.size(); ++i) placed[i] = !out.fruits[i].ripe;
  for (std::size_t i = 0; i < out.fruits.size(); ++i) {
    FruitSpec& f = out.fruits[i];
    if (!f.ripe) continue;
    // The draw places the target point; the body follows it.
    const double aim_y = (f.orientation.normalized() * f.target_offset_m).y();
    const int tries = z.layout_keep_apart ? kLayoutTries : 1;
    for (int attempt = 0; attempt < tries; ++attempt) {
      f.position_m.y() = draw.between(z.layout_y_min_m, z.layout_y_max_m) - aim_y;
      bool clash = false;
      for (std::size_t j = 0; j < out.fruits.size() && !clash && z.layout_keep_apart; ++j) {
        clash = j != i && placed[j] && overlaps(f, out.fruits[j]);
      }
      if (!clash) break;  // after kLayoutTries the last draw stays, overlapping
    }
    placed[i] = true;
  }
  if (z.layout_sorted) {
    // Hand the places over nearest-first: the k-th ripe fruit of the file gets the target
    // point k-th nearest the world origin (a stable sort: ties keep the file's order).
    std::vector<Eigen::Vector3d> places;
    std::vector<std::size_t> ripe;
    for (std::size_t i = 0; i < out.fruits.size(); ++i) {
      if (!out.fruits[i].ripe) continue;
      ripe.push_back(i);
      places.push_back(out.fruits[i].target_point_m());
    }
    std::stable_sort(places.begin(), places.end(),
                     [](const auto& a, const auto& b) { return a.norm() < b.norm(); });
    for (std::size_t k = 0; k < ripe.size(); ++k) {
      FruitSpec& f = out.fruits[ripe[k]];
      f.position_m = places[k] - f.orientation.normalized() * f.target_offset_m;
    }
  }
  return out;
}

SceneSpec randomise(const SceneSpec& spec, std::uint64_t seed) {
  const RandomisationSpec& z = spec.randomisation;
  SceneSpec out = z.redraw_layout_y ? draw_layout(spec, mix(seed ^ kRedrawLayout)) : spec;
  Uniform offsets(seed, kFruitOffset), tilts(seed, kFruitTilt), leaves(seed, kLeafOffset);
  const bool moves = z.fruit_offset_m.maxCoeff() > 0.0 && z.offset_keep_apart;
  if (z.reset_orientation) {
    // Upright again about the target point (the authors' plant origin), which stays.
    for (FruitSpec& f : out.fruits) {
      f.position_m = f.target_point_m() - f.target_offset_m;
      f.orientation = Eigen::Quaterniond::Identity();
    }
  }
  // A tilt of U[0, fruit_tilt_rad] about a random horizontal axis, before the orientation.
  auto tilt = [&](FruitSpec& f) {
    if (z.fruit_tilt_rad <= 0.0) return;
    const double heading = tilts.between(0.0, 2.0 * std::numbers::pi);
    const double angle = tilts.between(0.0, z.fruit_tilt_rad);
    const Eigen::Vector3d axis(std::cos(heading), std::sin(heading), 0.0);
    f.orientation =
        (Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)) * f.orientation).normalized();
  };
  // The authors' loop: each ripe fruit's offset, then one offset for all the unripe ones,
  // overwritten at every pass (the last one stands).
  Eigen::Vector3d shared = Eigen::Vector3d::Zero();
  bool any_ripe = false;
  for (std::size_t i = 0; i < out.fruits.size(); ++i) {
    FruitSpec& f = out.fruits[i];
    if (z.unripe_shared_offset && !f.ripe) continue;  // placed after the ripe ones
    any_ripe = any_ripe || f.ripe;
    const Eigen::Vector3d centre = f.position_m;
    tilt(f);
    // The offset is redrawn (a bounded number of times) while the fruit would overlap one
    // already placed; a draw without a clash is the first one, as if nothing were checked.
    for (int attempt = 0; attempt < kOffsetTries; ++attempt) {
      f.position_m = centre + offsets.offset(z.fruit_offset_m);
      bool clash = false;
      for (std::size_t j = 0; j < i && !clash && moves; ++j) {
        const bool placed = out.fruits[j].ripe || !z.unripe_shared_offset;
        clash = placed && overlaps(f, out.fruits[j]);
      }
      if (!clash) break;  // after kOffsetTries the last draw stays, overlapping
    }
    if (z.unripe_shared_offset) shared = offsets.offset(z.fruit_offset_m);
  }
  if (z.unripe_shared_offset) {
    if (!any_ripe) shared = offsets.offset(z.fruit_offset_m);
    for (FruitSpec& f : out.fruits) {
      if (f.ripe) continue;
      tilt(f);
      f.position_m += shared;
    }
  }
  for (LeafSpec& l : out.leaves) l.position_m += leaves.offset(z.leaf_offset_m);
  return out;
}

}  // namespace fragaria::sim
