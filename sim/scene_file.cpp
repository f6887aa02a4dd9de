// Scene files: TOML <-> SceneSpec, and the semantic check. The parser reads every key it
// knows with its expected type, collects a problem for each one that is wrong (and for every
// key it does not know) instead of stopping at the first, and throws them all at the end.
#include "sim/scene_file.h"

#include "sim/input/settings.h"
#include "sim/input/text_file.h"
#include "sim/mesh_file.h"
#include "sim/robot_model.h"
#include "sim/scene_geometry_check.h"
#include "sim/scene_text.h"

#include <toml++/toml.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <system_error>
#include <variant>

namespace fragaria::sim {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Formatting of values, for messages and for writing scene files.

std::string format_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(c));
          out += esc;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// A value as it would be written in the file (floats in their shortest exact form).
std::string format_node(const toml::node& node) {
  std::string s;
  if (auto f = node.as_floating_point()) {
    s = format_double(f->get());
  } else if (auto i = node.as_integer()) {
    s = std::to_string(i->get());
  } else if (auto b = node.as_boolean()) {
    s = b->get() ? "true" : "false";
  } else if (auto str = node.as_string()) {
    s = format_string(str->get());
  } else if (auto a = node.as_array()) {
    s = "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) s += ", ";
      s += format_node((*a)[k]);
    }
    s += "]";
  } else if (auto t = node.as_table()) {
    s = "{";
    bool first = true;
    for (auto&& [key, value] : *t) {
      s += first ? " " : ", ";
      first = false;
      s += std::string(key.str()) + " = " + format_node(value);
    }
    s += first ? "}" : " }";
  } else {
    std::ostringstream os;
    node.visit([&](const auto& n) { os << n; });
    s = os.str();
  }
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

const char* type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

// ---------------------------------------------------------------------------------------
// Reading.

class Parser;

// Reads the keys of one table; every key read is known, the rest are reported by finish().
class TableReader {
 public:
  TableReader(Parser& parser, const toml::table& table, std::string path)
      : parser_(parser), table_(table), path_(std::move(path)) {}

  void number(const char* key, double& out);
  void integer(const char* key, int& out);
  void boolean(const char* key, bool& out);
  void string(const char* key, std::string& out);
  void vec3(const char* key, Eigen::Vector3d& out);
  void quaternion(const char* key, Eigen::Quaterniond& out);
  void number_list(const char* key, std::vector<double>& out);
  void vec3_list(const char* key, std::vector<Eigen::Vector3d>& out);
  // A sub-table (or inline table); nullptr if absent or (reported) not a table.
  const toml::table* table(const char* key);
  const toml::array* array_of_tables(const char* key);
  // A key whose value the caller checks itself.
  const toml::node* raw(const char* key) { return get(key); }
  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  void finish();

 private:
  const toml::node* get(const char* key);
  void wrong_type(const char* key, const toml::node& node, const char* expected);

  Parser& parser_;
  const toml::table& table_;
  std::string path_;
  std::set<std::string> known_;
};

class Parser {
 public:
  Parser(std::string file_label, fs::path base_dir, std::string_view text)
      : file_(std::move(file_label)), base_dir_(std::move(base_dir)), text_(text) {}

  // `keeps_spec`: the spec is still complete (a file that does not exist, a task setting
  // refused and left at its default), so the semantic check still runs.
  void problem(std::string key_path, std::string value, std::string message,
               bool keeps_spec = false) {
    const auto at = lines_.find(key_path);
    const int line = at == lines_.end() ? 0 : at->second;
    problems_.push_back({file_, std::move(key_path), std::move(value), std::move(message), line});
    only_missing_files_ = only_missing_files_ && keeps_spec;
  }
  void note_line(const std::string& key_path, int line) { lines_[key_path] = line; }
  const std::map<std::string, int>& lines() const { return lines_; }
  // Whether every problem so far is a file that does not exist (the spec is then complete).
  bool only_missing_files() const { return only_missing_files_; }
  const std::string& file() const { return file_; }
  std::vector<SceneProblem>& problems() { return problems_; }

  // A file named by the scene must exist (relative paths from the scene's directory).
  void require_file(const std::string& key_path, const std::string& path) {
    if (path.empty()) {
      problem(key_path, "\"\"", "expected the path of a file");
      return;
    }
    const fs::path resolved = fs::path(path).is_absolute() ? fs::path(path) : base_dir_ / path;
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) {
      problem(key_path, format_string(path), "file not found: " + resolved.string(), true);
    }
  }

  SceneSpec parse(const toml::table& root);

 private:
  void read_mesh(TableReader& parent, const char* key, std::optional<MeshRef>& out);
  void read_task_sections(TableReader& top, SceneSpec& spec);

  std::string file_;
  fs::path base_dir_;
  std::string_view text_;
  std::vector<SceneProblem> problems_;
  std::map<std::string, int> lines_;  // key path -> line, of every key read
  bool only_missing_files_ = true;
};

const toml::node* TableReader::get(const char* key) {
  known_.insert(key);
  const toml::node* n = table_.get(key);
  if (n) parser_.note_line(key_path(key), static_cast<int>(n->source().begin.line));
  return n;
}

void TableReader::wrong_type(const char* key, const toml::node& node, const char* expected) {
  parser_.problem(key_path(key), format_node(node),
                  std::string("expected ") + expected + ", got " + type_name(node));
}

void TableReader::number(const char* key, double& out) {
  const toml::node* n = get(key);
  if (!n) return;
  if (auto f = n->as_floating_point())
    out = f->get();
  else if (auto i = n->as_integer())
    out = static_cast<double>(i->get());
  else
    wrong_type(key, *n, "a number");
}

void TableReader::integer(const char* key, int& out) {
  const toml::node* n = get(key);
  if (!n) return;
  if (auto i = n->as_integer()) {
    if (i->get() < std::numeric_limits<int>::min() || i->get() > std::numeric_limits<int>::max()) {
      parser_.problem(key_path(key), format_node(*n), "integer out of range");
    } else {
      out = static_cast<int>(i->get());
    }
  } else {
    wrong_type(key, *n, "an integer");
  }
}

