#include "app/tui/scene_editor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>

#include "app/tui/keys.h"

namespace fragaria::app::tui {
namespace {

constexpr double kCoarseStepM = 0.01;
constexpr double kFineStepM = 0.001;
constexpr double kCoarseTurnRad = 15.0 * std::numbers::pi / 180.0;
constexpr double kFineTurnRad = 1.0 * std::numbers::pi / 180.0;
constexpr double kViewMarginM = 0.08;

void push_undo(SceneEditor& e) {
  e.undo_stack.push_back(e.spec);
  if (e.undo_stack.size() > SceneEditor::kUndoDepth) e.undo_stack.erase(e.undo_stack.begin());
}

void changed(SceneEditor& e) {
  e.dirty = true;
  if (e.status.rfind("saved ", 0) == 0) e.status.clear();  // no longer true
  editor_recheck(e);
}

Eigen::Vector3d& item_position(SceneEditor& e, int item) {
  const int fruits = static_cast<int>(e.spec.fruits.size());
  return item < fruits ? e.spec.fruits[item].position_m : e.spec.leaves[item - fruits].position_m;
}

Eigen::Quaterniond& item_orientation(SceneEditor& e, int item) {
  const int fruits = static_cast<int>(e.spec.fruits.size());
  return item < fruits ? e.spec.fruits[item].orientation : e.spec.leaves[item - fruits].orientation;
}

std::string format_m(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// Maps a view's (u, v) world coordinates to cells: u to the right, v up; a cell is
// twice as tall as it is wide, the usual terminal aspect.
struct Frame {
  double u0 = 0, v1 = 0, m = 1;  // left edge, top edge, metres per column
  int width = 0, height = 0;
  Cell cell(double u, double v) const {
    const int col = static_cast<int>(std::floor((u - u0) / m));
    const int row = static_cast<int>(std::floor((v1 - v) / (2 * m)));
    if (col < 0 || col >= width || row < 0 || row >= height) return {};
    return {col, row};
  }
  double u_at(int col) const { return u0 + (col + 0.5) * m; }
  double v_at(int row) const { return v1 - (row + 0.5) * 2 * m; }
};

Frame fit(double umin, double umax, double vmin, double vmax, int width, int height) {
  umin -= kViewMarginM;
  umax += kViewMarginM;
  vmin -= kViewMarginM;
  vmax += kViewMarginM;
  Frame f;
  f.width = width;
  f.height = height;
  f.m = std::max((umax - umin) / std::max(1, width), (vmax - vmin) / (2.0 * std::max(1, height)));
  f.u0 = 0.5 * (umin + umax) - 0.5 * f.m * width;
  f.v1 = 0.5 * (vmin + vmax) + f.m * height;
  return f;
}

// Ridge corners (bottom and top faces) in the world frame.
std::vector<Eigen::Vector3d> ridge_corners(const sim::RidgeSpec& r) {
  std::vector<Eigen::Vector3d> out;
  for (double sy : {-1.0, 1.0}) {
    for (double sx : {-1.0, 1.0}) {
      out.push_back(r.center_m + r.orientation * Eigen::Vector3d(sx * 0.5 * r.bottom_width_m,
                                                                 sy * 0.5 * r.length_m,
                                                                 -0.5 * r.height_m));
      out.push_back(r.center_m + r.orientation * Eigen::Vector3d(sx * 0.5 * r.top_width_m,
                                                                 sy * 0.5 * r.length_m,
                                                                 0.5 * r.height_m));
    }
  }
  return out;
}

bool inside_ridge(const sim::RidgeSpec& r, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = r.orientation.conjugate() * (p - r.center_m);
  if (std::abs(local.z()) > 0.5 * r.height_m || std::abs(local.y()) > 0.5 * r.length_m) {
    return false;
  }
  const double t = (local.z() + 0.5 * r.height_m) / r.height_m;  // 0 bottom, 1 top
  const double half_width = 0.5 * (r.bottom_width_m + t * (r.top_width_m - r.bottom_width_m));
  return std::abs(local.x()) <= half_width;
}

// Everything the views must show: base, ridge, fruit, leaves.
std::vector<Eigen::Vector3d> scene_points(const sim::SceneSpec& s) {
  std::vector<Eigen::Vector3d> pts{
      s.robot.base_position_m,
      s.robot.base_position_m + Eigen::Vector3d(0, 0, sim::kPandaShoulderHeightM)};
  if (s.ridge.enabled) {
    for (const auto& c : ridge_corners(s.ridge)) pts.push_back(c);
  }
  for (const auto& f : s.fruits) pts.push_back(f.position_m);
  for (const auto& l : s.leaves) pts.push_back(l.position_m);
  return pts;
}

enum class ViewKind { Top, Side };

// The view's (u, v) of a world point.
Eigen::Vector2d project(ViewKind kind, const Eigen::Vector3d& p) {
  return kind == ViewKind::Top ? Eigen::Vector2d(-p.y(), p.x()) : Eigen::Vector2d(p.x(), p.z());
}

Frame view_frame(const SceneEditor& e, ViewKind kind, int width, int height) {
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (const auto& p : scene_points(e.spec)) {
    const auto uv = project(kind, p);
    umin = std::min(umin, uv.x());
    umax = std::max(umax, uv.x());
    vmin = std::min(vmin, uv.y());
    vmax = std::max(vmax, uv.y());
  }
  if (kind == ViewKind::Side && e.spec.floor.enabled) vmin = std::min(vmin, e.spec.floor.height_m);
  return fit(umin, umax, vmin, vmax, width, height);
}

CellGrid draw_view(const SceneEditor& e, ViewKind kind, int width, int height) {
  CellGrid g;
  g.width = std::max(1, width);
  g.height = std::max(1, height);
  g.glyphs.assign(g.width * g.height, ' ');
  g.inks.assign(g.width * g.height, Ink::None);
  const Frame f = view_frame(e, kind, g.width, g.height);
  auto put = [&](Cell c, char glyph, Ink ink) {
    if (c.col < 0) return;
    g.glyphs[c.row * g.width + c.col] = glyph;
    g.inks[c.row * g.width + c.col] = ink;
  };
  const auto& s = e.spec;
  const Eigen::Vector3d base = s.robot.base_position_m;
  const Eigen::Vector3d shoulder = base + Eigen::Vector3d(0, 0, sim::kPandaShoulderHeightM);
  // Height at which the top view's reach circle is drawn: the selected fruit's, else the
  // mean height of the ripe fruit (where the picking happens).
  double reach_z = shoulder.z();
  {
    double sum = 0;
    int n = 0;
    for (const auto& fr : s.fruits) {
      if (fr.ripe) {
        sum += fr.position_m.z();
        ++n;
      }
    }
    if (n) reach_z = sum / n;
    if (e.selected >= 0 && item_is_fruit(e, e.selected)) {
      reach_z = s.fruits[e.selected].position_m.z();
    }
  }
  const double dz = reach_z - shoulder.z();
  const double reach_top =
      std::sqrt(std::max(0.0, sim::kPandaReachM * sim::kPandaReachM - dz * dz));
  for (int row = 0; row < g.height; ++row) {
    for (int col = 0; col < g.width; ++col) {
      const double u = f.u_at(col), v = f.v_at(row);
      Eigen::Vector3d p;
      double r = 0;
      if (kind == ViewKind::Top) {
        // Ridge footprint: inside at any height of the prism (its bottom is widest).
        p = Eigen::Vector3d(v, -u, s.ridge.center_m.z() - 0.5 * s.ridge.height_m + 1e-6);
        r = std::hypot(p.x() - base.x(), p.y() - base.y()) - reach_top;
      } else {
        p = Eigen::Vector3d(u, s.ridge.center_m.y(), v);
        r = std::hypot(p.x() - shoulder.x(), p.z() - shoulder.z()) - sim::kPandaReachM;
      }
      if (s.ridge.enabled && inside_ridge(s.ridge, p)) {
        // From above, the top face is '#' and the sloping flanks ':'.
        const bool top_face =
            kind == ViewKind::Side ||
            inside_ridge(s.ridge,
                         Eigen::Vector3d(p.x(), p.y(),
                                         s.ridge.center_m.z() + 0.5 * s.ridge.height_m - 1e-6));
        put({col, row}, top_face ? '#' : ':', Ink::Ridge);
      } else if (std::abs(r) < 0.5 * f.m * (kind == ViewKind::Top ? 1.5 : 2.0)) {
        put({col, row}, '.', Ink::Reach);
      } else if (kind == ViewKind::Side && s.floor.enabled &&
                 std::abs(v - s.floor.height_m) < f.m) {
        put({col, row}, '_', Ink::None);
      }
    }
  }
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    const auto uv = project(kind, p);
    return f.cell(uv.x(), uv.y());
  };
  put(cell_of(base), 'B', Ink::Base);
  const int fruits = static_cast<int>(s.fruits.size());
  for (int i = 0; i < static_cast<int>(s.leaves.size()); ++i) {
    const auto& l = s.leaves[i];
    const Ink ink = (fruits + i == e.selected)             ? Ink::Selected
                    : item_problems(e, fruits + i).empty() ? Ink::Leaf
                                                           : Ink::Problem;
    for (int k = -4; k <= 4; ++k) {
      put(cell_of(l.position_m + l.orientation * Eigen::Vector3d(k * l.length_m / 8.0, 0, 0)), '~',
          ink);
    }
  }
  for (int i = 0; i < fruits; ++i) {
    const auto& fr = s.fruits[i];
    const Ink ink = i == e.selected                ? Ink::Selected
                    : !item_problems(e, i).empty() ? Ink::Problem
                    : fr.ripe                      ? Ink::Ripe
                                                   : Ink::Unripe;
    if (kind == ViewKind::Side) put(cell_of(fr.stalk_top_m()), '\'', ink);
    put(cell_of(fr.position_m), fr.ripe ? 'R' : 'u', ink);
  }
  return g;
}

}  // namespace

SceneEditor make_scene_editor(sim::SceneSpec spec, std::string file) {
  SceneEditor e;
  e.spec = std::move(spec);
  e.file = std::move(file);
  e.selected = item_count(e) > 0 ? 0 : -1;
  editor_recheck(e);
  return e;
}

int item_count(const SceneEditor& e) {
  return static_cast<int>(e.spec.fruits.size() + e.spec.leaves.size());
}

bool item_is_fruit(const SceneEditor& e, int item) {
  return item >= 0 && item < static_cast<int>(e.spec.fruits.size());
}

std::string item_key(const SceneEditor& e, int item) {
  if (item < 0 || item >= item_count(e)) return "";
  const int fruits = static_cast<int>(e.spec.fruits.size());
  return item < fruits ? "fruits[" + std::to_string(item) + "]"
                       : "leaves[" + std::to_string(item - fruits) + "]";
}

std::string item_summary(const SceneEditor& e, int item) {
  if (item < 0 || item >= item_count(e)) return "no item selected";
  auto& self = const_cast<SceneEditor&>(e);
  const Eigen::Vector3d p = item_position(self, item);
  const Eigen::Quaterniond q = item_orientation(self, item);
  const Eigen::Vector3d x_axis = q * Eigen::Vector3d::UnitX();
  const double yaw_deg = std::atan2(x_axis.y(), x_axis.x()) * 180.0 / std::numbers::pi;
  std::string kind =
      item_is_fruit(e, item) ? (e.spec.fruits[item].ripe ? "ripe fruit" : "unripe fruit") : "leaf";
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %s at (%s, %s, %s) m, yaw %.0f deg", item_key(e, item).c_str(),
                kind.c_str(), format_m(p.x()).c_str(), format_m(p.y()).c_str(),
                format_m(p.z()).c_str(), yaw_deg);
  return buf;
}

