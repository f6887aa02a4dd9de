// The scene editor's model: selection, moves in coarse and fine steps, rotation, add and
// delete, undo, randomisation ranges, problems in place, the views, and save -> load.
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "app/tui/keys.h"
#include "app/tui/scene_editor.h"

namespace fragaria::app::tui {
namespace {

// Two ripe fruit in front of the default ridge and one leaf above it: a valid scene.
sim::SceneSpec small_scene() {
  sim::SceneSpec s;
  s.name = "small";
  sim::FruitSpec a;
  a.position_m = {0.6, -0.1, 0.3};
  sim::FruitSpec b;
  b.position_m = {0.6, 0.1, 0.3};
  s.fruits = {a, b};
  sim::LeafSpec leaf;
  leaf.position_m = {0.7, 0.2, 0.3};
  s.leaves = {leaf};
  return s;
}

TEST(SceneEditor, StartsValidWithTheFirstItemSelected) {
  const SceneEditor e = make_scene_editor(small_scene(), "small.toml");
  for (const auto& p : e.problems) ADD_FAILURE() << p.to_string();
  EXPECT_EQ(e.selected, 0);
  EXPECT_EQ(item_count(e), 3);
  EXPECT_EQ(item_key(e, 1), "fruits[1]");
  EXPECT_EQ(item_key(e, 2), "leaves[0]");
  EXPECT_FALSE(e.dirty);
}

TEST(SceneEditor, SelectionWraps) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  editor_key(e, '[');
  EXPECT_EQ(e.selected, 2);
  editor_key(e, ']');
  editor_key(e, ']');
  EXPECT_EQ(e.selected, 1);
}

TEST(SceneEditor, MovesCoarseAndFine) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  editor_key(e, key::kUp);  // +x, 1 cm
  EXPECT_NEAR(e.spec.fruits[0].position_m.x(), 0.61, 1e-12);
  editor_key(e, 'h');  // left in the top view: +y
  EXPECT_NEAR(e.spec.fruits[0].position_m.y(), -0.09, 1e-12);
  editor_key(e, 'f');
  EXPECT_TRUE(e.fine);
  editor_key(e, key::kPageUp);  // +z, 1 mm
  EXPECT_NEAR(e.spec.fruits[0].position_m.z(), 0.301, 1e-12);
  editor_key(e, key::kRight);
  EXPECT_NEAR(e.spec.fruits[0].position_m.y(), -0.091, 1e-12);
  EXPECT_TRUE(e.dirty);
  // Undo walks back one change at a time.
  editor_key(e, 'z');
  EXPECT_NEAR(e.spec.fruits[0].position_m.y(), -0.09, 1e-12);
  editor_key(e, 'z');
  editor_key(e, 'z');
  editor_key(e, 'z');
  EXPECT_NEAR(e.spec.fruits[0].position_m.x(), 0.6, 1e-12);
  EXPECT_FALSE(editor_undo(e));
}

TEST(SceneEditor, RotatesAboutTheVertical) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  editor_key(e, '<');  // +15 degrees
  const Eigen::Vector3d x_axis = e.spec.fruits[0].orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), 15.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(e.spec.fruits[0].orientation.norm(), 1.0, 1e-12);
  EXPECT_NE(item_summary(e, 0).find("yaw 15 deg"), std::string::npos);
}

TEST(SceneEditor, AddsAndDeletes) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  editor_key(e, ']');  // fruits[1] at y = 0.1
  editor_key(e, 'u');  // an unripe neighbour 6 cm along +y
  ASSERT_EQ(e.spec.fruits.size(), 3u);
  EXPECT_EQ(e.selected, 2);
  EXPECT_FALSE(e.spec.fruits[2].ripe);
  EXPECT_NEAR(e.spec.fruits[2].position_m.y(), 0.16, 1e-12);
  EXPECT_EQ(item_key(e, 3), "leaves[0]");  // leaves follow the fruit
  editor_key(e, 'L');
  EXPECT_EQ(e.spec.leaves.size(), 2u);
  EXPECT_EQ(e.selected, 4);
  editor_key(e, 'x');
  EXPECT_EQ(e.spec.leaves.size(), 1u);
  EXPECT_EQ(e.selected, 3);
  editor_key(e, '[');
  editor_key(e, key::kDelete);
  EXPECT_EQ(e.spec.fruits.size(), 2u);
  editor_key(e, 'a');
  EXPECT_TRUE(e.spec.fruits.back().ripe);
}