void TableReader::boolean(const char* key, bool& out) {
  const toml::node* n = get(key);
  if (!n) return;
  if (auto b = n->as_boolean())
    out = b->get();
  else
    wrong_type(key, *n, "true or false");
}

void TableReader::string(const char* key, std::string& out) {
  const toml::node* n = get(key);
  if (!n) return;
  if (auto s = n->as_string())
    out = s->get();
  else
    wrong_type(key, *n, "a string");
}

namespace {
// The numbers of an array of exactly `count` numbers, or nullopt.
std::optional<std::vector<double>> numbers_of(const toml::node& n, std::size_t count) {
  const toml::array* a = n.as_array();
  if (!a || (count != 0 && a->size() != count)) return std::nullopt;
  std::vector<double> v;
  for (const toml::node& e : *a) {
    if (auto f = e.as_floating_point())
      v.push_back(f->get());
    else if (auto i = e.as_integer())
      v.push_back(static_cast<double>(i->get()));
    else
      return std::nullopt;
  }
  return v;
}
}  // namespace

void TableReader::vec3(const char* key, Eigen::Vector3d& out) {
  const toml::node* n = get(key);
  if (!n) return;
  if (auto v = numbers_of(*n, 3))
    out = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
  else
    wrong_type(key, *n, "an array of 3 numbers [x, y, z]");
}

void TableReader::quaternion(const char* key, Eigen::Quaterniond& out) {
  const toml::node* n = get(key);
  if (!n) return;
  // Written w first, as Eigen's constructor takes it.
  if (auto v = numbers_of(*n, 4))
    out = Eigen::Quaterniond((*v)[0], (*v)[1], (*v)[2], (*v)[3]);
  else
    wrong_type(key, *n, "an array of 4 numbers [w, x, y, z]");
}

void TableReader::number_list(const char* key, std::vector<double>& out) {
  const toml::node* n = get(key);
  if (!n) return;
  if (auto v = numbers_of(*n, 0))
    out = *v;
  else
    wrong_type(key, *n, "an array of numbers");
}

void TableReader::vec3_list(const char* key, std::vector<Eigen::Vector3d>& out) {
  const toml::node* n = get(key);
  if (!n) return;
  const toml::array* a = n->as_array();
  std::vector<Eigen::Vector3d> points;
  bool ok = a != nullptr;
  for (std::size_t k = 0; ok && k < a->size(); ++k) {
    const auto v = numbers_of((*a)[k], 3);
    ok = v.has_value();
    if (ok) points.emplace_back((*v)[0], (*v)[1], (*v)[2]);
  }
  if (ok)
    out = std::move(points);
  else
    wrong_type(key, *n, "an array of points [[x, y, z], ...]");
}

const toml::table* TableReader::table(const char* key) {
  const toml::node* n = get(key);
  if (!n) return nullptr;
  if (auto t = n->as_table()) return t;
  wrong_type(key, *n, "a table");
  return nullptr;
}

const toml::array* TableReader::array_of_tables(const char* key) {
  const toml::node* n = get(key);
  if (!n) return nullptr;
  if (auto a = n->as_array()) {
    if (a->empty() || a->is_array_of_tables()) return a;
  }
  const std::string expected = "an array of tables ([[" + std::string(key) + "]])";
  wrong_type(key, *n, expected.c_str());
  return nullptr;
}

void TableReader::finish() {
  for (auto&& [key, node] : table_) {
    const std::string k(key.str());
    if (!known_.count(k)) {
      parser_.note_line(key_path(k), static_cast<int>(node.source().begin.line));
      std::string expected;
      for (const auto& known : known_) {
        if (!expected.empty()) expected += ", ";
        expected += known;
      }
      parser_.problem(key_path(k), format_node(node), "unknown key (known here: " + expected + ")");
    }
  }
}

void Parser::read_mesh(TableReader& parent, const char* key, std::optional<MeshRef>& out) {
  const toml::table* t = parent.table(key);
  if (!t) return;
  const std::string path = parent.key_path(key);
  TableReader r(*this, *t, path);
  MeshRef mesh;
  const toml::node* p = r.raw("path");
  if (!p) {
    problem(path + ".path", "", "missing: the mesh file's path");
  } else if (auto s = p->as_string()) {
    mesh.path = s->get();
    require_file(path + ".path", mesh.path);
  } else {
    problem(path + ".path", format_node(*p),
            std::string("expected a string, got ") + type_name(*p));
  }
  r.vec3("scale", mesh.scale);
  r.vec3("origin_m", mesh.origin_m);
  r.quaternion("orientation", mesh.orientation);
  std::string units = "file";
  r.string("units", units);
  if (auto u = mesh_units_from(units)) {
    mesh.units = *u;
  } else {
    problem(path + ".units", format_string(units), "expected \"file\", \"m\", \"cm\" or \"mm\"");
  }
  std::string up = "file";
  r.string("up_axis", up);
  if (auto a = mesh_up_from(up)) {
    mesh.up = *a;
  } else {
    problem(path + ".up_axis", format_string(up),
            "expected \"file\", \"x\", \"y\", \"z\", \"-x\", \"-y\" or \"-z\"");
  }
  if (r.raw("colour")) {
    Eigen::Vector3d colour = Eigen::Vector3d::Constant(-1.0);
    r.vec3("colour", colour);
    if (colour.minCoeff() >= 0.0 && colour.maxCoeff() <= 1.0) {
      mesh.colour = colour;
    } else if (colour != Eigen::Vector3d::Constant(-1.0)) {
      problem(path + ".colour", format_vec(colour), "expected [r, g, b], each in [0, 1]");
    }
  }
  r.finish();
  out = mesh;
}