std::vector<sim::SceneProblem> item_problems(const SceneEditor& e, int item) {
  std::vector<sim::SceneProblem> out;
  const std::string key = item_key(e, item);
  if (key.empty()) return out;
  for (const auto& p : e.problems) {
    if (p.key_path.rfind(key, 0) == 0 &&
        (p.key_path.size() == key.size() || p.key_path[key.size()] == '.')) {
      out.push_back(p);
    }
  }
  return out;
}

void editor_recheck(SceneEditor& e) {
  e.problems = sim::check_scene(e.spec);
}

void editor_select(SceneEditor& e, int direction) {
  const int n = item_count(e);
  if (n == 0) {
    e.selected = -1;
    return;
  }
  e.selected = ((e.selected < 0 ? 0 : e.selected + direction) % n + n) % n;
  e.problem_scroll = 0;  // the list shows the new item's problems from the top
}

void editor_move(SceneEditor& e, double dx, double dy, double dz) {
  if (e.selected < 0 || e.selected >= item_count(e)) return;
  push_undo(e);
  Eigen::Vector3d& p = item_position(e, e.selected);
  p += Eigen::Vector3d(dx, dy, dz);
  // Steps are whole millimetres: round to the micrometre so that repeated steps do not
  // accumulate binary fractions (0.7600000000000001) in the saved file.
  for (int k = 0; k < 3; ++k) p[k] = std::round(p[k] * 1e6) / 1e6;
  changed(e);
}

