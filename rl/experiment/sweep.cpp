#include "rl/experiment/sweep.h"

#include "sim/input/input_error.h"
#include "sim/input/settings.h"
#include "sim/input/text_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "rl/experiment/run_files.h"
#include "rl/rundir/epochs.h"
#include "rl/rundir/events.h"
#include "rl/rundir/layout.h"

namespace fragaria::rl {
namespace fs = std::filesystem;
using input::toml_quote;
namespace {

[[noreturn]] void bad_list(std::string_view origin, std::string_view text,
                           std::string_view expected) {
  throw InputError(std::string(origin) + " '" + std::string(text) +
                              "': " + std::string(expected));
}

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? at : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool parse_int64(std::string_view s, std::int64_t& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// A value as a folder name: keeps letters, digits and ".-+=_"; others become '_'.
std::string folder_safe(std::string_view s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '+' || c == '=' || c == '_';
    out += ok ? c : '_';
  }
  return out;
}

// A value of --set written as TOML for a key whose type is unknown here: bare
// when it reads as a number or a boolean, quoted otherwise.
std::string toml_value_guess(std::string_view v) {
  if (v == "true" || v == "false") return std::string(v);
  std::int64_t i;
  if (parse_int64(v, i)) return std::string(v);
  double d;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), d);
  if (!v.empty() && r.ec == std::errc() && r.ptr == v.data() + v.size()) return std::string(v);
  return toml_quote(v);
}

std::vector<std::string> read_lines(const fs::path& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

const toml::table& table_at(const toml::node* v, std::string_view origin, std::string_view what) {
  const toml::table* t = v ? v->as_table() : nullptr;
  if (!t)
    throw InputError(std::string(origin) + ": missing table [" + std::string(what) +
                                "]");
  return *t;
}

template <class T>
T value_at(const toml::table& t, std::string_view key, std::string_view origin,
           std::string_view where) {
  const auto v = t[key].value<T>();
  if (!v) {
    throw InputError(std::string(origin) + ": " + std::string(where) + "." +
                                std::string(key) + ": missing or of the wrong type");
  }
  return *v;
}

std::vector<std::string> strings_at(const toml::table& t, std::string_view key,
                                    std::string_view origin, std::string_view where) {
  std::vector<std::string> out;
  const toml::array* a = t[key].as_array();
  if (!a) return out;
  for (const auto& e : *a) {
    const auto s = e.value<std::string>();
    if (!s) {
      throw InputError(std::string(origin) + ": " + std::string(where) + "." +
                                  std::string(key) + ": expected strings");
    }
    out.push_back(*s);
  }
  return out;
}

std::string join(const std::vector<std::string>& parts, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out += sep;
    out += parts[i];
  }
  return out;
}

// Multi-line literal string (kept byte for byte) unless the text holds '''.
std::string toml_block(const std::string& text) {
  if (text.find("'''") == std::string::npos) return "'''\n" + text + "'''";
  return toml_quote(text);
}

}  // namespace

// ---- lists ---------------------------------------------------------------------

std::vector<std::int64_t> parse_seed_list(std::string_view text, std::string_view origin) {
  std::vector<std::int64_t> seeds;
  std::set<std::int64_t> seen;
  const std::string_view expected =
      "expected seeds and ranges such as 0-29 or 0,3,5-7 (non-negative, each once)";
  if (trim(text).empty()) bad_list(origin, text, expected);
  for (std::string_view part : split(text, ',')) {
    part = trim(part);
    const std::size_t dash = part.find('-', 1);
    std::int64_t first, last;
    if (dash == std::string_view::npos) {
      if (!parse_int64(part, first)) bad_list(origin, text, expected);
      last = first;
    } else {
      if (!parse_int64(trim(part.substr(0, dash)), first) ||
          !parse_int64(trim(part.substr(dash + 1)), last)) {
        bad_list(origin, text, expected);
      }
      if (last < first)
        bad_list(origin, text, "a range must go upwards (" + std::string(part) + ")");
    }
    if (first < 0) bad_list(origin, text, expected);
    if (last - first > 1'000'000) bad_list(origin, text, "a range of more than a million seeds");
    for (std::int64_t s = first; s <= last; ++s) {
      if (!seen.insert(s).second) {
        bad_list(origin, text, "seed " + std::to_string(s) + " is listed twice");
      }
      seeds.push_back(s);
    }
  }
  return seeds;
}

