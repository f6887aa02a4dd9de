// The geometric checks of a scene (sim/scene_geometry_check.h): bodies as placed solids, a
// point-in-solid test for the ridge (its prism's faces, or its mesh's triangles by ray
// parity), and a grid for the fruit pairs.
#include "sim/scene_geometry_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <LinearMath/btConvexHullComputer.h>

#include "sim/geometry.h"
#include "sim/mesh_file.h"
#include "sim/scene_file.h"
#include "sim/scene_text.h"

namespace fragaria::sim {

const MeasuredMesh& MeshCache::get(const MeshRef& ref) {
  // Everything that places the mesh, as text.
  std::string key = ref.path;
  for (double v :
       {ref.scale.x(), ref.scale.y(), ref.scale.z(), ref.origin_m.x(), ref.origin_m.y(),
        ref.origin_m.z(), ref.orientation.w(), ref.orientation.x(), ref.orientation.y(),
        ref.orientation.z(), static_cast<double>(ref.units), static_cast<double>(ref.up)}) {
    key.push_back('|');
    key.append(format_double(v));
  }
  if (ref.colour) key.append("|" + format_vec(*ref.colour));
  auto found = meshes_.find(key);
  if (found == meshes_.end()) {
    auto measured = std::make_shared<MeasuredMesh>();
    measured->mesh = load_mesh(ref, dir_);
    measured->hull = convex_hull(measured->mesh.vertices);
    found = meshes_.emplace(key, std::move(measured)).first;
  }
  return *found->second;
}

ConvexHull convex_hull(const std::vector<Eigen::Vector3f>& points) {
  ConvexHull out;
  if (points.size() < 4) {
    out.vertices = points;
    return out;
  }
  std::vector<float> coords;
  coords.reserve(3 * points.size());
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * static_cast<int>(sizeof(float)),
               static_cast<int>(points.size()), 0.0f, 0.0f);
  if (hull.faces.size() < 4) {  // flat or degenerate: no volume
    out.vertices = points;
    return out;
  }
  auto vertex = [&](int i) {
    const btVector3& v = hull.vertices[i];
    return Eigen::Vector3f(v.x(), v.y(), v.z());
  };
  for (int i = 0; i < hull.vertices.size(); ++i) out.vertices.push_back(vertex(i));
  for (int i = 0; i < hull.edges.size(); ++i) {
    const auto& e = hull.edges[i];
    const int a = e.getSourceVertex(), b = e.getTargetVertex();
    if (a > b) continue;  // each edge is stored both ways
    for (const float t : {0.25f, 0.5f, 0.75f})
      out.edge_points.push_back((1.0f - t) * vertex(a) + t * vertex(b));
  }
  return out;
}

namespace {

// Plausible sizes: a strawberry from 5 mm to 16 cm across (the authors' plants' berries are
// 14.7 cm), a leaf or a stalk up to 1 m. Outside them a mesh's units or scale are wrong.
constexpr double kFruitMinM = 0.005, kFruitMaxM = 0.16, kPartMaxM = 1.0;
// A fruit mesh this far from its target point is misplaced in its body.
constexpr double kMeshFromTargetM = 0.5;
// Below the floor by more than this is underground.
constexpr double kUndergroundM = 0.001;

// A body as placed: an ellipsoid (the procedural berry), a box (a procedural leaf) or a
// mesh's convex hull (`points`, its vertices in the world, and `edge_points` along its edges;
// `half` is then its bounds in the body's frame), centre and axes in the world.
struct Solid {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  bool box = false;
  bool measured = false;  // from a mesh file
  std::vector<Eigen::Vector3d> points, edge_points;