void editor_rotate(SceneEditor& e, double yaw_rad) {
  if (e.selected < 0 || e.selected >= item_count(e)) return;
  push_undo(e);
  auto& q = item_orientation(e, e.selected);
  q = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * q).normalized();
  changed(e);
}

void editor_add_fruit(SceneEditor& e, bool ripe) {
  push_undo(e);
  sim::FruitSpec f;
  f.ripe = ripe;
  if (item_is_fruit(e, e.selected)) {
    // Beside the selected fruit, with its size: a neighbour on the same truss.
    const auto& near = e.spec.fruits[e.selected];
    f = near;
    f.ripe = ripe;
    f.position_m = near.position_m + Eigen::Vector3d(0, 0.06, 0);
  }
  if (!ripe) {
    f.diameter_m *= 0.8;
    f.length_m *= 0.8;
  }
  e.spec.fruits.push_back(f);
  // Fruits come before leaves in the item list: the new fruit is the last fruit.
  e.selected = static_cast<int>(e.spec.fruits.size()) - 1;
  changed(e);
}

void editor_add_leaf(SceneEditor& e) {
  push_undo(e);
  sim::LeafSpec l;
  if (e.selected >= 0 && e.selected < item_count(e)) {
    l.position_m = item_position(e, e.selected) + Eigen::Vector3d(0.03, 0.04, 0.02);
  }
  e.spec.leaves.push_back(l);
  e.selected = item_count(e) - 1;
  changed(e);
}