std::vector<std::string> parse_name_list(std::string_view text, std::string_view origin) {
  std::vector<std::string> names;
  for (std::string_view part : split(text, ',')) {
    part = trim(part);
    if (part.empty() || part.find_first_of(" /\\\t=") != std::string_view::npos) {
      bad_list(origin, text, "expected a comma-separated list of names (no spaces, '/' or '=')");
    }
    if (std::find(names.begin(), names.end(), part) != names.end()) {
      bad_list(origin, text, "'" + std::string(part) + "' is listed twice");
    }
    names.emplace_back(part);
  }
  return names;
}

GridAxis parse_grid_axis(std::string_view text, std::string_view origin) {
  const std::size_t eq = text.find('=');
  const std::string_view expected =
      "expected section.key=v1,v2,... (at least one value, each once)";
  if (eq == std::string_view::npos) bad_list(origin, text, expected);
  GridAxis axis;
  axis.key = std::string(trim(text.substr(0, eq)));
  if (axis.key.find('.') == std::string::npos ||
      axis.key.find_first_of(" \t") != std::string::npos) {
    bad_list(origin, text, expected);
  }
  if (axis.key == "train.algo" || axis.key == "train.seed") {
    bad_list(origin, text, "use --methods and --seeds for train.algo and train.seed");
  }
  for (std::string_view v : split(text.substr(eq + 1), ',')) {
    v = trim(v);
    if (v.empty()) bad_list(origin, text, expected);
    if (std::find(axis.values.begin(), axis.values.end(), v) != axis.values.end()) {
      bad_list(origin, text, "value '" + std::string(v) + "' is listed twice");
    }
    axis.values.emplace_back(v);
  }
  return axis;
}

// ---- planning -------------------------------------------------------------------

std::string SweepRun::group() const {
  std::string g = method;
  for (const auto& [k, v] : grid) g += " " + k + "=" + v;
  return g;
}

ResolvedConfig overrides_only_config(const std::vector<Override>& overrides) {
  // The last value of each key wins, as with --set; sections in order of first use.
  std::vector<std::string> sections;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> by_section;
  ResolvedConfig r;
  r.epochs = 111;  // the paper's protocol (TrainParams' defaults)
  r.steps_per_epoch = 1980;
  for (const auto& o : overrides) {
    const std::size_t dot = o.key.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == o.key.size()) {
      throw InputError(o.origin + ": '" + o.key + "': expected section.key");
    }
    const std::string section = o.key.substr(0, dot), name = o.key.substr(dot + 1);
    auto& entries = by_section[section];
    if (entries.empty()) sections.push_back(section);
    auto it =
        std::find_if(entries.begin(), entries.end(), [&](auto& e) { return e.first == name; });
    if (it != entries.end()) {
      it->second = o.value;
    } else {
      entries.emplace_back(name, o.value);
    }
    std::int64_t n;
    if (o.key == "train.epochs" || o.key == "train.steps_per_epoch") {
      if (!parse_int64(o.value, n) || n < 1) {
        throw InputError(o.origin + ": " + o.key + " = '" + o.value +
                                    "': expected a whole number of at least 1");
      }
      if (o.key == "train.epochs")
        r.epochs = static_cast<int>(n);
      else
        r.steps_per_epoch = n;
    }
  }
  std::ostringstream out;
  for (std::size_t s = 0; s < sections.size(); ++s) {
    if (s) out << "\n";
    out << "[" << sections[s] << "]\n";
    for (const auto& [name, value] : by_section[sections[s]]) {
      out << name << " = " << toml_value_guess(value) << "\n";
    }
  }
  r.toml = out.str();
  return r;
}