  // How far the body reaches from its centre along the unit vector u (its support).
  double reach(const Eigen::Vector3d& u) const {
    if (!points.empty()) {
      double most = -std::numeric_limits<double>::infinity();
      for (const auto& p : points) most = std::max(most, (p - centre).dot(u));
      return most;
    }
    const Eigen::Vector3d local = rotation.transpose() * u;
    if (box) return half.cwiseProduct(local.cwiseAbs()).sum();
    return half.cwiseProduct(local).norm();
  }
  double radius() const { return box ? half.norm() : half.maxCoeff(); }
  double size() const { return 2.0 * half.maxCoeff(); }
  // Points whose presence in the ridge puts the body there: the centre first, then the
  // hull's vertices and edge points, or the six extreme points along the body's axes.
  std::vector<Eigen::Vector3d> samples() const {
    std::vector<Eigen::Vector3d> s{centre};
    if (!points.empty()) {
      s.insert(s.end(), points.begin(), points.end());
      s.insert(s.end(), edge_points.begin(), edge_points.end());
      return s;
    }
    for (int k = 0; k < 3; ++k) {
      s.push_back(centre + rotation.col(k) * half[k]);
      s.push_back(centre - rotation.col(k) * half[k]);
    }
    return s;
  }
};

Solid measured_solid(const MeasuredMesh& measured, const Eigen::Vector3d& position,
                     const Eigen::Quaterniond& orientation) {
  const Eigen::AlignedBox3f b = mesh_bounds(measured.mesh);
  Solid s;
  s.rotation = orientation.normalized().toRotationMatrix();
  s.centre = position + s.rotation * b.center().cast<double>();
  s.half = 0.5 * b.sizes().cast<double>();
  s.box = true;
  s.measured = true;
  for (const auto& v : measured.hull.vertices)
    s.points.push_back(position + s.rotation * v.cast<double>());
  for (const auto& v : measured.hull.edge_points)
    s.edge_points.push_back(position + s.rotation * v.cast<double>());
  return s;
}

Solid fruit_solid(const FruitSpec& f, const MeasuredMesh* mesh) {
  if (mesh) return measured_solid(*mesh, f.position_m, f.orientation);
  Solid s;
  s.centre = f.position_m;
  s.rotation = f.orientation.normalized().toRotationMatrix();
  s.half = Eigen::Vector3d(0.5 * f.diameter_m, 0.5 * f.diameter_m, 0.5 * f.length_m);
  return s;
}

// Points inside a closed (or heightfield) triangle mesh: the parity of the crossings of a ray
// going up (+z) from the point, with the triangles binned on a grid over x and y.
class MeshInterior {
 public:
  MeshInterior(const TriangleMesh& mesh, const Eigen::Isometry3d& pose) {
    const std::size_t n = mesh.indices.size() / 3;
    tris_.reserve(n);
    for (std::size_t t = 0; t < n; ++t) {
      std::array<Eigen::Vector3d, 3> tri;
      for (int k = 0; k < 3; ++k)
        tri[k] = pose * mesh.vertices[mesh.indices[3 * t + k]].cast<double>();
      tris_.push_back(tri);
      for (const auto& v : tri) bounds_.extend(v);
    }
    cells_ = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(n) / 2.0)), 1, 256);
    grid_.assign(static_cast<std::size_t>(cells_ * cells_), {});
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      Eigen::AlignedBox2d b;
      for (const auto& v : tris_[t]) b.extend(v.head<2>());
      const auto [x0, y0] = cell_of(b.min());
      const auto [x1, y1] = cell_of(b.max());
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) grid_[static_cast<std::size_t>(x * cells_ + y)].push_back(t);
    }
  }

  bool contains(const Eigen::Vector3d& point) const {
    if (tris_.empty() || !bounds_.contains(point)) return false;
    // Off the grid lines and vertices of tidy meshes, so a ray meets no edge.
    const Eigen::Vector2d p = point.head<2>() + Eigen::Vector2d(1.2345e-9, 2.3456e-9);
    const auto [cx, cy] = cell_of(p);
    int crossings = 0;
    for (const std::size_t t : grid_[static_cast<std::size_t>(cx * cells_ + cy)]) {
      const auto& tri = tris_[t];
      const Eigen::Vector2d a = tri[0].head<2>(), b = tri[1].head<2>(), c = tri[2].head<2>();
      const double area = cross(b - a, c - a);
      if (std::abs(area) < 1e-18) continue;  // seen edge-on from below
      const double u = cross(b - p, c - p) / area, v = cross(c - p, a - p) / area;
      const double w = 1.0 - u - v;
      if (u < 0 || v < 0 || w < 0) continue;
      const double z = u * tri[0].z() + v * tri[1].z() + w * tri[2].z();
      if (z > point.z()) ++crossings;
    }
    return crossings % 2 == 1;
  }

 private:
  static double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  }
  std::pair<int, int> cell_of(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d lo = bounds_.min().head<2>(), span = bounds_.sizes().head<2>();
    auto index = [&](int k) {
      const double f = span[k] > 0 ? (p[k] - lo[k]) / span[k] : 0.0;
      return std::clamp(static_cast<int>(f * cells_), 0, cells_ - 1);
    };
    return {index(0), index(1)};
  }

  std::vector<std::array<Eigen::Vector3d, 3>> tris_;
  Eigen::AlignedBox3d bounds_;
  int cells_ = 1;
  std::vector<std::vector<std::size_t>> grid_;
};