TEST(SceneEditor, ShowsProblemsOnTheItem) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  // Into the ridge (centre (0.78, 0.2, 0.14)).
  e.selected = 0;
  editor_move(e, 0.18, 0.3, -0.16);
  ASSERT_FALSE(e.problems.empty());
  EXPECT_FALSE(item_problems(e, 0).empty());
  EXPECT_TRUE(item_problems(e, 1).empty());
  editor_undo(e);
  EXPECT_TRUE(e.problems.empty());
  // Far out of the arm's reach.
  editor_move(e, 1.0, 0, 0);
  EXPECT_FALSE(item_problems(e, 0).empty());
  editor_undo(e);
  // Onto the other fruit: an overlap.
  editor_move(e, 0, 0.2, 0);
  EXPECT_FALSE(e.problems.empty());
  EXPECT_TRUE(!item_problems(e, 0).empty() || !item_problems(e, 1).empty());
}

TEST(SceneEditor, SavingALayoutWithProblemsNeedsASecondW) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  e.selected = 0;
  editor_move(e, 0.18, 0.3, -0.16);  // into the ridge
  ASSERT_FALSE(e.problems.empty());
  EXPECT_EQ(editor_key(e, 'w'), EditorAction::None);
  EXPECT_NE(e.status.find("press w again"), std::string::npos) << e.status;
  EXPECT_EQ(editor_key(e, 'w'), EditorAction::Save);
  // Another key in between disarms it.
  EXPECT_EQ(editor_key(e, 'w'), EditorAction::None);
  editor_key(e, key::kTab);
  EXPECT_EQ(editor_key(e, 'w'), EditorAction::None);
}

TEST(SceneEditor, RepeatedStepsStayOnTheMillimetreGrid) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  e.selected = 0;
  const double x0 = e.spec.fruits[0].position_m.x();
  for (int i = 0; i < 16; ++i) editor_move(e, 0.01, 0, 0);
  // 0.6 + 16 x 0.01 summed in binary is 0.7600000000000001 without the rounding.
  EXPECT_EQ(e.spec.fruits[0].position_m.x(), std::round((x0 + 0.16) * 1e6) / 1e6);
  EXPECT_EQ(e.spec.fruits[0].position_m.x(), 0.76);
}

TEST(SceneEditor, EditsRandomisationRanges) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  editor_key(e, 'm');
  EXPECT_TRUE(e.ranges_mode);
  editor_key(e, key::kEnter);  // fruit offset x
  EXPECT_TRUE(e.range_editing);
  EXPECT_EQ(e.range_text, "0.05");
  for (int i = 0; i < 4; ++i) editor_key(e, key::kBackspace);
  for (char c : std::string("0.02")) editor_key(e, c);
  editor_key(e, key::kEnter);
  EXPECT_FALSE(e.range_editing);
  EXPECT_DOUBLE_EQ(e.spec.randomisation.fruit_offset_m.x(), 0.02);
  // A negative half-width is refused and leaves the spec as it was.
  editor_key(e, key::kEnter);
  for (int i = 0; i < 4; ++i) editor_key(e, key::kBackspace);
  for (char c : std::string("-1")) editor_key(e, c);
  EXPECT_NE(e.range_error, "");
  editor_key(e, key::kEnter);
  EXPECT_TRUE(e.range_editing);
  EXPECT_DOUBLE_EQ(e.spec.randomisation.fruit_offset_m.x(), 0.02);
  editor_key(e, key::kEscape);
  // The layout range stays ordered.
  sim::RandomisationSpec r;
  EXPECT_NE(range_set(r, 7, "0.5"), "");  // min above max (0.25)
  EXPECT_EQ(range_set(r, 8, "0.5"), "");
  EXPECT_EQ(range_set(r, 7, "0.4"), "");
  EXPECT_DOUBLE_EQ(r.layout_y_min_m, 0.4);
  // The toggle after the numeric ranges.
  for (int i = 0; i < 12; ++i) editor_key(e, key::kDown);
  EXPECT_EQ(e.range_focused, range_count());
  editor_key(e, key::kEnter);
  EXPECT_TRUE(e.spec.randomisation.redraw_layout_y);
  editor_key(e, key::kEscape);
  EXPECT_FALSE(e.ranges_mode);
}