// [reward] and [grasp]: read through the settings' one validator (sim/input/settings.h), the
// same that reads them in a configuration, so a value refused there is refused here with the
// same message. A refused value keeps its default and does not stop the scene's own check.
void Parser::read_task_sections(TableReader& top, SceneSpec& spec) {
  top.raw(kRewardSection);
  top.raw(kGraspSection);
  input::Settings settings;
  settings.section(kRewardSection, spec.reward);
  settings.section(kGraspSection, spec.grasp);
  for (const auto& p :
       settings.load_toml_sections(text_, file_, {kRewardSection, kGraspSection})) {
    note_line(p.key, p.line);
    problem(p.key, p.value, p.expected, true);
  }
}

SceneSpec Parser::parse(const toml::table& root) {
  SceneSpec spec;
  spec.source_path = file_;
  TableReader top(*this, root, "");
  top.string("name", spec.name);

  if (const toml::table* t = top.table("physics")) {
    TableReader r(*this, *t, "physics");
    r.number("timestep_s", spec.physics.timestep_s);
    r.integer("substeps_per_action", spec.physics.substeps_per_action);
    r.vec3("gravity_mps2", spec.physics.gravity_mps2);
    r.finish();
  }
  if (const toml::table* t = top.table("robot")) {
    TableReader r(*this, *t, "robot");
    r.string("urdf", spec.robot.urdf);
    r.vec3("base_position_m", spec.robot.base_position_m);
    r.quaternion("base_orientation", spec.robot.base_orientation);
    r.number_list("home_joints", spec.robot.home_joints);
    r.number("home_finger_opening_m", spec.robot.home_finger_opening_m);
    r.vec3("finger_point_m", spec.robot.finger_point_m);
    r.boolean("self_collision", spec.robot.self_collision);
    r.number("servo_gain_per_s", spec.robot.servo_gain_per_s);
    r.boolean("servo_velocity_limited", spec.robot.servo_velocity_limited);
    r.number("servo_torque_nm", spec.robot.servo_torque_nm);
    r.finish();
  }
  require_file("robot.urdf", spec.robot.urdf);
  if (const toml::table* t = top.table("floor")) {
    TableReader r(*this, *t, "floor");
    r.boolean("enabled", spec.floor.enabled);
    r.number("height_m", spec.floor.height_m);
    read_mesh(r, "mesh", spec.floor.mesh);
    r.finish();
  }
  if (const toml::table* t = top.table("ridge")) {
    TableReader r(*this, *t, "ridge");
    r.boolean("enabled", spec.ridge.enabled);
    r.vec3("center_m", spec.ridge.center_m);
    r.quaternion("orientation", spec.ridge.orientation);
    r.number("length_m", spec.ridge.length_m);
    r.number("bottom_width_m", spec.ridge.bottom_width_m);
    r.number("top_width_m", spec.ridge.top_width_m);
    r.number("height_m", spec.ridge.height_m);
    read_mesh(r, "mesh", spec.ridge.mesh);
    r.finish();
  }
  if (const toml::array* fruits = top.array_of_tables("fruits")) {
    for (std::size_t i = 0; i < fruits->size(); ++i) {
      const std::string path = "fruits[" + std::to_string(i) + "]";
      TableReader r(*this, *(*fruits)[i].as_table(), path);
      FruitSpec f;
      r.boolean("ripe", f.ripe);
      r.vec3("position_m", f.position_m);
      r.quaternion("orientation", f.orientation);
      r.number("diameter_m", f.diameter_m);
      r.number("length_m", f.length_m);
      r.number("mass_kg", f.mass_kg);
      r.number("stalk_length_m", f.stalk_length_m);
      r.number("stalk_radius_m", f.stalk_radius_m);
      std::string attachment = "fixed";
      r.string("stalk_attachment", attachment);
      if (attachment == "fixed") {
        f.stalk_attachment = StalkAttachment::Fixed;
      } else if (attachment == "pendulum") {
        f.stalk_attachment = StalkAttachment::Pendulum;
      } else {
        problem(path + ".stalk_attachment", format_string(attachment),
                "expected \"fixed\" or \"pendulum\"");
      }
      r.vec3_list("stalk_path_m", f.stalk_path_m);
      read_mesh(r, "stalk_mesh", f.stalk_mesh);
      r.vec3("target_offset_m", f.target_offset_m);
      read_mesh(r, "mesh", f.mesh);
      r.finish();
      spec.fruits.push_back(f);
    }
  }
  if (const toml::array* leaves = top.array_of_tables("leaves")) {
    for (std::size_t i = 0; i < leaves->size(); ++i) {
      const std::string path = "leaves[" + std::to_string(i) + "]";
      TableReader r(*this, *(*leaves)[i].as_table(), path);
      LeafSpec l;
      r.vec3("position_m", l.position_m);
      r.quaternion("orientation", l.orientation);
      r.number("length_m", l.length_m);
      r.number("width_m", l.width_m);
      r.number("thickness_m", l.thickness_m);
      r.boolean("rigid", l.rigid);
      read_mesh(r, "mesh", l.mesh);
      r.finish();
      spec.leaves.push_back(l);
    }
  }
  if (const toml::array* boxes = top.array_of_tables("boxes")) {
    for (std::size_t i = 0; i < boxes->size(); ++i) {
      TableReader r(*this, *(*boxes)[i].as_table(), "boxes[" + std::to_string(i) + "]");
      BoxSpec b;
      r.vec3("position_m", b.position_m);
      r.quaternion("orientation", b.orientation);
      r.vec3("size_m", b.size_m);
      r.finish();
      spec.boxes.push_back(b);
    }
  }
  if (const toml::table* t = top.table("randomisation")) {
    TableReader r(*this, *t, "randomisation");
    RandomisationSpec& z = spec.randomisation;
    r.vec3("fruit_offset_m", z.fruit_offset_m);
    r.number("fruit_tilt_rad", z.fruit_tilt_rad);
    r.vec3("leaf_offset_m", z.leaf_offset_m);
    r.number("layout_y_min_m", z.layout_y_min_m);
    r.number("layout_y_max_m", z.layout_y_max_m);
    r.boolean("redraw_layout_y", z.redraw_layout_y);
    r.boolean("layout_per_run", z.layout_per_run);
    r.boolean("layout_keep_apart", z.layout_keep_apart);
    r.boolean("layout_sorted", z.layout_sorted);
    r.boolean("offset_keep_apart", z.offset_keep_apart);
    r.boolean("unripe_shared_offset", z.unripe_shared_offset);
    r.boolean("reset_orientation", z.reset_orientation);
    r.finish();
  }
  read_task_sections(top, spec);
  top.finish();
  return spec;
}