// The ridge as a solid: its prism's faces, or its mesh.
class RidgeSolid {
 public:
  RidgeSolid(const RidgeSpec& ridge, const MeasuredMesh* mesh) : ridge_(ridge) {
    if (mesh) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = ridge.orientation.normalized().toRotationMatrix();
      pose.translation() = ridge.center_m;
      interior_ = std::make_unique<MeshInterior>(mesh->mesh, pose);
    }
  }
  bool measured() const { return interior_ != nullptr; }

  // Largest signed distance of a point from the prism's faces (> 0: outside by that much).
  double clearance(const Eigen::Vector3d& world) const {
    const RidgeSpec& r = ridge_;
    const Eigen::Vector3d p = r.orientation.normalized().conjugate() * (world - r.center_m);
    const double b = 0.5 * r.bottom_width_m, t = 0.5 * r.top_width_m, h = 0.5 * r.height_m;
    double d = std::max({-h - p.z(), p.z() - h, std::abs(p.y()) - 0.5 * r.length_m});
    // Flanks through (+-b, -h) and (+-t, h); outward normal (h, b - t) / |.| in (|x|, z).
    const double norm = std::hypot(2.0 * h, b - t);
    d = std::max(d, (2.0 * h * (std::abs(p.x()) - b) + (b - t) * (p.z() + h)) / norm);
    return d;
  }
  bool contains(const Eigen::Vector3d& p) const {
    return interior_ ? interior_->contains(p) : clearance(p) <= 0.0;
  }

 private:
  const RidgeSpec& ridge_;
  std::unique_ptr<MeshInterior> interior_;
};

bool layout_drawn(const SceneSpec& spec) {
  return spec.randomisation.redraw_layout_y || spec.randomisation.layout_per_run;
}

// The corners of the box of places a fruit's centre can be moved to by a reset (a layout
// draw places its target point's y in the layout range).
std::vector<Eigen::Vector3d> reset_corners(const SceneSpec& spec, const FruitSpec& f,
                                           const Eigen::Vector3d& centre) {
  const RandomisationSpec& z = spec.randomisation;
  std::vector<double> ys{centre.y() - z.fruit_offset_m.y(), centre.y() + z.fruit_offset_m.y()};
  if (layout_drawn(spec) && f.ripe) {
    const double aim_y = (f.orientation.normalized() * f.target_offset_m).y();
    const double shift = centre.y() - f.position_m.y();  // a mesh's centre off the body's
    ys = {z.layout_y_min_m - z.fruit_offset_m.y() - aim_y + shift,
          z.layout_y_max_m + z.fruit_offset_m.y() - aim_y + shift};
  }
  std::vector<Eigen::Vector3d> corners;
  for (int sx = -1; sx <= 1; sx += 2) {
    for (const double y : ys) {
      for (int sz = -1; sz <= 1; sz += 2) {
        corners.push_back(
            {centre.x() + sx * z.fruit_offset_m.x(), y, centre.z() + sz * z.fruit_offset_m.z()});
      }
    }
  }
  return corners;
}

