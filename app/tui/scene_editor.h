// The strawberry-layout editor's model: a SceneSpec being edited, the selected item
// (fruits first, then leaves), coarse/fine steps, the randomisation-range fields, undo,
// and the problems check_scene finds, recomputed after every change. Pure update
// functions (key -> new state) and the top/side views as character grids, so that all
// of it is tested without a terminal. Saving goes through sim::save_scene.
#pragma once

#include <string>
#include <vector>

#include "sim/scene_file.h"
#include "sim/scene_spec.h"

namespace fragaria::app::tui {

struct SceneEditor {
  sim::SceneSpec spec;
  std::string file;          // where w saves
  int selected = 0;          // item index: fruits[0..F), then leaves[0..L); -1 when empty
  bool fine = false;         // 1 mm and 1 degree steps instead of 1 cm and 15 degrees
  bool ranges_mode = false;  // editing the randomisation ranges
  int range_focused = 0;
  bool range_editing = false;
  std::string range_text;                   // typed value of the focused range while editing
  std::string range_error;                  // why range_text is not valid
  std::vector<sim::SceneSpec> undo_stack;   // newest last, at most kUndoDepth
  std::vector<sim::SceneProblem> problems;  // check_scene of spec
  bool dirty = false;                       // changed since the last load or save
  std::string status;                       // the last message for the status line
  bool save_armed = false;                  // w pressed once on a layout with problems
  int problem_scroll = 0;                   // lines scrolled down in the problem list (J/K)

  static constexpr std::size_t kUndoDepth = 200;
};

// What the editor asks its host to do after a key.
enum class EditorAction { None, Save, Preview, TrainOnScene };

// An editor over a loaded spec (problems computed).
SceneEditor make_scene_editor(sim::SceneSpec spec, std::string file);

int item_count(const SceneEditor& editor);
bool item_is_fruit(const SceneEditor& editor, int item);
// "fruits[2]" / "leaves[0]": the key path prefix check_scene uses for the item.
std::string item_key(const SceneEditor& editor, int item);
// One line describing the item: kind, position, orientation (yaw, degrees).
std::string item_summary(const SceneEditor& editor, int item);
// Problems whose key path belongs to the item.
std::vector<sim::SceneProblem> item_problems(const SceneEditor& editor, int item);

// Editing operations (each pushes an undo state and re-checks the scene).
void editor_select(SceneEditor& editor, int direction);
void editor_move(SceneEditor& editor, double dx_m, double dy_m, double dz_m);
void editor_rotate(SceneEditor& editor, double yaw_rad);
void editor_add_fruit(SceneEditor& editor, bool ripe);
void editor_add_leaf(SceneEditor& editor);
void editor_delete(SceneEditor& editor);
bool editor_undo(SceneEditor& editor);
void editor_recheck(SceneEditor& editor);
// Saves to editor.file; returns false and sets status on failure.
bool editor_save(SceneEditor& editor);

// The randomisation ranges as editable fields.
int range_count();
std::string range_label(int index);
std::string range_value(const sim::RandomisationSpec& r, int index);
// Parses and stores; returns "" or why the text is not valid (the spec is unchanged then).
std::string range_set(sim::RandomisationSpec& r, int index, const std::string& text);

// One key: movement, selection, add/delete, undo, ranges; returns what the host must do.
EditorAction editor_key(SceneEditor& editor, int key);

// Character views of the layout. Glyphs: '#' ridge (':' its flanks seen from above), '.' reach of
// the arm, 'B' arm base, 'R' ripe fruit, 'u' unripe fruit, '~' leaf, '+' axis origin. Each cell
// also carries an ink for colouring.
enum class Ink : unsigned char { None, Ridge, Reach, Base, Ripe, Unripe, Leaf, Selected, Problem };
struct CellGrid {
  int width = 0, height = 0;
  std::vector<char> glyphs;  // row-major
  std::vector<Ink> inks;
  char glyph(int col, int row) const { return glyphs[row * width + col]; }
  Ink ink(int col, int row) const { return inks[row * width + col]; }
  std::string row_text(int row) const { return std::string(&glyphs[row * width], width); }
};
// Seen from above: screen up = +x (away from the robot), screen right = -y.
CellGrid top_view(const SceneEditor& editor, int width, int height);
// Seen from the side: screen right = +x, screen up = +z.
CellGrid side_view(const SceneEditor& editor, int width, int height);
// Where a world point lands in a view of that size ({-1,-1} outside); for tests and cursors.
struct Cell {
  int col = -1, row = -1;
};
Cell top_view_cell(const SceneEditor& editor, int width, int height, const Eigen::Vector3d& p);
Cell side_view_cell(const SceneEditor& editor, int width, int height, const Eigen::Vector3d& p);

}  // namespace fragaria::app::tui