SweepManifest plan_sweep(const SweepPlanRequest& request, const ConfigResolver& resolve,
                         const SweepManifest* source, const fs::path& source_dir) {
  if (request.methods.empty()) throw InputError("--methods: at least one method");
  if (request.seeds.empty()) throw InputError("--seeds: at least one seed");
  std::set<std::string> grid_keys;
  for (const auto& axis : request.grid) {
    if (!grid_keys.insert(axis.key).second) {
      throw InputError("--grid " + axis.key + ": the key is crossed twice");
    }
  }
  SweepManifest m;
  m.scene = request.scene;
  m.methods = request.methods;
  m.seeds = request.seeds;
  m.sets = request.sets;
  m.grid = request.grid;
  m.config_file = request.config_file;
  m.workdir = request.workdir;
  if (source) m.transfer_from = fs::absolute(source_dir).lexically_normal().string();

  // Every point of the grid, the first axis outermost.
  std::vector<std::vector<std::pair<std::string, std::string>>> points{{}};
  for (const auto& axis : request.grid) {
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& p : points) {
      for (const auto& v : axis.values) {
        auto q = p;
        q.emplace_back(axis.key, v);
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }

  for (const auto& method : request.methods) {
    for (const auto& point : points) {
      for (const std::int64_t seed : request.seeds) {
        SweepRun run;
        run.index = static_cast<int>(m.runs.size());
        run.method = method;
        run.seed = seed;
        run.grid = point;
        run.name = folder_safe(method);
        for (const auto& [k, v] : point) run.name += "/" + folder_safe(k + "=" + v);
        run.name += "/seed-" + std::to_string(seed);
        if (!request.scene.empty())
          run.overrides.push_back({"train.scene", request.scene, "--scene"});
        run.overrides.push_back({"train.algo", method, "--methods"});
        run.overrides.push_back({"train.seed", std::to_string(seed), "--seeds"});
        for (const auto& s : request.sets) {
          const std::size_t eq = s.find('=');
          if (eq == std::string::npos || eq == 0) {
            throw InputError("--set '" + s + "': expected key=value");
          }
          run.overrides.push_back({std::string(trim(std::string_view(s).substr(0, eq))),
                                   std::string(trim(std::string_view(s).substr(eq + 1))), "--set"});
        }
        for (const auto& [k, v] : point) run.overrides.push_back({k, v, "--grid"});
        const ResolvedConfig c = resolve(run.overrides);
        run.config_toml = c.toml;
        run.epochs = c.epochs;
        run.steps_per_epoch = c.steps_per_epoch;

        if (source) {
          const SweepRun* match = nullptr;
          for (const auto& s : source->runs) {
            if (s.method != method || s.seed != seed) continue;
            bool same = true;
            for (const auto& [k, v] : s.grid) {
              auto it =
                  std::find_if(point.begin(), point.end(), [&](auto& p) { return p.first == k; });
              if (it != point.end() && it->second != v) same = false;
            }
            if (same) {
              match = &s;
              break;
            }
          }
          if (!match) {
            throw InputError("--transfer-from " + source_dir.string() +
                                        ": has no run of " + run.group() + " with seed " +
                                        std::to_string(seed) + " to start " + run.name + " from");
          }
          run.depends_on = match->index;
          run.transfer_from = (fs::path(m.transfer_from) / match->run_dir()).string();
        }
        m.runs.push_back(std::move(run));
      }
    }
  }
  return m;
}

// ---- the manifest file ------------------------------------------------------------

std::string manifest_to_toml(const SweepManifest& m) {
  std::ostringstream out;
  out << "# fragaria sweep manifest: every run with its full configuration (docs/sweeps.md).\n"
      << "# Written by `fragaria sweep plan`; the run, submit and status commands read it.\n\n"
      << "[sweep]\nversion = 1\n"
      << "scene = " << toml_quote(m.scene) << "\n";
  auto string_array = [](const std::vector<std::string>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + toml_quote(v[i]);
    return s + "]";
  };
  out << "methods = " << string_array(m.methods) << "\n";
  out << "seeds = [";
  for (std::size_t i = 0; i < m.seeds.size(); ++i) out << (i ? ", " : "") << m.seeds[i];
  out << "]\n";
  out << "sets = " << string_array(m.sets) << "\n";
  std::vector<std::string> grid;
  for (const auto& a : m.grid) grid.push_back(a.key + "=" + join(a.values, ","));
  out << "grid = " << string_array(grid) << "\n";
  out << "config_file = " << toml_quote(m.config_file) << "\n";
  out << "transfer_from = " << toml_quote(m.transfer_from) << "\n";
  out << "workdir = " << toml_quote(m.workdir) << "\n";
  out << "configs_resolved = " << (m.configs_resolved ? "true" : "false") << "\n";
  out << "runs = " << m.runs.size() << "\n";
  for (const auto& r : m.runs) {
    out << "\n[[run]]\n"
        << "index = " << r.index << "\n"
        << "name = " << toml_quote(r.name) << "\n"
        << "method = " << toml_quote(r.method) << "\n"
        << "seed = " << r.seed << "\n";
    std::vector<std::string> g;
    for (const auto& [k, v] : r.grid) g.push_back(k + "=" + v);
    out << "grid = " << string_array(g) << "\n";
    std::vector<std::string> ov;
    for (const auto& o : r.overrides) ov.push_back(o.key + "=" + o.value);
    out << "overrides = " << string_array(ov) << "\n";
    std::vector<std::string> origins;
    for (const auto& o : r.overrides) origins.push_back(o.origin);
    out << "override_origins = " << string_array(origins) << "\n"
        << "run_dir = " << toml_quote(r.run_dir()) << "\n"
        << "epochs = " << r.epochs << "\n"
        << "steps_per_epoch = " << r.steps_per_epoch << "\n";
    if (!r.transfer_from.empty()) {
      out << "transfer_from = " << toml_quote(r.transfer_from) << "\n"
          << "depends_on = " << r.depends_on << "\n";
    }
    out << "config = " << toml_block(r.config_toml) << "\n";
  }
  return out.str();
}

SweepManifest manifest_from_toml(std::string_view text, std::string_view origin) {
  input::check_toml_text(text, origin);
  toml::table doc;
  try {
    doc = toml::parse(text, std::string(origin));
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << origin << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw InputError(msg.str());
  }
  const toml::table& sweep = table_at(doc.get("sweep"), origin, "sweep");
  const auto version = value_at<std::int64_t>(sweep, "version", origin, "sweep");
  if (version != 1) {
    throw InputError(std::string(origin) + ": sweep.version = " +
                                std::to_string(version) + ": this build reads version 1");
  }
  SweepManifest m;
  m.scene = value_at<std::string>(sweep, "scene", origin, "sweep");
  m.methods = strings_at(sweep, "methods", origin, "sweep");
  if (const toml::array* seeds = sweep["seeds"].as_array()) {
    for (const auto& s : *seeds) m.seeds.push_back(s.value_or<std::int64_t>(0));
  }
  m.sets = strings_at(sweep, "sets", origin, "sweep");
  for (const auto& g : strings_at(sweep, "grid", origin, "sweep")) {
    m.grid.push_back(parse_grid_axis(g, std::string(origin) + ": sweep.grid"));
  }
  m.config_file = sweep["config_file"].value_or<std::string>("");
  m.transfer_from = sweep["transfer_from"].value_or<std::string>("");
  m.workdir = sweep["workdir"].value_or<std::string>("");
  m.configs_resolved = sweep["configs_resolved"].value_or(true);
  const toml::array* runs = doc["run"].as_array();
  if (!runs) throw InputError(std::string(origin) + ": no [[run]] entries");
  for (std::size_t i = 0; i < runs->size(); ++i) {
    const toml::table* t = (*runs)[i].as_table();
    const std::string where = "run[" + std::to_string(i) + "]";
    if (!t) throw InputError(std::string(origin) + ": " + where + " is not a table");
    SweepRun r;
    r.index = static_cast<int>(value_at<std::int64_t>(*t, "index", origin, where));
    if (r.index != static_cast<int>(i)) {
      throw InputError(std::string(origin) + ": " + where + ".index = " +
                                  std::to_string(r.index) + ": expected " + std::to_string(i));
    }
    r.name = value_at<std::string>(*t, "name", origin, where);
    if (r.name.empty() || r.name.find("..") != std::string::npos || r.name.front() == '/') {
      throw InputError(std::string(origin) + ": " + where + ".name = '" + r.name +
                                  "': expected a relative folder name");
    }
    r.method = value_at<std::string>(*t, "method", origin, where);
    r.seed = value_at<std::int64_t>(*t, "seed", origin, where);
    for (const auto& g : strings_at(*t, "grid", origin, where)) {
      const std::size_t eq = g.find('=');
      r.grid.emplace_back(g.substr(0, eq), eq == std::string::npos ? "" : g.substr(eq + 1));
    }
    const auto ov = strings_at(*t, "overrides", origin, where);
    const auto origins = strings_at(*t, "override_origins", origin, where);
    for (std::size_t k = 0; k < ov.size(); ++k) {
      const std::size_t eq = ov[k].find('=');
      r.overrides.push_back({ov[k].substr(0, eq),
                             eq == std::string::npos ? "" : ov[k].substr(eq + 1),
                             k < origins.size() ? origins[k] : "manifest"});
    }
    r.epochs = static_cast<int>(value_at<std::int64_t>(*t, "epochs", origin, where));
    r.steps_per_epoch = value_at<std::int64_t>(*t, "steps_per_epoch", origin, where);
    r.transfer_from = (*t)["transfer_from"].value_or<std::string>("");
    r.depends_on = static_cast<int>((*t)["depends_on"].value_or<std::int64_t>(-1));
    r.config_toml = value_at<std::string>(*t, "config", origin, where);
    m.runs.push_back(std::move(r));
  }
  return m;
}

fs::path manifest_path(const fs::path& sweep_dir) {
  return sweep_dir / "sweep.toml";
}

SweepManifest read_manifest(const fs::path& sweep_dir) {
  const fs::path path = manifest_path(sweep_dir);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(sweep_dir.string() +
                                ": not a sweep directory (no sweep.toml; make one with "
                                "`fragaria sweep plan`)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return manifest_from_toml(text.str(), path.string());
}

void write_sweep_directory(const fs::path& sweep_dir, const SweepManifest& manifest) {
  std::error_code ec;
  if (fs::exists(manifest_path(sweep_dir), ec)) {
    throw InputError(sweep_dir.string() +
                                ": already holds a sweep (sweep.toml); choose another --out");
  }
  fs::create_directories(sweep_dir, ec);
  if (ec) {
    throw InputError(sweep_dir.string() +
                                ": cannot create the directory: " + ec.message());
  }
  for (const auto& r : manifest.runs) {
    const fs::path cfg = sweep_dir / r.config_file();
    fs::create_directories(cfg.parent_path());
    write_file_atomic(cfg, r.config_toml);
  }
  fs::create_directories(sweep_dir / "runs");
  fs::create_directories(sweep_dir / "logs");
  // The manifest last: its presence means the directory is complete.
  write_file_atomic(manifest_path(sweep_dir), manifest_to_toml(manifest));
}

// ---- status ---------------------------------------------------------------------

RunFacts read_run_facts(const fs::path& run_dir, int epochs) {
  RunFacts f;
  std::error_code ec;
  f.exists = fs::is_directory(run_dir, ec);
  if (!f.exists) return f;
  f.has_config = fs::exists(run_dir / kConfigFile, ec);
  f.has_checkpoint = fs::exists(run_dir / kCheckpointDir / kCheckpointFile, ec);
  std::string damage;  // a log that cannot be read
  try {
    if (fs::exists(run_dir / kEpochsFile, ec)) {
      f.epochs_done = static_cast<int>(
          read_epochs(run_dir / kEpochsFile, EpochsReading::kLive).rows.size());
    }
  } catch (const std::invalid_argument& e) {
    damage = e.what();
  }
  try {
    for (const Event& e : read_events(run_dir)) {
      if (e.type == "finish") f.finished = true;
      // An "error" with a key is a refused live change, not a failure of the run.
      if (e.type == "error" && !e.has("key")) f.error = e.get("message");
      if (e.type == "resume" || e.type == "start") f.error.clear();
    }
  } catch (const std::invalid_argument& e) {
    damage = e.what();
  }
  if (!damage.empty()) f.error = damage;
  if (epochs > 0 && f.epochs_done >= epochs) f.finished = true;
  if (f.finished) f.error.clear();
  return f;
}

std::string attempt_to_json(const AttemptRecord& a) {
  return JsonLine(0, "attempt")
      .add("index", a.index)
      .add("exit_code", a.exit_code)
      .add("signal", a.signal)
      .add("reason", a.reason)
      .add("backend", a.backend)
      .str();
}

std::map<int, AttemptRecord> read_last_attempts(const fs::path& sweep_dir) {
  std::map<int, AttemptRecord> last;
  for (const auto& line : read_lines(sweep_dir / "attempts.jsonl")) {
    std::map<std::string, std::string> obj;
    if (!parse_flat_json(line, obj) || obj["type"] != "attempt") continue;
    AttemptRecord a;
    std::int64_t n;
    if (!parse_int64(obj["index"], n)) continue;
    a.index = static_cast<int>(n);
    if (parse_int64(obj["exit_code"], n)) a.exit_code = static_cast<int>(n);
    if (parse_int64(obj["signal"], n)) a.signal = static_cast<int>(n);
    a.reason = obj["reason"];
    a.backend = obj["backend"];
    last[a.index] = a;
  }
  return last;
}

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Done:
      return "done";
    case RunStatus::Running:
      return "running";
    case RunStatus::Pending:
      return "pending";
    case RunStatus::Failed:
      return "failed";
  }
  return "?";
}