void editor_delete(SceneEditor& e) {
  if (e.selected < 0 || e.selected >= item_count(e)) return;
  push_undo(e);
  const int fruits = static_cast<int>(e.spec.fruits.size());
  if (e.selected < fruits) {
    e.spec.fruits.erase(e.spec.fruits.begin() + e.selected);
  } else {
    e.spec.leaves.erase(e.spec.leaves.begin() + (e.selected - fruits));
  }
  e.selected = std::min(e.selected, item_count(e) - 1);
  changed(e);
  e.status = "deleted (z undoes)";
}

bool editor_undo(SceneEditor& e) {
  if (e.undo_stack.empty()) return false;
  e.spec = std::move(e.undo_stack.back());
  e.undo_stack.pop_back();
  e.selected = std::min(e.selected, item_count(e) - 1);
  if (e.selected < 0 && item_count(e) > 0) e.selected = 0;
  changed(e);
  return true;
}

bool editor_save(SceneEditor& e) {
  try {
    sim::save_scene(e.spec, e.file);
  } catch (const std::exception& ex) {
    e.status = std::string("not saved: ") + ex.what();
    return false;
  }
  e.dirty = false;
  e.status = "saved " + e.file +
             (e.problems.empty() ? "" : " (" + std::to_string(e.problems.size()) + " problems)");
  return true;
}