TEST(SceneEditor, ViewsPlaceItemsWhereTheyAre) {
  SceneEditor e = make_scene_editor(small_scene(), "");
  const int w = 60, h = 16;
  const CellGrid top = top_view(e, w, h);
  const Cell base = top_view_cell(e, w, h, e.spec.robot.base_position_m);
  ASSERT_GE(base.col, 0);
  EXPECT_EQ(top.glyph(base.col, base.row), 'B');
  const Cell a = top_view_cell(e, w, h, e.spec.fruits[0].position_m);  // y = -0.1, selected
  const Cell b = top_view_cell(e, w, h, e.spec.fruits[1].position_m);  // y = +0.1
  EXPECT_EQ(top.glyph(a.col, a.row), 'R');
  EXPECT_EQ(top.ink(a.col, a.row), Ink::Selected);
  EXPECT_EQ(top.glyph(b.col, b.row), 'R');
  EXPECT_EQ(top.ink(b.col, b.row), Ink::Ripe);
  EXPECT_LT(b.col, a.col);     // +y is to the left
  EXPECT_EQ(a.row, b.row);     // same x
  EXPECT_LT(a.row, base.row);  // farther from the robot is higher up
  // The ridge's top face, seen from above and from the side.
  const Eigen::Vector3d ridge_top =
      e.spec.ridge.center_m + Eigen::Vector3d(0, -0.45, 0.1);  // clear of the leaf
  const Cell rt = top_view_cell(e, w, h, ridge_top);
  EXPECT_EQ(top.glyph(rt.col, rt.row), '#');
  const CellGrid side = side_view(e, w, h);
  const Cell rs = side_view_cell(e, w, h, e.spec.ridge.center_m);
  EXPECT_EQ(side.glyph(rs.col, rs.row), '#');
  const Cell fs = side_view_cell(e, w, h, e.spec.fruits[1].position_m);
  EXPECT_EQ(side.glyph(fs.col, fs.row), 'R');
  // A fruit with a problem is drawn in the problem ink.
  e.selected = 2;
  editor_move(e, 0, 0, 0);  // keeps the scene; selection on the leaf
  e.spec.fruits[1].position_m = e.spec.ridge.center_m;
  editor_recheck(e);
  const CellGrid top2 = top_view(e, w, h);
  const Cell b2 = top_view_cell(e, w, h, e.spec.fruits[1].position_m);
  EXPECT_EQ(top2.ink(b2.col, b2.row), Ink::Problem);
}

TEST(SceneEditor, SavesTomlThatLoadsBackToTheSameScene) {
  const auto dir = std::filesystem::temp_directory_path() / "fragaria_test_scene_editor";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "robot.urdf")
      << "<robot name=\"stand-in\"/>\n";  // only its existence is checked
  sim::SceneSpec spec = small_scene();
  spec.robot.urdf = "robot.urdf";
  SceneEditor e = make_scene_editor(spec, (dir / "edited.toml").string());
  editor_key(e, 'f');
  editor_key(e, key::kUp);
  editor_key(e, '>');
  editor_key(e, 'L');
  EXPECT_EQ(editor_key(e, 'w'), EditorAction::Save);
  ASSERT_TRUE(editor_save(e)) << e.status;
  EXPECT_FALSE(e.dirty);
  const sim::SceneSpec loaded = sim::load_scene(dir / "edited.toml");
  EXPECT_TRUE(sim::scene_specs_equal(loaded, e.spec));
  EXPECT_NEAR(loaded.fruits[0].position_m.x(), 0.601, 1e-12);
  EXPECT_EQ(loaded.leaves.size(), 2u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::app::tui