Classified classify_run(const StatusInputs& in, int epochs) {
  const RunFacts& f = in.facts;
  const std::string progress =
      "epoch " + std::to_string(f.epochs_done) + "/" + std::to_string(epochs);
  if (f.finished) return {RunStatus::Done, std::to_string(f.epochs_done) + " epochs"};
  const std::string& s = in.slurm_state;
  if (in.locked || s == "RUNNING" || s == "COMPLETING" || s == "CONFIGURING") {
    return {RunStatus::Running, progress + (s.empty() ? "" : " (slurm " + s + ")")};
  }
  if (s == "PENDING" || s == "REQUEUED" || s == "REQUEUE_HOLD" || s == "REQUEUE_FED" ||
      s == "SUSPENDED" || s == "RESIZING") {
    std::string d = "slurm " + s;
    if (!in.slurm_reason.empty() && in.slurm_reason != "None") d += " (" + in.slurm_reason + ")";
    if (f.epochs_done > 0) d += ", resumes from epoch " + std::to_string(f.epochs_done);
    return {RunStatus::Pending, d};
  }
  // Not running and not finished: did its last attempt fail?
  if (in.last && (in.last->exit_code == 1 || in.last->exit_code == 2)) {
    std::string reason = in.last->reason.empty() ? f.error : in.last->reason;
    if (reason.empty()) reason = "exit code " + std::to_string(in.last->exit_code);
    return {RunStatus::Failed, reason};
  }
  if (in.last && in.last->exit_code == 0) {
    return {RunStatus::Failed, "the trainer exited 0 without finishing (" + progress + ")"};
  }
  if (!f.error.empty() && !in.last) return {RunStatus::Failed, f.error};
  if (s == "FAILED" || s == "TIMEOUT" || s == "OUT_OF_MEMORY" || s == "NODE_FAIL" ||
      s == "CANCELLED" || s == "PREEMPTED" || s == "BOOT_FAIL" || s == "DEADLINE") {
    return {RunStatus::Failed, "slurm " + s + " at " + progress +
                                   (f.has_checkpoint ? "; submit again to resume it" : "")};
  }
  if (in.source_status == RunStatus::Failed) {
    return {RunStatus::Failed, "its transfer source " + in.source_name + " failed"};
  }
  std::string detail;
  if (in.last && in.last->signal != 0) {
    detail = "killed by signal " + std::to_string(in.last->signal) + " at " + progress;
  } else if (f.has_checkpoint) {
    detail = "interrupted at " + progress;
  } else {
    detail = f.exists ? "started, no checkpoint yet" : "not started";
  }
  if (f.has_checkpoint) detail += ": resumes from its checkpoint";
  if (in.source_status && *in.source_status != RunStatus::Done) {
    detail += "; waits for " + in.source_name;
  }
  return {RunStatus::Pending, detail};
}