int range_count() {
  return 9;
}

std::string range_label(int i) {
  static const char* const labels[] = {
      "fruit offset x (m)", "fruit offset y (m)", "fruit offset z (m)",
      "fruit tilt (rad)",   "leaf offset x (m)",  "leaf offset y (m)",
      "leaf offset z (m)",  "layout y min (m)",   "layout y max (m)"};
  return i >= 0 && i < range_count() ? labels[i] : "";
}

namespace {
double* range_slot(sim::RandomisationSpec& r, int i) {
  switch (i) {
    case 0:
      return &r.fruit_offset_m.x();
    case 1:
      return &r.fruit_offset_m.y();
    case 2:
      return &r.fruit_offset_m.z();
    case 3:
      return &r.fruit_tilt_rad;
    case 4:
      return &r.leaf_offset_m.x();
    case 5:
      return &r.leaf_offset_m.y();
    case 6:
      return &r.leaf_offset_m.z();
    case 7:
      return &r.layout_y_min_m;
    case 8:
      return &r.layout_y_max_m;
    default:
      return nullptr;
  }
}
}  // namespace

std::string range_value(const sim::RandomisationSpec& r, int i) {
  double* slot = range_slot(const_cast<sim::RandomisationSpec&>(r), i);
  if (!slot) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", *slot);
  return buf;
}

std::string range_set(sim::RandomisationSpec& r, int i, const std::string& text) {
  double* slot = range_slot(r, i);
  if (!slot) return "no such range";
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    return "a number is expected";
  }
  if (i <= 6 && v < 0) return "offsets and tilts are half-widths: >= 0";
  if (i == 7 && v > r.layout_y_max_m) return "the minimum must not exceed the maximum";
  if (i == 8 && v < r.layout_y_min_m) return "the maximum must not be below the minimum";
  *slot = v;
  return "";
}