// ---------------------------------------------------------------------------------------
// Checking.

constexpr double kUnitQuaternionTolerance = 1e-6;

// The Panda's joint limits as the paper's simulation model had them (franka-panda.md).
constexpr std::array<double, 7> kJointLower{-2.9671, -1.8326, -2.9671, -3.1416,
                                            -2.9671, -0.0873, -2.9671};
constexpr std::array<double, 7> kJointUpper{2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671};

class Checker {
 public:
  Checker(const SceneSpec& spec, const std::map<std::string, int>* lines)
      : spec_(spec), lines_(lines) {}

  void problem(std::string key, std::string value, std::string message) {
    int line = 0;
    if (lines_) {
      // The key itself, or the nearest enclosing table that was written (fruits[2]).
      for (std::string k = key; !k.empty();) {
        if (auto at = lines_->find(k); at != lines_->end()) {
          line = at->second;
          break;
        }
        const auto cut = k.find_last_of(".[");
        k = cut == std::string::npos ? std::string() : k.substr(0, cut);
      }
    }
    problems_.push_back(
        {spec_.source_path, std::move(key), std::move(value), std::move(message), line});
  }
  // A size > 0, and at most `most` (default 100: metres, kilograms, newtons, seconds; far
  // above anything in a strawberry bed, so that only a typing slip such as 1e308 is refused,
  // which the physics would otherwise turn into NaN).
  void positive(const std::string& key, double v, double most = 100.0) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      problem(key, format_double(v), "expected a size > 0");
    } else if (v > most) {
      problem(key, format_double(v), "expected at most " + format_short(most));
    }
  }
  void non_negative(const std::string& key, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) problem(key, format_double(v), "expected a value >= 0");
  }
  void finite(const std::string& key, const Eigen::Vector3d& v) {
    if (!v.allFinite()) problem(key, format_vec(v), "expected finite numbers");
  }
  void non_negative(const std::string& key, const Eigen::Vector3d& v) {
    if (!(v.minCoeff() >= 0.0) || !v.allFinite()) {
      problem(key, format_vec(v), "expected ranges >= 0 on every axis");
    }
  }
  void unit(const std::string& key, const Eigen::Quaterniond& q) {
    const double norm = q.coeffs().norm();
    if (!(std::abs(norm - 1.0) <= kUnitQuaternionTolerance)) {
      problem(key, format_quat(q),
              "expected a unit quaternion [w, x, y, z] (its norm is " + format_short(norm) + ")");
    }
  }
  void mesh(const std::string& key, const std::optional<MeshRef>& m) {
    if (!m) return;
    if (!m->scale.allFinite() || (m->scale.array() == 0.0).any()) {
      problem(key + ".scale", format_vec(m->scale), "expected non-zero finite scales");
    }
    finite(key + ".origin_m", m->origin_m);
    unit(key + ".orientation", m->orientation);
  }

  std::vector<SceneProblem> run();
  // The problems added from outside (see scene_file_problems), without running the checks.
  std::vector<SceneProblem> run_files_only() { return std::move(problems_); }

 private:
  const SceneSpec& spec_;
  const std::map<std::string, int>* lines_;
  std::vector<SceneProblem> problems_;
};