// ---- reports --------------------------------------------------------------------

std::vector<SweepGroup> sweep_groups(const fs::path& sweep_dir) {
  const SweepManifest m = read_manifest(sweep_dir);
  const fs::path root = fs::absolute(sweep_dir).lexically_normal();
  std::vector<SweepGroup> groups;
  for (const auto& r : m.runs) {
    const std::string name = r.group();
    auto it = std::find_if(groups.begin(), groups.end(), [&](auto& g) { return g.name == name; });
    if (it == groups.end()) {
      groups.push_back({name, r.method, r.grid, {}});
      it = groups.end() - 1;
    }
    it->run_dirs.push_back(root / r.run_dir());
  }
  return groups;
}

// ---- Slurm ----------------------------------------------------------------------

std::string array_spec(const std::vector<int>& idx) {
  std::string out;
  std::size_t i = 0;
  while (i < idx.size()) {
    std::size_t j = i;
    while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
    if (!out.empty()) out += ",";
    out += std::to_string(idx[i]);
    if (j > i) out += "-" + std::to_string(idx[j]);
    i = j + 1;
  }
  return out;
}

namespace {
// Single quotes for the shell.
std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}
}  // namespace

std::string sbatch_script(const SbatchOptions& o, const std::vector<int>& indices,
                          const fs::path& executable, const fs::path& sweep_dir,
                          const std::vector<std::pair<std::string, std::string>>& environment) {
  if (indices.empty()) throw InputError("sbatch_script: no runs to submit");
  const fs::path dir = fs::absolute(sweep_dir).lexically_normal();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# fragaria sweep: one array task per run of " << dir.string() << "/sweep.toml.\n"
    << "# Each task starts its run, or resumes it from its checkpoint when Slurm requeues\n"
    << "# the task after a preemption or a node failure.\n"
    << "#SBATCH --job-name=" << o.job_name << "\n"
    << "#SBATCH --array=" << array_spec(indices);
  if (o.max_parallel > 0) s << "%" << o.max_parallel;
  s << "\n#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time_limit.empty()) s << "#SBATCH --time=" << o.time_limit << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.dependency.empty()) s << "#SBATCH --dependency=" << o.dependency << "\n";
  s << "#SBATCH --requeue\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --output=" << (dir / "logs" / "slurm-%A_%a.out").string() << "\n";
  for (const auto& e : o.extra) s << "#SBATCH " << e << "\n";
  s << "\nset -u\n";
  for (const auto& [k, v] : environment) s << "export " << k << "=" << sh_quote(v) << "\n";
  s << "export OMP_NUM_THREADS=" << o.cpus_per_task << "\n"
    << "exec " << sh_quote(executable.string()) << " sweep task " << sh_quote(dir.string())
    << " --index \"$SLURM_ARRAY_TASK_ID\"\n";
  return s.str();
}