EditorAction editor_key(SceneEditor& e, int key) {
  const bool save_confirmed = e.save_armed;  // the previous key was w on a layout with problems
  e.save_armed = false;
  if (e.ranges_mode) {
    if (e.range_editing) {
      if (key == key::kEnter) {
        push_undo(e);
        const std::string error = range_set(e.spec.randomisation, e.range_focused, e.range_text);
        if (error.empty()) {
          e.range_editing = false;
          changed(e);
        } else {
          e.undo_stack.pop_back();
          e.range_error = error;
        }
      } else if (key == key::kEscape) {
        e.range_editing = false;
        e.range_error.clear();
      } else if (key == key::kBackspace || key == 127 || key == 8) {
        if (!e.range_text.empty()) e.range_text.pop_back();
        sim::RandomisationSpec probe = e.spec.randomisation;
        e.range_error = range_set(probe, e.range_focused, e.range_text);
      } else if (key >= 32 && key < 127 && e.range_text.size() < 24) {
        e.range_text.push_back(static_cast<char>(key));
        sim::RandomisationSpec probe = e.spec.randomisation;
        e.range_error = range_set(probe, e.range_focused, e.range_text);
      }
      return EditorAction::None;
    }
    switch (key) {
      case key::kUp:
      case 'k':
        e.range_focused = std::max(0, e.range_focused - 1);
        break;
      case key::kDown:
      case 'j':
        e.range_focused = std::min(range_count(), e.range_focused + 1);
        break;
      case key::kEnter:
        if (e.range_focused == range_count()) {  // the redraw toggle
          push_undo(e);
          e.spec.randomisation.redraw_layout_y = !e.spec.randomisation.redraw_layout_y;
          changed(e);
        } else {
          e.range_editing = true;
          e.range_text = range_value(e.spec.randomisation, e.range_focused);
          e.range_error.clear();
        }
        break;
      case 'm':
      case key::kEscape:
        e.ranges_mode = false;
        break;
      case 'z':
        editor_undo(e);
        break;
      case 'w':
        return EditorAction::Save;
      default:
        break;
    }
    return EditorAction::None;
  }
  const double step = e.fine ? kFineStepM : kCoarseStepM;
  const double turn = e.fine ? kFineTurnRad : kCoarseTurnRad;
  switch (key) {
    // The top view has +x up and +y to the left.
    case key::kUp:
    case 'k':
      editor_move(e, step, 0, 0);
      break;
    case key::kDown:
    case 'j':
      editor_move(e, -step, 0, 0);
      break;
    case key::kLeft:
    case 'h':
      editor_move(e, 0, step, 0);
      break;
    case key::kRight:
    case 'l':
      editor_move(e, 0, -step, 0);
      break;
    case key::kPageUp:
    case '+':
      editor_move(e, 0, 0, step);
      break;
    case key::kPageDown:
    case '-':
      editor_move(e, 0, 0, -step);
      break;
    case '[':
      editor_select(e, -1);
      break;
    case ']':
      editor_select(e, 1);
      break;
    case '<':
      editor_rotate(e, turn);
      break;
    case '>':
      editor_rotate(e, -turn);
      break;
    case 'f':
      e.fine = !e.fine;
      e.status = e.fine ? "fine steps: 1 mm, 1 deg" : "coarse steps: 1 cm, 15 deg";
      break;
    case 'a':
      editor_add_fruit(e, true);
      break;
    case 'u':
      editor_add_fruit(e, false);
      break;
    case 'L':
      editor_add_leaf(e);
      break;
    case 'x':
    case key::kDelete:
      editor_delete(e);
      break;
    case 'z':
      e.status = editor_undo(e) ? "undone" : "nothing to undo";
      break;
    case 'm':
      e.ranges_mode = true;
      e.range_focused = 0;
      break;
    case 'w':
      if (!e.problems.empty() && !save_confirmed) {
        e.save_armed = true;
        e.status = "the layout has " + std::to_string(e.problems.size()) +
                   " problem(s) (marked !): press w again to save it anyway";
        break;
      }
      return EditorAction::Save;
    case 'J':
      ++e.problem_scroll;  // the view clamps it to the list
      break;
    case 'K':
      e.problem_scroll = std::max(0, e.problem_scroll - 1);
      break;
    case 'v':
      return EditorAction::Preview;
    case 't':
      return EditorAction::TrainOnScene;
    default:
      break;
  }
  return EditorAction::None;
}

CellGrid top_view(const SceneEditor& e, int width, int height) {
  return draw_view(e, ViewKind::Top, width, height);
}
CellGrid side_view(const SceneEditor& e, int width, int height) {
  return draw_view(e, ViewKind::Side, width, height);
}

Cell top_view_cell(const SceneEditor& e, int width, int height, const Eigen::Vector3d& p) {
  const auto uv = project(ViewKind::Top, p);
  return view_frame(e, ViewKind::Top, width, height).cell(uv.x(), uv.y());
}
Cell side_view_cell(const SceneEditor& e, int width, int height, const Eigen::Vector3d& p) {
  const auto uv = project(ViewKind::Side, p);
  return view_frame(e, ViewKind::Side, width, height).cell(uv.x(), uv.y());
}

}  // namespace fragaria::app::tui