std::vector<SceneProblem> Checker::run() {
  const PhysicsSpec& ph = spec_.physics;
  positive("physics.timestep_s", ph.timestep_s, 1.0);
  if (ph.substeps_per_action < 1) {
    problem("physics.substeps_per_action", std::to_string(ph.substeps_per_action),
            "expected at least 1 physics step per action");
  }
  finite("physics.gravity_mps2", ph.gravity_mps2);
  if (ph.gravity_mps2.allFinite() && ph.gravity_mps2.norm() > 100.0) {
    problem("physics.gravity_mps2", format_vec(ph.gravity_mps2),
            "expected a gravity of at most 100 m/s^2 (its size is " +
                format_short(ph.gravity_mps2.norm()) + ")");
  }

  const RobotSpec& rb = spec_.robot;
  finite("robot.base_position_m", rb.base_position_m);
  unit("robot.base_orientation", rb.base_orientation);
  if (rb.home_joints.size() != kJointLower.size()) {
    problem("robot.home_joints", std::to_string(rb.home_joints.size()) + " values",
            "expected 7 joint angles (the Panda's arm joints)");
  } else {
    for (std::size_t j = 0; j < rb.home_joints.size(); ++j) {
      const double q = rb.home_joints[j];
      if (!(q >= kJointLower[j] && q <= kJointUpper[j])) {
        problem("robot.home_joints[" + std::to_string(j) + "]", format_double(q),
                "outside joint " + std::to_string(j + 1) + "'s limits [" +
                    format_double(kJointLower[j]) + ", " + format_double(kJointUpper[j]) + "]");
      }
    }
  }
  if (!(rb.home_finger_opening_m >= 0.0 && rb.home_finger_opening_m <= 0.04)) {
    problem("robot.home_finger_opening_m", format_double(rb.home_finger_opening_m),
            "expected a finger opening in [0, 0.04] m");
  }
  finite("robot.finger_point_m", rb.finger_point_m);
  if (rb.finger_point_m.allFinite() && rb.finger_point_m.norm() > 0.2) {
    problem("robot.finger_point_m", format_vec(rb.finger_point_m),
            "expected a point within 0.2 m of the finger's frame");
  }
  positive("robot.servo_gain_per_s", rb.servo_gain_per_s, 10000.0);
  if (!(rb.servo_torque_nm >= 0.0 && rb.servo_torque_nm <= 10000.0)) {
    problem("robot.servo_torque_nm", format_double(rb.servo_torque_nm),
            "expected a torque in [0, 10000] N m (0: the URDF's effort limits)");
  }
  if (!std::isfinite(spec_.floor.height_m)) {
    problem("floor.height_m", format_double(spec_.floor.height_m), "expected a finite height");
  }

  const RidgeSpec& rg = spec_.ridge;
  finite("ridge.center_m", rg.center_m);
  unit("ridge.orientation", rg.orientation);
  positive("ridge.length_m", rg.length_m);
  positive("ridge.bottom_width_m", rg.bottom_width_m);
  positive("ridge.top_width_m", rg.top_width_m);
  positive("ridge.height_m", rg.height_m);
  mesh("ridge.mesh", rg.mesh);
  mesh("floor.mesh", spec_.floor.mesh);

  const RandomisationSpec& rz = spec_.randomisation;
  non_negative("randomisation.fruit_offset_m", rz.fruit_offset_m);
  non_negative("randomisation.leaf_offset_m", rz.leaf_offset_m);
  if (!(rz.fruit_tilt_rad >= 0.0 && rz.fruit_tilt_rad <= std::numbers::pi)) {
    problem("randomisation.fruit_tilt_rad", format_double(rz.fruit_tilt_rad),
            "expected a tilt range in [0, pi]");
  }
  if (!(rz.layout_y_min_m <= rz.layout_y_max_m)) {
    problem("randomisation.layout_y_max_m", format_double(rz.layout_y_max_m),
            "expected layout_y_max_m >= layout_y_min_m (" + format_double(rz.layout_y_min_m) + ")");
  }
  if (rz.layout_per_run && rz.redraw_layout_y) {
    problem("randomisation.layout_per_run", "true",
            "expected at most one of layout_per_run and redraw_layout_y (once per run, or at "
            "every reset)");
  }

  if (spec_.ripe_count() == 0) {
    problem("fruits", std::to_string(spec_.fruits.size()) + " fruit",
            "expected at least one ripe fruit (the picking targets)");
  }
  for (std::size_t i = 0; i < spec_.fruits.size(); ++i) {
    const FruitSpec& f = spec_.fruits[i];
    const std::string key = "fruits[" + std::to_string(i) + "]";
    finite(key + ".position_m", f.position_m);
    unit(key + ".orientation", f.orientation);
    positive(key + ".diameter_m", f.diameter_m);
    positive(key + ".length_m", f.length_m);
    positive(key + ".mass_kg", f.mass_kg);
    positive(key + ".stalk_length_m", f.stalk_length_m);
    positive(key + ".stalk_radius_m", f.stalk_radius_m);
    if (!f.stalk_path_m.empty()) {
      if (f.stalk_path_m.size() < 2) {
        problem(key + ".stalk_path_m", std::to_string(f.stalk_path_m.size()) + " point",
                "expected at least 2 points");
      }
      if (f.stalk_attachment != StalkAttachment::Fixed) {
        problem(key + ".stalk_path_m", std::to_string(f.stalk_path_m.size()) + " points",
                "a stalk path needs stalk_attachment = \"fixed\"");
      }
      for (std::size_t k = 0; k < f.stalk_path_m.size(); ++k) {
        const std::string at = key + ".stalk_path_m[" + std::to_string(k) + "]";
        finite(at, f.stalk_path_m[k]);
        if (f.stalk_path_m[k].allFinite() && f.stalk_path_m[k].norm() > 2.0)
          problem(at, format_vec(f.stalk_path_m[k]), "expected a point within 2 m of the fruit");
      }
    }
    finite(key + ".target_offset_m", f.target_offset_m);
    if (f.target_offset_m.allFinite() && f.target_offset_m.norm() > 2.0) {
      problem(key + ".target_offset_m", format_vec(f.target_offset_m),
              "expected a target point within 2 m of the fruit");
    }
    mesh(key + ".mesh", f.mesh);
    mesh(key + ".stalk_mesh", f.stalk_mesh);
    if (f.stalk_mesh && !f.stalk_path_m.empty()) {
      problem(key + ".stalk_mesh", format_string(f.stalk_mesh->path),
              "expected at most one of stalk_mesh and stalk_path_m");
    }
  }
  // The bodies as placed (those with mesh files are measured by scene_file_problems).
  for (auto& g : geometry_problems(spec_, nullptr))
    problem(std::move(g.key_path), std::move(g.value), std::move(g.message));
  for (std::size_t i = 0; i < spec_.leaves.size(); ++i) {
    const LeafSpec& l = spec_.leaves[i];
    const std::string key = "leaves[" + std::to_string(i) + "]";
    finite(key + ".position_m", l.position_m);
    unit(key + ".orientation", l.orientation);
    positive(key + ".length_m", l.length_m);
    positive(key + ".width_m", l.width_m);
    positive(key + ".thickness_m", l.thickness_m);
    mesh(key + ".mesh", l.mesh);
  }
  for (std::size_t i = 0; i < spec_.boxes.size(); ++i) {
    const BoxSpec& b = spec_.boxes[i];
    const std::string key = "boxes[" + std::to_string(i) + "]";
    finite(key + ".position_m", b.position_m);
    unit(key + ".orientation", b.orientation);
    for (int k = 0; k < 3; ++k) positive(key + ".size_m", b.size_m[k]);
  }

  // Task parameters: each within its declared range (the settings' one validator).
  for (const auto& p : input::section_problems(kRewardSection, spec_.reward)) {
    problem(p.key, p.value, p.expected);
  }
  for (const auto& p : input::section_problems(kGraspSection, spec_.grasp)) {
    problem(p.key, p.value, p.expected);
  }
  return std::move(problems_);
}