std::string slurm_dependency(const std::vector<SweepRun>& runs, const std::vector<int>& indices,
                             const std::function<std::string(int)>& source_job_of,
                             const std::function<bool(int)>& source_done) {
  std::vector<std::string> jobs;
  // aftercorr pairs task i with task i of one array: only when every run waits
  // for exactly that task (a source done in an older array would have no partner).
  bool same_task_ids = true;
  for (int i : indices) {
    const SweepRun& r = runs.at(static_cast<std::size_t>(i));
    if (r.depends_on < 0) {
      same_task_ids = false;
      continue;
    }
    if (source_done(r.depends_on)) {
      same_task_ids = false;
      continue;
    }
    const std::string job = source_job_of(r.depends_on);
    if (job.empty()) {
      throw InputError(r.name + ": its transfer source " + r.transfer_from +
                                  " is neither finished nor submitted to Slurm; submit the "
                                  "source sweep first (or let it finish)");
    }
    if (std::find(jobs.begin(), jobs.end(), job) == jobs.end()) jobs.push_back(job);
    if (r.depends_on != r.index) same_task_ids = false;
  }
  if (jobs.empty()) return "";
  if (jobs.size() == 1 && same_task_ids) return "aftercorr:" + jobs[0];
  return "afterok:" + join(jobs, ":");
}

}  // namespace fragaria::rl