std::string fruit_key(std::size_t i) {
  return "fruits[" + std::to_string(i) + "]";
}

// Fruit pairs through a grid: each fruit is binned by its bounds in cells of about a
// typical fruit's size; a fruit spanning many cells is compared with every other.
class OverlapGrid {
 public:
  explicit OverlapGrid(double cell_m) : cell_(std::max(cell_m, 1e-4)) {}

  // Calls visit(j) for the earlier fruit whose bounds may meet these, each once, until it
  // returns false; then registers this fruit.
  template <class Visit>
  void visit_then_add(int index, const Eigen::AlignedBox3d& bounds, Visit&& visit) {
    const Eigen::Array3d lo = (bounds.min().array() / cell_).floor();
    const Eigen::Array3d hi = (bounds.max().array() / cell_).floor();
    const double count = ((hi - lo) + 1.0).prod();
    const bool big = !(count <= 64.0);
    stamp_.resize(static_cast<std::size_t>(index) + 1, -1);
    bool going = true;
    auto take = [&](int j) {
      if (!going || stamp_[static_cast<std::size_t>(j)] == index) return;
      stamp_[static_cast<std::size_t>(j)] = index;
      going = visit(j);
    };
    for (int j : big_) take(j);
    if (big) {
      for (int j = 0; j < index && going; ++j) take(j);
      big_.push_back(index);
      return;
    }
    keys_.clear();
    for (double x = lo.x(); x <= hi.x(); ++x)
      for (double y = lo.y(); y <= hi.y(); ++y)
        for (double z = lo.z(); z <= hi.z(); ++z) keys_.push_back(key(x, y, z));
    for (const auto k : keys_) {
      auto found = cells_.find(k);
      if (found == cells_.end()) continue;
      for (int j : found->second) {
        if (!going) break;
        take(j);
      }
    }
    for (const auto k : keys_) cells_[k].push_back(index);
  }

 private:
  static std::int64_t key(double x, double y, double z) {
    const auto c = [](double v) { return static_cast<std::int64_t>(v) & 0x1fffff; };
    return (c(x) << 42) | (c(y) << 21) | c(z);
  }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
  std::vector<int> big_;
  std::vector<int> stamp_;
  std::vector<std::int64_t> keys_;
};

}  // namespace