// ---------------------------------------------------------------------------------------
// Writing.

class Writer {
 public:
  void line(const std::string& key, const std::string& value) {
    out_ << key << " = " << value << '\n';
  }
  void number(const std::string& key, double v) { line(key, format_double(v)); }
  void integer(const std::string& key, int v) { line(key, std::to_string(v)); }
  void boolean(const std::string& key, bool v) { line(key, v ? "true" : "false"); }
  void string(const std::string& key, const std::string& v) { line(key, format_string(v)); }
  void vec3(const std::string& key, const Eigen::Vector3d& v) { line(key, format_vec(v)); }
  void quaternion(const std::string& key, const Eigen::Quaterniond& q) {
    line(key, format_quat(q));
  }
  void mesh(const std::optional<MeshRef>& m, const char* key = "mesh") {
    if (!m) return;
    std::string t = "{ path = " + format_string(m->path) + ", scale = " + format_vec(m->scale) +
                    ", origin_m = " + format_vec(m->origin_m) +
                    ", orientation = " + format_quat(m->orientation) + ", units = \"" +
                    mesh_units_name(m->units) + "\", up_axis = \"" + mesh_up_name(m->up) + "\"";
    if (m->colour) t += ", colour = " + format_vec(*m->colour);
    line(key, t + " }");
  }
  void raw(const std::string& text) { out_ << text; }
  template <class Params>
  void params(const char* section, const Params& p) {
    out_ << "\n" << input::section_toml(section, p);
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

bool same(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.coeffs() == b.coeffs();
}
bool same(const std::optional<MeshRef>& a, const std::optional<MeshRef>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->path == b->path && a->scale == b->scale && a->origin_m == b->origin_m &&
         same(a->orientation, b->orientation) && a->units == b->units && a->up == b->up &&
         a->colour == b->colour;
}

}  // namespace

// ---------------------------------------------------------------------------------------

std::string SceneProblem::to_string() const {
  std::string s = file.empty() ? std::string("<scene>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!key_path.empty()) {
    s += ": " + key_path;
    if (!value.empty()) s += " = " + value;
  }
  return s + ": " + message;
}

namespace {
std::string join_problems(const std::vector<SceneProblem>& problems) {
  std::string s;
  for (const auto& p : problems) {
    if (!s.empty()) s += '\n';
    s += p.to_string();
  }
  return s.empty() ? std::string("bad scene") : s;
}
}  // namespace

SceneFileError::SceneFileError(std::vector<SceneProblem> problems)
    : InputError(join_problems(problems)), problems_(std::move(problems)) {}

namespace {

// Parsing and (when the spec is complete) checking, with every problem collected.
struct ParseOutcome {
  SceneSpec spec;
  std::vector<SceneProblem> problems;
  bool complete = false;  // the spec holds everything the file says (check it)
  std::map<std::string, int> lines;
};

ParseOutcome parse_collecting(std::string_view toml_text, const fs::path& file) {
  ParseOutcome out;
  const std::string label = file.string();
  if (const auto at = input::non_ascii_outside_strings(toml_text)) {
    out.problems.push_back(
        {label + ":" + std::to_string(at->line) + ":" + std::to_string(at->column), "", "",
         std::string("TOML syntax: ") + input::kNonAsciiMessage});
    return out;
  }
  toml::table root;
  try {
    root = toml::parse(toml_text, label);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    out.problems.push_back(
        {label + ":" + std::to_string(where.line) + ":" + std::to_string(where.column), "", "",
         "TOML syntax: " + std::string(e.description())});
    return out;
  }
  fs::path base = file.parent_path();
  if (base.empty()) base = ".";
  Parser parser(label, base, toml_text);
  out.spec = parser.parse(root);
  out.problems = std::move(parser.problems());
  out.complete = parser.only_missing_files();
  out.lines = parser.lines();
  return out;
}

ParseOutcome read_collecting(const fs::path& file) {
  std::string text;
  try {
    text = input::read_input_file(file, "scene file");
  } catch (const InputError& e) {
    ParseOutcome out;
    std::string reason = e.what();
    const std::string prefix = file.string() + ": ";
    if (reason.rfind(prefix, 0) == 0) reason.erase(0, prefix.size());
    out.problems.push_back({file.string(), "", "", reason});
    return out;
  }
  return parse_collecting(text, file);
}

// Problems in the order of the file; those without a line (whole-spec ones) last.
void sort_by_line(std::vector<SceneProblem>& problems) {
  std::stable_sort(problems.begin(), problems.end(), [](const auto& a, const auto& b) {
    const int la = a.line > 0 ? a.line : std::numeric_limits<int>::max();
    const int lb = b.line > 0 ? b.line : std::numeric_limits<int>::max();
    return la < lb;
  });
}

std::vector<SceneProblem> all_problems(ParseOutcome& outcome) {
  std::vector<SceneProblem> problems = std::move(outcome.problems);
  if (outcome.complete) {
    std::vector<SceneProblem> checked = Checker(outcome.spec, &outcome.lines).run();
    problems.insert(problems.end(), checked.begin(), checked.end());
  }
  sort_by_line(problems);
  return problems;
}

}  // namespace

SceneSpec parse_scene(std::string_view toml_text, const std::filesystem::path& file) {
  ParseOutcome outcome = parse_collecting(toml_text, file);
  if (!outcome.problems.empty()) throw SceneFileError(std::move(outcome.problems));
  return std::move(outcome.spec);
}

SceneSpec load_scene(const std::filesystem::path& file) {
  ParseOutcome outcome = read_collecting(file);
  std::vector<SceneProblem> problems = all_problems(outcome);
  if (!problems.empty()) throw SceneFileError(std::move(problems));
  return std::move(outcome.spec);
}

std::vector<SceneProblem> scene_file_problems(const std::filesystem::path& file) {
  ParseOutcome outcome = read_collecting(file);
  std::vector<SceneProblem> problems = all_problems(outcome);
  if (!problems.empty()) return problems;
  // The scene is sound; now read the files it names, as building the world will.
  Checker files(outcome.spec, &outcome.lines);
  const SceneSpec& spec = outcome.spec;
  const fs::path dir = fs::path(spec.source_path).parent_path();
  auto attempt = [&](const std::string& key, const std::string& value, auto&& load) {
    try {
      load();
    } catch (const std::exception& e) {
      files.problem(key, format_string(value), e.what());
    }
  };
  const fs::path urdf =
      fs::path(spec.robot.urdf).is_absolute() ? fs::path(spec.robot.urdf) : dir / spec.robot.urdf;
  attempt("robot.urdf", spec.robot.urdf, [&] { load_urdf(urdf.string()); });
  MeshCache meshes(dir);
  bool meshes_read = true;
  auto mesh = [&](const std::string& key, const std::optional<MeshRef>& m) {
    if (!m) return;
    bool ok = false;
    attempt(key + ".path", m->path, [&] {
      meshes.get(*m);
      ok = true;
    });
    meshes_read = meshes_read && ok;
  };
  mesh("floor.mesh", spec.floor.mesh);
  mesh("ridge.mesh", spec.ridge.mesh);
  for (std::size_t i = 0; i < spec.fruits.size(); ++i) {
    mesh("fruits[" + std::to_string(i) + "].mesh", spec.fruits[i].mesh);
    mesh("fruits[" + std::to_string(i) + "].stalk_mesh", spec.fruits[i].stalk_mesh);
  }
  for (std::size_t i = 0; i < spec.leaves.size(); ++i)
    mesh("leaves[" + std::to_string(i) + "].mesh", spec.leaves[i].mesh);
  // The meshes as loaded, placed: the checks of their real geometry.
  if (meshes_read) {
    for (auto& g : geometry_problems(spec, &meshes))
      files.problem(std::move(g.key_path), std::move(g.value), std::move(g.message));
  }
  problems = files.run_files_only();
  sort_by_line(problems);
  return problems;
}

std::vector<SceneProblem> check_scene(const SceneSpec& spec) {
  return Checker(spec, nullptr).run();
}

std::string scene_to_toml(const SceneSpec& spec) {
  Writer w;
  w.raw(
      "# fragaria scene (format: docs/scene-format.md). Lengths m, angles rad, masses kg,\n"
      "# quaternions [w, x, y, z], world frame z up.\n");
  w.string("name", spec.name);
  w.raw("\n[physics]\n");
  w.number("timestep_s", spec.physics.timestep_s);
  w.integer("substeps_per_action", spec.physics.substeps_per_action);
  w.vec3("gravity_mps2", spec.physics.gravity_mps2);
  w.raw("\n[robot]\n");
  w.string("urdf", spec.robot.urdf);
  w.vec3("base_position_m", spec.robot.base_position_m);
  w.quaternion("base_orientation", spec.robot.base_orientation);
  std::string joints = "[";
  for (std::size_t j = 0; j < spec.robot.home_joints.size(); ++j) {
    if (j) joints += ", ";
    joints += format_double(spec.robot.home_joints[j]);
  }
  w.line("home_joints", joints + "]");
  w.number("home_finger_opening_m", spec.robot.home_finger_opening_m);
  w.vec3("finger_point_m", spec.robot.finger_point_m);
  w.boolean("self_collision", spec.robot.self_collision);
  w.number("servo_gain_per_s", spec.robot.servo_gain_per_s);
  w.boolean("servo_velocity_limited", spec.robot.servo_velocity_limited);
  w.number("servo_torque_nm", spec.robot.servo_torque_nm);
  w.raw("\n[floor]\n");
  w.boolean("enabled", spec.floor.enabled);
  w.number("height_m", spec.floor.height_m);
  w.mesh(spec.floor.mesh);
  w.raw("\n[ridge]\n");
  w.boolean("enabled", spec.ridge.enabled);
  w.vec3("center_m", spec.ridge.center_m);
  w.quaternion("orientation", spec.ridge.orientation);
  w.number("length_m", spec.ridge.length_m);
  w.number("bottom_width_m", spec.ridge.bottom_width_m);
  w.number("top_width_m", spec.ridge.top_width_m);
  w.number("height_m", spec.ridge.height_m);
  w.mesh(spec.ridge.mesh);
  for (const FruitSpec& f : spec.fruits) {
    w.raw("\n[[fruits]]\n");
    w.boolean("ripe", f.ripe);
    w.vec3("position_m", f.position_m);
    w.quaternion("orientation", f.orientation);
    w.number("diameter_m", f.diameter_m);
    w.number("length_m", f.length_m);
    w.number("mass_kg", f.mass_kg);
    w.number("stalk_length_m", f.stalk_length_m);
    w.number("stalk_radius_m", f.stalk_radius_m);
    w.string("stalk_attachment",
             f.stalk_attachment == StalkAttachment::Pendulum ? "pendulum" : "fixed");
    if (!f.stalk_path_m.empty()) {
      std::string points = "[";
      for (std::size_t k = 0; k < f.stalk_path_m.size(); ++k)
        points += (k ? ", " : "") + format_vec(f.stalk_path_m[k]);
      w.line("stalk_path_m", points + "]");
    }
    w.vec3("target_offset_m", f.target_offset_m);
    w.mesh(f.stalk_mesh, "stalk_mesh");
    w.mesh(f.mesh);
  }
  for (const LeafSpec& l : spec.leaves) {
    w.raw("\n[[leaves]]\n");
    w.vec3("position_m", l.position_m);
    w.quaternion("orientation", l.orientation);
    w.number("length_m", l.length_m);
    w.number("width_m", l.width_m);
    w.number("thickness_m", l.thickness_m);
    w.boolean("rigid", l.rigid);
    w.mesh(l.mesh);
  }
  for (const BoxSpec& b : spec.boxes) {
    w.raw("\n[[boxes]]\n");
    w.vec3("position_m", b.position_m);
    w.quaternion("orientation", b.orientation);
    w.vec3("size_m", b.size_m);
  }
  const RandomisationSpec& z = spec.randomisation;
  w.raw("\n[randomisation]\n");
  w.vec3("fruit_offset_m", z.fruit_offset_m);
  w.number("fruit_tilt_rad", z.fruit_tilt_rad);
  w.vec3("leaf_offset_m", z.leaf_offset_m);
  w.number("layout_y_min_m", z.layout_y_min_m);
  w.number("layout_y_max_m", z.layout_y_max_m);
  w.boolean("redraw_layout_y", z.redraw_layout_y);
  w.boolean("layout_per_run", z.layout_per_run);
  w.boolean("layout_keep_apart", z.layout_keep_apart);
  w.boolean("layout_sorted", z.layout_sorted);
  w.boolean("offset_keep_apart", z.offset_keep_apart);
  w.boolean("unripe_shared_offset", z.unripe_shared_offset);
  w.boolean("reset_orientation", z.reset_orientation);
  w.params(kRewardSection, spec.reward);
  w.params(kGraspSection, spec.grasp);
  return w.str();
}

void save_scene(const SceneSpec& spec, const std::filesystem::path& file) {
  const std::string text = scene_to_toml(spec);
  fs::path tmp = file;
  tmp += ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();  // flushes; a full disk shows here
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write the scene file " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string());
  }
}

bool scene_specs_equal(const SceneSpec& a, const SceneSpec& b) {
  if (a.name != b.name) return false;
  if (a.physics.timestep_s != b.physics.timestep_s ||
      a.physics.substeps_per_action != b.physics.substeps_per_action ||
      a.physics.gravity_mps2 != b.physics.gravity_mps2) {
    return false;
  }
  const RobotSpec &ra = a.robot, &rb = b.robot;
  if (ra.urdf != rb.urdf || ra.base_position_m != rb.base_position_m ||
      !same(ra.base_orientation, rb.base_orientation) || ra.home_joints != rb.home_joints ||
      ra.home_finger_opening_m != rb.home_finger_opening_m ||
      ra.finger_point_m != rb.finger_point_m || ra.self_collision != rb.self_collision ||
      ra.servo_gain_per_s != rb.servo_gain_per_s ||
      ra.servo_velocity_limited != rb.servo_velocity_limited ||
      ra.servo_torque_nm != rb.servo_torque_nm) {
    return false;
  }
  if (a.floor.enabled != b.floor.enabled || a.floor.height_m != b.floor.height_m ||
      !same(a.floor.mesh, b.floor.mesh))
    return false;
  const RidgeSpec &ga = a.ridge, &gb = b.ridge;
  if (ga.enabled != gb.enabled || ga.center_m != gb.center_m ||
      !same(ga.orientation, gb.orientation) || ga.length_m != gb.length_m ||
      ga.bottom_width_m != gb.bottom_width_m || ga.top_width_m != gb.top_width_m ||
      ga.height_m != gb.height_m || !same(ga.mesh, gb.mesh)) {
    return false;
  }
  if (a.fruits.size() != b.fruits.size() || a.leaves.size() != b.leaves.size()) return false;
  for (std::size_t i = 0; i < a.fruits.size(); ++i) {
    const FruitSpec &fa = a.fruits[i], &fb = b.fruits[i];
    if (fa.ripe != fb.ripe || fa.position_m != fb.position_m ||
        !same(fa.orientation, fb.orientation) || fa.diameter_m != fb.diameter_m ||
        fa.length_m != fb.length_m || fa.mass_kg != fb.mass_kg ||
        fa.stalk_length_m != fb.stalk_length_m || fa.stalk_radius_m != fb.stalk_radius_m ||
        fa.stalk_attachment != fb.stalk_attachment || fa.stalk_path_m != fb.stalk_path_m ||
        fa.target_offset_m != fb.target_offset_m || !same(fa.stalk_mesh, fb.stalk_mesh) ||
        !same(fa.mesh, fb.mesh)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    const LeafSpec &la = a.leaves[i], &lb = b.leaves[i];
    if (la.position_m != lb.position_m || !same(la.orientation, lb.orientation) ||
        la.length_m != lb.length_m || la.width_m != lb.width_m ||
        la.thickness_m != lb.thickness_m || la.rigid != lb.rigid || !same(la.mesh, lb.mesh)) {
      return false;
    }
  }
  if (a.boxes.size() != b.boxes.size()) return false;
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    const BoxSpec &ba = a.boxes[i], &bb = b.boxes[i];
    if (ba.position_m != bb.position_m || !same(ba.orientation, bb.orientation) ||
        ba.size_m != bb.size_m)
      return false;
  }
  const RandomisationSpec &za = a.randomisation, &zb = b.randomisation;
  if (za.fruit_offset_m != zb.fruit_offset_m || za.fruit_tilt_rad != zb.fruit_tilt_rad ||
      za.leaf_offset_m != zb.leaf_offset_m || za.layout_y_min_m != zb.layout_y_min_m ||
      za.layout_y_max_m != zb.layout_y_max_m || za.redraw_layout_y != zb.redraw_layout_y ||
      za.layout_per_run != zb.layout_per_run || za.layout_keep_apart != zb.layout_keep_apart ||
      za.layout_sorted != zb.layout_sorted || za.offset_keep_apart != zb.offset_keep_apart ||
      za.unripe_shared_offset != zb.unripe_shared_offset ||
      za.reset_orientation != zb.reset_orientation) {
    return false;
  }
  return input::section_toml(kRewardSection, a.reward) ==
             input::section_toml(kRewardSection, b.reward) &&
         input::section_toml(kGraspSection, a.grasp) ==
             input::section_toml(kGraspSection, b.grasp);
}

}  // namespace fragaria::sim