std::vector<GeometryProblem> geometry_problems(const SceneSpec& spec, MeshCache* meshes) {
  std::vector<GeometryProblem> out;
  const bool measuring = meshes != nullptr;
  // Whether a problem about these bodies belongs to this pass.
  auto ours = [&](bool any_measured) { return measuring ? any_measured : true; };
  auto mesh_of = [&](const std::optional<MeshRef>& m) -> const MeasuredMesh* {
    return measuring && m ? &meshes->get(*m) : nullptr;
  };
  auto add = [&](std::string key, std::string value, std::string message) {
    out.push_back({std::move(key), std::move(value), std::move(message)});
  };

  const RidgeSpec& rg = spec.ridge;
  const bool ridge_sane = rg.enabled && rg.length_m > 0 && rg.bottom_width_m > 0 &&
                          rg.top_width_m > 0 && rg.height_m > 0 && rg.center_m.allFinite() &&
                          rg.orientation.coeffs().norm() > 0;
  // Without measuring, a ridge mesh's shape is unknown: no ridge checks.
  const bool ridge_known = ridge_sane && (measuring || !rg.mesh);
  std::unique_ptr<RidgeSolid> ridge;
  if (ridge_known) ridge = std::make_unique<RidgeSolid>(rg, mesh_of(rg.mesh));

  const RobotSpec& rb = spec.robot;
  const Eigen::Vector3d shoulder =
      rb.base_position_m +
      rb.base_orientation.normalized() * Eigen::Vector3d(0.0, 0.0, kPandaShoulderHeightM);

  // The fruit as solids (a fruit with a mesh is left out when not measuring).
  std::vector<Solid> solids(spec.fruits.size());
  std::vector<bool> known(spec.fruits.size(), false);
  std::vector<double> radii;
  for (std::size_t i = 0; i < spec.fruits.size(); ++i) {
    const FruitSpec& f = spec.fruits[i];
    if (!f.position_m.allFinite() || (f.mesh && !measuring)) continue;
    if (!f.mesh && !(f.diameter_m > 0 && f.length_m > 0 && std::isfinite(f.diameter_m) &&
                     std::isfinite(f.length_m)))
      continue;  // reported as a bad size
    solids[i] = fruit_solid(f, mesh_of(f.mesh));
    known[i] = solids[i].centre.allFinite() && solids[i].half.allFinite();
    if (known[i]) radii.push_back(solids[i].radius());
  }
  double cell = 0.05;
  if (!radii.empty()) {
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    cell = 2.0 * radii[radii.size() / 2];
  }
  OverlapGrid grid(cell);
  const bool overlaps_allowed = layout_drawn(spec) && !spec.randomisation.layout_keep_apart;
  int overlapping = 0;
  std::size_t first_unlisted = 0;  // the first overlapping fruit not listed

  const bool floor = spec.floor.enabled && std::isfinite(spec.floor.height_m);
  for (std::size_t i = 0; i < spec.fruits.size(); ++i) {
    if (!known[i]) continue;
    const FruitSpec& f = spec.fruits[i];
    const Solid& s = solids[i];
    const std::string key = fruit_key(i);
    const std::string where = s.measured ? key + ".mesh" : key + ".position_m";
    const std::string value = s.measured ? format_vec(s.centre) : format_vec(f.position_m);

    // Inside the ridge.
    if (ridge && ours(s.measured || ridge->measured())) {
      if (!s.measured && !ridge->measured()) {
        // Prism and berry: the centre's clearance from the faces against the body's reach.
        const double clearance = ridge->clearance(f.position_m);
        const double radius = f.bounding_radius_m();
        if (clearance < radius) {
          add(where, value,
              clearance <= 0.0
                  ? "the fruit is inside the ridge (its centre " + format_short(-clearance) +
                        " m deep)"
                  : "the fruit is inside the ridge (its centre is " + format_short(clearance) +
                        " m from the ridge's faces, its body reaches " + format_short(radius) +
                        " m)");
        } else {
          for (const auto& c : reset_corners(spec, f, s.centre)) {
            if (ridge->clearance(c) < radius) {
              add(where, value,
                  "randomisation can move the fruit into the ridge (to " + format_vec(c) + ")");
              break;
            }
          }
        }
      } else {
        const auto points = s.samples();
        const bool centre_in = ridge->contains(points[0]);
        const bool reaches =
            centre_in || std::any_of(points.begin() + 1, points.end(),
                                     [&](const Eigen::Vector3d& p) { return ridge->contains(p); });
        const std::string as = s.measured ? " (its mesh as loaded)" : "";
        if (centre_in) {
          add(where, value,
              "the fruit is inside the ridge: its centre" + as + " is in the ridge's " +
                  std::string(ridge->measured() ? "mesh" : "prism"));
        } else if (reaches) {
          add(where, value,
              "the fruit is inside the ridge: its body" + as + " reaches into the " +
                  std::string(ridge->measured() ? "ridge's mesh" : "ridge"));
        } else {
          for (const auto& c : reset_corners(spec, f, s.centre)) {
            const Eigen::Vector3d moved = c - s.centre;
            if (std::any_of(points.begin(), points.end(),
                            [&](const Eigen::Vector3d& p) { return ridge->contains(p + moved); })) {
              add(where, value,
                  "randomisation can move the fruit into the ridge (to " + format_vec(c) + ")");
              break;
            }
          }
        }
      }
    }

    // The arm's reach of a ripe fruit's target point (the fruit's centre unless
    // target_offset_m), at its place and at the corners of its randomisation box.
    if (f.ripe && ours(false)) {
      const Eigen::Vector3d aim = f.orientation.normalized() * f.target_offset_m;
      const double reach = (f.position_m + aim - shoulder).norm();
      const std::string what = f.target_offset_m.isZero() ? "" : "'s target point";
      if (reach > kPandaReachM) {
        add(key + ".position_m", format_vec(f.position_m),
            "out of the arm's reach: " + (what.empty() ? "" : "the fruit" + what + " is ") +
                format_short(reach) + " m from the shoulder at " + format_vec(shoulder) +
                ", the Panda reaches " + format_double(kPandaReachM) + " m");
      } else {
        for (const auto& corner : reset_corners(spec, f, f.position_m)) {
          const Eigen::Vector3d c = corner + aim;
          if ((c - shoulder).norm() > kPandaReachM) {
            add(key + ".position_m", format_vec(f.position_m),
                "randomisation can move the fruit" + what + " out of the arm's reach (to " +
                    format_vec(c) + ", " + format_short((c - shoulder).norm()) +
                    " m from the shoulder)");
            break;
          }
        }
      }
    }
    if (s.measured) {
      const Eigen::Vector3d target = f.position_m + f.orientation.normalized() * f.target_offset_m;
      const double off = (s.centre - target).norm();
      if (off > kMeshFromTargetM) {
        add(key + ".mesh", format_vec(s.centre),
            "the fruit's mesh as loaded is centred " + format_short(off) +
                " m from the fruit's target point " + format_vec(target) +
                " (check the mesh's origin_m, units and up_axis)");
      }
    }

    // Overlaps with the fruit before it in the file: up to three named, then "and more".
    Eigen::AlignedBox3d bounds;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
      bounds.extend(s.centre - s.reach(-e) * e);
      bounds.extend(s.centre + s.reach(e) * e);
    }
    std::vector<int> partners;
    bool more = false;
    grid.visit_then_add(static_cast<int>(i), bounds, [&](int j) {
      const FruitSpec& g = spec.fruits[static_cast<std::size_t>(j)];
      if (overlaps_allowed && (f.ripe || g.ripe)) return true;
      const Solid& t = solids[static_cast<std::size_t>(j)];
      if (!ours(s.measured || t.measured)) return true;
      const Eigen::Vector3d between = s.centre - t.centre;
      const double distance = between.norm();
      if (!std::isfinite(distance)) return true;
      const Eigen::Vector3d u =
          distance > 0 ? Eigen::Vector3d(between / distance) : Eigen::Vector3d::UnitX();
      if (distance < s.reach(-u) + t.reach(u)) {  // u points from t to s
        if (partners.size() == 3) {
          more = true;
          return false;
        }
        partners.push_back(j);
      }
      return true;
    });
    std::sort(partners.begin(), partners.end());
    if (!partners.empty()) {
      ++overlapping;
      if (overlapping == kOverlapProblemsShown + 1) first_unlisted = i;
      if (overlapping <= kOverlapProblemsShown) {
        std::string message = "the fruit overlaps ";
        for (std::size_t k = 0; k < partners.size(); ++k) {
          const std::size_t j = static_cast<std::size_t>(partners[k]);
          if (k) message += ", ";
          message += fruit_key(j) + " at " +
                     format_vec(solids[j].measured ? solids[j].centre : spec.fruits[j].position_m);
        }
        if (more) message += " and more";
        add(where, value, message);
      }
    }

    // Under the floor.
    if (floor && ours(s.measured)) {
      const double lowest = s.centre.z() - s.reach(-Eigen::Vector3d::UnitZ());
      const double depth = spec.floor.height_m - lowest;
      if (depth > kUndergroundM) {
        const double highest = s.centre.z() + s.reach(Eigen::Vector3d::UnitZ());
        add(where, value,
            std::string(highest < spec.floor.height_m ? "the fruit is underground"
                                                      : "the fruit reaches under the floor") +
                ": its lowest point" + (s.measured ? " (its mesh as loaded)" : "") + " is " +
                format_short(depth) +
                " m below the floor at z = " + format_double(spec.floor.height_m));
      }
    }
    // A plausible strawberry.
    if (ours(s.measured)) {
      const double size = s.size();
      if (size > kFruitMaxM || size < kFruitMinM) {
        add(s.measured ? key + ".mesh.scale" : key + ".diameter_m",
            s.measured ? format_vec(f.mesh->scale) : format_double(f.diameter_m),
            "a fruit " + format_short(size) + " m across" +
                (s.measured ? " (its mesh as loaded)" : "") + ": expected a strawberry of " +
                format_short(kFruitMinM) + " to " + format_short(kFruitMaxM) + " m" +
                (s.measured ? " (check the mesh's units and scale)" : ""));
      }
    }
  }
  if (overlapping > kOverlapProblemsShown) {
    const Solid& s = solids[first_unlisted];
    add(fruit_key(first_unlisted) + (s.measured ? ".mesh" : ".position_m"),
        format_vec(s.measured ? s.centre : spec.fruits[first_unlisted].position_m),
        "and " + std::to_string(overlapping - kOverlapProblemsShown) +
            " more fruit from this one on overlap fruit before them (the first " +
            std::to_string(kOverlapProblemsShown) + " are listed one by one)");
  }

  // Stalk meshes: their size.
  if (measuring) {
    for (std::size_t i = 0; i < spec.fruits.size(); ++i) {
      const FruitSpec& f = spec.fruits[i];
      if (!f.stalk_mesh) continue;
      const Solid s = measured_solid(meshes->get(*f.stalk_mesh), f.position_m, f.orientation);
      if (s.size() > kPartMaxM) {
        add(fruit_key(i) + ".stalk_mesh.scale", format_vec(f.stalk_mesh->scale),
            "a stalk " + format_short(s.size()) +
                " m long (its mesh as loaded): expected at most " + format_short(kPartMaxM) +
                " m (check the mesh's units and scale)");
      }
    }
  }
  // Leaves: under the floor, their size.
  for (std::size_t i = 0; i < spec.leaves.size(); ++i) {
    const LeafSpec& l = spec.leaves[i];
    if (!l.position_m.allFinite() || (l.mesh && !measuring)) continue;
    if (!l.mesh && !(l.length_m > 0 && l.width_m > 0 && l.thickness_m > 0)) continue;
    Solid s;
    if (l.mesh) {
      s = measured_solid(meshes->get(*l.mesh), l.position_m, l.orientation);
    } else {
      s.centre = l.position_m;
      s.rotation = l.orientation.normalized().toRotationMatrix();
      s.half = 0.5 * Eigen::Vector3d(l.length_m, l.width_m, l.thickness_m);
      s.box = true;
    }
    if (!ours(s.measured) || !s.centre.allFinite() || !s.half.allFinite()) continue;
    const std::string key = "leaves[" + std::to_string(i) + "]";
    const std::string where = s.measured ? key + ".mesh" : key + ".position_m";
    if (floor) {
      const double depth =
          spec.floor.height_m - (s.centre.z() - s.reach(-Eigen::Vector3d::UnitZ()));
      if (depth > kUndergroundM) {
        add(where, format_vec(s.centre),
            "the leaf reaches under the floor: its lowest point is " + format_short(depth) +
                " m below the floor at z = " + format_double(spec.floor.height_m));
      }
    }
    if (s.measured && s.size() > kPartMaxM) {
      add(key + ".mesh.scale", format_vec(l.mesh->scale),
          "a leaf " + format_short(s.size()) + " m across (its mesh as loaded): expected at most " +
              format_short(kPartMaxM) + " m (check the mesh's units and scale)");
    }
  }
  return out;
}

}  // namespace fragaria::sim
