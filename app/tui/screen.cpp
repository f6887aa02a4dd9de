#include "app/tui/screen.h"

#include <curses.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "app/tui/canvas.h"
#include "app/tui/charts.h"
#include "app/tui/keys.h"
#include "app/tui/layout.h"
#include "app/tui/tui_model.h"
#include "app/tui/rescore_preview.h"
#include "app/tui/views.h"
#include "rl/rundir/events.h"
#include "sim/scene_file.h"
#include "sim/input/input_error.h"
#include "sim/input/text_file.h"
#include "rl/rundir/layout.h"

extern char** environ;

namespace fragaria::app::tui {
namespace {

// Set by SIGINT, SIGTERM or SIGHUP (Ctrl-C, kill, a closed terminal): the one thing a signal
// handler may touch. The main loop then stops the run with a checkpoint and leaves cleanly.
std::atomic<bool> g_interrupted{false};

void on_interrupt(int) {
  g_interrupted.store(true);
}

using Clock = std::chrono::steady_clock;

enum Pair : short { kRipe = 1, kUnripe, kLeaf, kRidge, kReach, kProblem, kError, kGood, kAccent };

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// ASCII text clipped to `width` columns.
void text(int row, int col, const std::string& s, int width, attr_t attr = A_NORMAL) {
  if (width <= 0 || row < 0 || row >= LINES || col >= COLS) return;
  width = std::min(width, COLS - col);
  attron(attr);
  mvaddnstr(row, col, s.c_str(), std::min<int>(width, static_cast<int>(s.size())));
  attroff(attr);
}

// A UTF-8 line whose glyph count is known to fit.
void glyphs(int row, int col, const std::string& s, attr_t attr = A_NORMAL) {
  if (row < 0 || row >= LINES) return;
  attron(attr);
  mvaddstr(row, col, s.c_str());
  attroff(attr);
}

void box_title(int row, int col, int width, const std::string& title) {
  if (width <= 2) return;
  mvhline(row, col, ACS_HLINE, width);
  text(row, col + 1, " " + title + " ", width - 2, A_BOLD);
}

int translate_key(int ch) {
  switch (ch) {
    case KEY_UP:
      return key::kUp;
    case KEY_DOWN:
      return key::kDown;
    case KEY_LEFT:
      return key::kLeft;
    case KEY_RIGHT:
      return key::kRight;
    case KEY_PPAGE:
      return key::kPageUp;
    case KEY_NPAGE:
      return key::kPageDown;
    case KEY_DC:
      return key::kDelete;
    case KEY_BTAB:
      return key::kBackTab;
    case KEY_HOME:
      return key::kHome;
    case KEY_END:
      return key::kEnd;
    case KEY_BACKSPACE:
    case 127:
    case 8:
      return key::kBackspace;
    case KEY_ENTER:
    case '\r':
    case '\n':
      return key::kEnter;
    default:
      return ch;
  }
}

// A `fragaria render` / `fragaria plot` child; the TUI polls it, never waits.
struct Job {
  pid_t pid = -1;
  std::string what, png, log;
  std::string scratch;  // a file the job reads that is removed when it ends ("" = none)
};

std::optional<Job> spawn_self(const std::vector<std::string>& args, std::string what,
                              std::string png, std::string* error) {
  std::error_code ec;
  const std::string exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (ec) {
    *error = "cannot find the fragaria executable: " + ec.message();
    return std::nullopt;
  }
  std::filesystem::create_directories(std::filesystem::path(png).parent_path(), ec);
  Job job{-1, std::move(what), std::move(png), "", ""};
  job.log = job.png + ".log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int rc = posix_spawn(&job.pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    *error = "cannot start " + exe;
    return std::nullopt;
  }
  return job;
}

// Where the TUI puts a fork of `parent`: "<parent>-fork1", or the first "-forkN" free.
std::filesystem::path fork_dir(const std::filesystem::path& parent) {
  const std::filesystem::path base = parent.lexically_normal();
  std::string name = base.filename().string();
  if (name.empty()) name = base.parent_path().filename().string();
  for (int i = 1;; ++i) {
    const std::filesystem::path dir =
        base.parent_path() / (name + "-fork" + std::to_string(i));
    std::error_code ec;
    if (!std::filesystem::exists(dir, ec)) return dir;
  }
}

// The newest "checkpoint" event of `snap` at `step` or later.
bool checkpointed_since(const rl::TrainerSnapshot& snap, std::int64_t step) {
  for (auto it = snap.recent_events.rbegin(); it != snap.recent_events.rend(); ++it) {
    std::string type, at;
    for (const auto& [k, v] : event_fields(*it)) {
      if (k == "type") type = v;
      if (k == "step") at = v;
    }
    if (type == "checkpoint" && !at.empty() && std::atoll(at.c_str()) >= step) return true;
  }
  return false;
}

// A run the TUI holds. While it is the one shown, its panel, applied changes and pause
// state live in the model (and `last_event` in the Screen); the others keep theirs here.
struct HeldRun {
  std::unique_ptr<TrainingSession> session;
  rl::TrainerSnapshot snap;
  ParamPanel params;
  std::vector<AppliedChange> changes;
  std::string last_event;
  bool paused = false;
  std::optional<rl::ForkPoint> fork;  // where it was forked from (its events.jsonl)
};

// A fork asked for: made once run `run` has checkpointed at `step` or later.
struct PendingFork {
  int run = -1;
  std::int64_t step = 0;
  std::vector<std::pair<std::string, std::string>> changes;
};

// A frame every 250 ms while nothing is typed (a key is answered at once): the trainer
// publishes its state every 100 ms, and more frames would take more of the training's CPU
// (docs/performance.md, "TUI") without showing more.
constexpr int kFrameMs = 250;

struct Screen {
  const ScreenOptions& options;
  TuiModel model;
  std::vector<HeldRun> runs;           // in the order they started
  int shown = -1;                      // the run the dashboard and the panel show
  TrainingSession* session = nullptr;  // runs[shown].session (null: none)
  rl::TrainerSnapshot snap;            // its latest snapshot
  std::vector<Job> jobs;
  std::optional<PendingFork> pending_fork;
  // The shown run's last recorded episodes, for the panel's re-score (re-read every 2 s).
  std::vector<rl::RescoreInput> rescore_inputs;
  std::string rescore_dir;
  Clock::time_point rescore_loaded{};
  std::string last_event;  // the newest event line of the shown run already followed
  bool unicode = true;
  bool colors = false;

  bool interrupted = false;  // the loop ended on a signal

  explicit Screen(const ScreenOptions& o) : options(o) {}

  attr_t color(short pair) const { return colors ? COLOR_PAIR(pair) : A_NORMAL; }

  // The shown run's state back into its slot.
  void stash() {
    if (shown < 0) return;
    HeldRun& r = runs[shown];
    r.params = model.params;
    r.changes = model.applied_changes;
    r.last_event = last_event;
    r.paused = model.paused;
  }

  void show(int index) {
    stash();
    shown = index;
    HeldRun& r = runs[index];
    session = r.session.get();
    snap = r.snap;
    model.params = r.params;
    model.applied_changes = r.changes;
    last_event = r.last_event;
    model.paused = r.paused;
    model.has_session = true;
    model.current_run = index;
    model.event_scroll = 0;
  }

  // Holds a new run and shows it.
  void attach(std::unique_ptr<TrainingSession> s) {
    HeldRun r;
    r.snap = s->snapshot();
    TrainingSession* checker = s.get();  // the panel checks with its own run's trainer
    r.params = make_param_panel(r.snap.settings, [checker](const std::string& key,
                                                           const std::string& text) {
      return checker->check_change(key, text);
    });
    try {
      r.fork = rl::read_fork(s->run_dir());
    } catch (const std::exception&) {
      r.fork.reset();  // a damaged log: the run is shown without its fork point
    }
    r.session = std::move(s);
    runs.push_back(std::move(r));
    model.run_count = static_cast<int>(runs.size());
    show(model.run_count - 1);
  }

  void stop_all(bool checkpoint) {
    for (auto& r : runs) r.session->stop(checkpoint);
  }

  // Every run's snapshot; the shown run's events followed into the model, the others' into
  // their slots.
  void refresh() {
    for (int i = 0; i < static_cast<int>(runs.size()); ++i) {
      HeldRun& r = runs[i];
      r.snap = r.session->snapshot();
      if (i == shown) {
        snap = r.snap;
        panel_update(model.params, snap.settings);
        follow_events(snap, model.params, model.applied_changes, last_event, true);
      } else {
        panel_update(r.params, r.snap.settings);
        follow_events(r.snap, r.params, r.changes, r.last_event, false);
      }
    }
    if (pending_fork && checkpointed_since(runs[pending_fork->run].snap, pending_fork->step)) {
      const PendingFork f = *std::exchange(pending_fork, std::nullopt);
      make_fork(f.run, f.changes);
    }
  }

  // Runs side by side get a core each: run `index`, while it trains, goes on with one
  // learner thread (a live change of train.threads, logged in its events like any other).
  // Returns the status line's note ("" when it has one already or does not train).
  std::string one_learner_thread(int index) {
    HeldRun& r = runs[index];
    if (!r.session->controllable()) return "";
    const rl::RunState state = r.snap.state;
    if (state != rl::RunState::Running && state != rl::RunState::Paused) return "";
    const auto it = std::find_if(r.snap.settings.begin(), r.snap.settings.end(),
                                 [](const input::SettingState& s) { return s.key == "train.threads"; });
    if (it == r.snap.settings.end() || it->value == "1") return "";
    r.session->apply({{"train.threads", "1"}});
    return ", run " + std::to_string(index + 1) + " now with one learner thread";
  }

  // Forks run `index` from its latest checkpoint into a folder beside it and shows the fork;
  // both go on with one learner thread each.
  void make_fork(int index, const std::vector<std::pair<std::string, std::string>>& changes) {
    const std::filesystem::path parent = runs[index].session->run_dir();
    rl::ForkOptions f;
    f.parent = parent;
    f.settings = changes;
    f.threads = 1;
    const std::filesystem::path out = fork_dir(parent);
    std::unique_ptr<TrainingSession> forked;
    try {
      forked = fork_session(f, out);
    } catch (const std::exception& e) {
      model.status = std::string("cannot fork: ") + e.what();
      return;
    }
    // The typed values went to the fork: the parent's panel shows its own again.
    if (index == shown) panel_revert(model.params);
    attach(std::move(forked));
    std::string with;
    for (const auto& [k, v] : changes) with += (with.empty() ? " with " : ", ") + k + " = " + v;
    const auto& point = runs.back().fork;
    const std::string threads = one_learner_thread(index);
    model.status = "forked run " + std::to_string(index + 1) + " at step " +
                   (point ? std::to_string(point->step) : std::string("?")) + " into " +
                   out.string() + with +
                   "; both go on (Runs lists them)" + threads;
    model.tab = Tab::Dashboard;
  }

  std::string run_scene() const {
    if (session) return session->scene_file();
    return model.editor ? model.editor->file : "";
  }

  void launch(const std::vector<std::string>& args, const std::string& what, const std::string& png,
              const std::string& scratch = "") {
    std::string error;
    if (auto job = spawn_self(args, what, png, &error)) {
      model.status = what + ": rendering to " + png + " ...";
      job->scratch = scratch;
      jobs.push_back(*job);
    } else {
      model.status = what + ": " + error;
      if (!scratch.empty()) std::filesystem::remove(scratch);
    }
  }

  void poll_jobs() {
    for (auto it = jobs.begin(); it != jobs.end();) {
      int status = 0;
      if (waitpid(it->pid, &status, WNOHANG) == it->pid) {
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
          model.status = it->what + ": wrote " + it->png;
        } else {
          std::ifstream log(it->log);
          std::string first;
          std::getline(log, first);
          model.status = it->what + " failed: " + first + " (log " + it->log + ")";
        }
        if (!it->scratch.empty()) {
          std::error_code ec;
          std::filesystem::remove(it->scratch, ec);
        }
        it = jobs.erase(it);
      } else {
        ++it;
      }
    }
  }

  // Carries out one command of the model; returns false when the TUI must end.
  bool execute(const Command& c) {
    using Kind = Command::Kind;
    const bool control = c.kind == Kind::TogglePause || c.kind == Kind::SingleStep ||
                         c.kind == Kind::Checkpoint || c.kind == Kind::ApplyParams;
    if (control && session && !session->controllable()) {
      model.status = "watching " + session->run_dir().string() + ": read-only";
      return true;
    }
    switch (c.kind) {
      case Kind::Quit:
        stop_all(c.checkpoint);
        return false;
      case Kind::TogglePause:
        model.paused = !model.paused;
        session->set_paused(model.paused);
        model.status = model.paused ? "paused (s steps once, p resumes)" : "resumed";
        break;
      case Kind::SingleStep:
        model.paused = true;
        session->single_step();
        model.status = "one step";
        break;
      case Kind::Checkpoint:
        session->checkpoint_now();
        model.status = "checkpoint requested (written at the next step)";
        break;
      case Kind::RenderFrame: {
        // The world as the trainer has it: the episode in progress, replayed to its last step.
        const auto dir = session->run_dir();
        const rl::EpisodeActions& now = snap.episode_now;
        const std::int64_t step = now.action_size > 0 ? now.start_step + now.steps()
                                                      : snap.progress.step;
        const std::string png =
            (dir / "frames" / ("frame-" + std::to_string(step) + ".png")).string();
        if (now.action_size == 0) {  // nothing published yet: the scene after a reset
          launch({"render", "--scene", session->scene_file(), "--out", png}, "frame", png);
          break;
        }
        const std::string scratch =
            (dir / "frames" / (".episode-" + std::to_string(step) + ".actions")).string();
        try {
          std::filesystem::create_directories(dir / "frames");
          rl::write_episode_actions_file(scratch, now);
        } catch (const std::exception& e) {
          model.status = std::string("frame: ") + e.what();
          break;
        }
        launch({"render", "--run", dir.string(), "--in-progress", scratch, "--out", png},
               "frame at step " + std::to_string(step), png, scratch);
        break;
      }
      case Kind::GraspPlot: {
        const auto dir = session->run_dir();
        const std::string png =
            (dir / "plots" / ("grasp-" + std::to_string(snap.progress.step) + ".png")).string();
        launch({"plot", "grasp", "--run", dir.string(), "--out", png}, "grasp plot", png);
        break;
      }
      case Kind::NewRun: {
        SessionRequest request = options.request;
        request.run_dir.clear();
        request.algo = c.algo;
        if (!c.scene.empty())
          request.scene_file = c.scene;
        else if (session)
          request.scene_file = session->scene_file();
        request.settings = c.changes;
        // Side by side, each learner gets one core.
        if (c.keep_running) request.settings.emplace_back("train.threads", "1");
        const int previous = shown;
        std::unique_ptr<TrainingSession> started;
        try {
          started = start_session(request);  // the current run goes on if this fails
        } catch (const std::exception& e) {
          model.status = std::string("cannot start a run: ") + e.what();
          break;
        }
        attach(std::move(started));
        std::string note;
        if (previous >= 0 && !c.keep_running && runs[previous].session->controllable()) {
          runs[previous].session->stop(true);
          note = "; run " + std::to_string(previous + 1) + " stopped with a checkpoint";
        } else if (previous >= 0) {
          note = "; run " + std::to_string(previous + 1) + " goes on (Runs lists both)" +
                 one_learner_thread(previous);
        }
        model.status = "training " + snap.algo + " on " + session->scene_file() + " in " +
                       session->run_dir().string() + note;
        model.tab = Tab::Dashboard;
        break;
      }
      case Kind::ShowRun:
        if (c.run >= 0 && c.run < static_cast<int>(runs.size())) {
          show(c.run);
          model.status =
              "showing run " + std::to_string(c.run + 1) + ": " + session->run_dir().string();
        }
        break;
      case Kind::StopRun:
        if (c.run >= 0 && c.run < static_cast<int>(runs.size())) {
          runs[c.run].session->stop(true);
          model.status = "run " + std::to_string(c.run + 1) + " stopped with a checkpoint";
        }
        break;
      case Kind::ForkRun: {
        if (pending_fork) {
          model.status = "a fork is being made already (waiting for the run's checkpoint)";
          break;
        }
        const rl::RunState state = snap.state;
        const bool training = session->controllable() && (state == rl::RunState::Running ||
                                                          state == rl::RunState::Paused);
        if (!training) {  // a watched, finished or stopped run: from its latest checkpoint
          make_fork(shown, c.changes);
          break;
        }
        session->checkpoint_now();
        pending_fork = PendingFork{shown, snap.progress.step, c.changes};
        model.status = "fork: checkpointing run " + std::to_string(shown + 1) + " at step " +
                       std::to_string(snap.progress.step) + " ...";
        break;
      }
      case Kind::ApplyParams:
        session->apply(c.changes);
        panel_mark_sent(model.params, c.changes);
        model.status = "sent " + std::to_string(c.changes.size()) +
                       " change(s); the trainer applies them at its next step";
        break;
      case Kind::SaveScene:
        break;
      case Kind::PreviewScene: {
        // The layout as it is in the editor, written beside the scene file (so that its
        // relative paths resolve) under a hidden name, rendered with its problems marked.
        const std::filesystem::path file = model.editor->file;
        const std::filesystem::path dir = file.parent_path();
        const std::string png = (dir / (file.stem().string() + "-preview.png")).string();
        const std::string scratch = (dir / ("." + file.stem().string() + "-preview.toml")).string();
        try {
          sim::save_scene(model.editor->spec, scratch);
        } catch (const std::exception& e) {
          model.status = std::string("preview: ") + e.what();
          break;
        }
        launch({"render", "--scene", scratch, "--mark-problems", "--out", png}, "preview", png,
               scratch);
        break;
      }
      case Kind::TrainOnScene:
        break;
    }
    return true;
  }

  // A run's panel values follow what its trainer reports it applied (the TUI's own changes,
  // a schedule's); a refused change of the shown run is shown on the status line.
  void follow_events(const rl::TrainerSnapshot& s, ParamPanel& params,
                     std::vector<AppliedChange>& changes, std::string& last_event, bool shown_run) {
    const auto& events = s.recent_events;
    std::size_t first = 0;
    if (!last_event.empty()) {
      for (std::size_t i = events.size(); i-- > 0;) {
        if (events[i] == last_event) {
          first = i + 1;
          break;
        }
      }
    }
    for (std::size_t i = first; i < events.size(); ++i) {
      const auto fields = event_fields(events[i]);
      std::string type, key, value, message, previous, step, effect;
      for (const auto& [k, v] : fields) {
        if (k == "type") type = v;
        if (k == "key") key = v;
        if (k == "value") value = v;
        if (k == "message") message = v;
        if (k == "previous") previous = v;
        if (k == "step") step = v;
        if (k == "note") effect = v;
      }
      if (type == "param" && !key.empty()) {
        panel_sync_applied(params, key, value);
        changes.push_back({std::atoll(step.c_str()), key, value, previous});
      }
      // A change that did more than take a value (K re-initialises the GFWN layer) says so.
      if (type == "param" && !effect.empty() && shown_run)
        model.status = "trainer: " + key + " = " + value + ": " + effect;
      if (type == "error" && !key.empty()) panel_refused(params, key);
      if (type == "error" && i + 1 == events.size() && shown_run)
        model.status = "trainer: " + message;
    }
    if (!events.empty()) last_event = events.back();
  }

  // --- drawing -------------------------------------------------------------------

  attr_t style_attr(Style st) const {
    attr_t a =
        colors && st.color != Color::Default ? COLOR_PAIR(static_cast<short>(st.color)) : A_NORMAL;
    if (st.attrs & attr::kBold) a |= A_BOLD;
    if (st.attrs & attr::kDim) a |= A_DIM;
    if (st.attrs & attr::kReverse) a |= A_REVERSE;
    if (st.attrs & attr::kUnderline) a |= A_UNDERLINE;
    return a;
  }

  // The terminal's own line characters for the canvas's box-drawing glyphs (0: not one).
  static chtype line_char(char32_t g) {
    switch (g) {
      case kHLine:
        return ACS_HLINE;
      case kVLine:
        return ACS_VLINE;
      case kTopLeft:
        return ACS_ULCORNER;
      case kTopRight:
        return ACS_URCORNER;
      case kBottomLeft:
        return ACS_LLCORNER;
      case kBottomRight:
        return ACS_LRCORNER;
      case kTeeLeft:
        return ACS_RTEE;
      case kTeeUp:
        return ACS_BTEE;
      default:
        return 0;
    }
  }

  // Copies `area` of the canvas to the terminal, one run of same-styled glyphs at a time.
  void blit(const Canvas& canvas, const Rect& area) {
    for (int row = area.row; row < area.bottom() && row < canvas.height(); ++row) {
      std::string run;
      int run_col = area.col;
      attr_t run_attr = A_NORMAL;
      auto flush = [&] {
        if (run.empty()) return;
        attron(run_attr);
        mvaddstr(row, run_col, run.c_str());
        attroff(run_attr);
        run.clear();
      };
      for (int col = area.col; col < area.right() && col < canvas.width(); ++col) {
        const ScreenCell& cell = canvas.at(row, col);
        const attr_t a = style_attr(cell.style);
        if (const chtype line = line_char(cell.glyph)) {
          flush();
          mvaddch(row, col, line | a);
          continue;
        }
        if (run.empty() || a != run_attr) {
          flush();
          run_col = col;
          run_attr = a;
        }
        append_utf8(run, cell.glyph);
      }
      flush();
    }
  }

  // The step of the run's newest checkpoint: its event in the log, else -1 when the
  // checkpoint folder is there (older than the log shows), else none.
  std::optional<std::int64_t> checkpoint_step() const {
    for (auto it = snap.recent_events.rbegin(); it != snap.recent_events.rend(); ++it) {
      std::string type, step;
      for (const auto& [k, v] : event_fields(*it)) {
        if (k == "type") type = v;
        if (k == "step") step = v;
      }
      if (type == "checkpoint" && !step.empty()) return std::atoll(step.c_str());
    }
    std::error_code ec;
    if (session && std::filesystem::exists(session->run_dir() / rl::kCheckpointDir / rl::kCheckpointFile, ec)) return -1;
    return std::nullopt;
  }

  static constexpr int kRescoreEpisodes = 10;

  void load_rescore_inputs() {
    if (!session) return;
    const std::string dir = session->run_dir().string();
    if (dir == rescore_dir && Clock::now() - rescore_loaded < std::chrono::seconds(2)) return;
    rescore_dir = dir;
    rescore_loaded = Clock::now();
    try {
      rescore_inputs = rl::recorded_episodes(dir, kRescoreEpisodes);
    } catch (const std::exception&) {
      rescore_inputs.clear();  // no episode_terms.csv (an older run): nothing to re-score
    }
  }

  void draw_params(int top, int bottom) {
    const auto& p = model.params;
    int row = top;
    box_title(row++, 0, COLS, "Live parameters (Enter edit, a apply, u revert)");
    text(row++, 2, "parameter            typed        applied", COLS - 4, A_DIM);
    // While reward weights are typed, the recorded episodes re-scored under them take the
    // place below the list; else the DL2 schedule's plot takes up to 11 rows (with DL2).
    load_rescore_inputs();
    const RescorePreview preview = preview_rescore(p, rescore_inputs);
    const ParamField* lambda0_field = panel_field(p, "dl2.lambda0");
    const bool dl2 = lambda0_field && lambda0_field->unavailable.empty();
    const int below = !preview.typed.empty() ? 4 + kRescoreEpisodes : dl2 ? 11 : 2;
    const int list_rows = std::max(3, bottom - row - below);
    const int n = static_cast<int>(p.fields.size());
    const int first = std::clamp(p.focused - list_rows / 2, 0, std::max(0, n - list_rows));
    if (n == 0) text(row, 2, "no live settings (no training run)", COLS - 4, A_DIM);
    for (int i = first; i < n && i < first + list_rows; ++i) {
      const auto& f = p.fields[i];
      const bool focused = i == p.focused;
      char buf[128];
      std::string typed = f.text;
      if (focused && p.editing) typed += "_";
      std::snprintf(buf, sizeof buf, "%-20.20s %-12.12s %-12.12s", f.label.c_str(), typed.c_str(),
                    f.applied.c_str());
      attr_t attr = focused ? A_REVERSE : A_NORMAL;
      if (!f.unavailable.empty()) attr |= A_DIM;
      text(row, 1, focused ? ">" : " ", 1);
      text(row, 2, buf, COLS - 4, attr);
      std::string note;
      if (!f.unavailable.empty()) {
        note = f.unavailable;
      } else if (!f.error.empty()) {
        note = f.error;
      } else if (!f.sent.empty() && f.sent == f.text) {
        note = "sent; applies at the trainer's next step";
      } else if (f.pending()) {
        note = "changed (a applies)";
      } else if (focused) {
        note = f.range;
      }
      if (!f.choices.empty() && focused)
        note += (note.empty() ? "" : "; ") + std::string("left/right: the values allowed");
      text(row, 50, note, COLS - 51, f.error.empty() ? A_DIM : color(kError) | A_BOLD);
      ++row;
    }
    if (n > list_rows) {
      text(row, 2,
           "(" + std::to_string(first + 1) + "-" + std::to_string(std::min(n, first + list_rows)) +
               " of " + std::to_string(n) + "; up/down scroll)",
           COLS - 4, A_DIM);
    }
    ++row;
    if (!preview.typed.empty()) {
      const auto lines = rescore_preview_lines(preview, COLS - 4, bottom - row);
      for (std::size_t i = 0; i < lines.size() && row < bottom; ++i) {
        if (i == 0) {
          box_title(row++, 0, COLS, lines[0]);
        } else {
          text(row++, 2, lines[i], COLS - 4, i == 1 || i + 1 == lines.size() ? A_DIM : A_NORMAL);
        }
      }
      return;
    }
    if (!lambda0_field) return;
    if (!dl2) {
      box_title(row++, 0, COLS,
                "DL2 schedule: " + lambda0_field->unavailable.substr(5));  // no "n/a: "
      return;
    }
    const double lambda0 = panel_value(p, "dl2.lambda0", true).value_or(0.0);
    const double horizon = panel_value(p, "dl2.horizon_steps", true).value_or(1.0);
    const double step = static_cast<double>(snap.progress.step);
    box_title(row++, 0, COLS,
              "DL2 schedule lambda(t) = max(0, lambda0 (1 - t/T)): now " +
                  fmt("%.3g", dl2_lambda(lambda0, horizon, step)) + " at step " +
                  std::to_string(snap.progress.step) + " (typed values)");
    ChartOptions o;
    o.width = std::min(COLS - 4, 72);
    o.height = std::max(3, std::min(8, bottom - row - 1));
    o.unicode = unicode;
    const double total = snap.progress.total_steps > 0 ? snap.progress.total_steps : horizon * 1.2;
    const auto lines = schedule_plot(lambda0, horizon, total, step, o);
    for (const auto& l : lines) {
      if (row >= bottom) break;
      glyphs(row++, 2, l, color(kGood));
    }
    if (row < bottom) {
      text(row, 2, "t = 0 .. " + fmt("%.0f", total) + " steps", COLS - 4, A_DIM);
    }
  }

  void draw() {
    Canvas canvas(COLS, LINES);
    ViewFacts facts;
    facts.snap = session ? &snap : nullptr;
    facts.controllable = session && session->controllable();
    facts.training_available = training_available();
    facts.unicode = unicode;
    facts.scene_file = run_scene();
    if (model.overlay == Overlay::QuitConfirm) facts.checkpoint_step = checkpoint_step();
    for (int i = 0; i < static_cast<int>(runs.size()); ++i)
    {
      RunFacts run{i == shown ? &snap : &runs[i].snap, i == shown, runs[i].session->controllable()};
      if (const auto& f = runs[i].fork) {
        run.fork_parent = std::filesystem::path(f->parent).filename().string();
        run.fork_step = f->step;
      }
      facts.runs.push_back(run);
    }
    if (session) {
      // The event log's length (for scrolling) at the width the dashboard gives it.
      const Rect body = body_rect(canvas);
      const Rect events = model.zoomed ? body : dashboard_layout(body, 0, 0, {})[Panel::Events];
      model.event_lines = static_cast<int>(event_log_lines(snap, events.width - 2).size());
    }
    const Rect dialog = draw_screen(canvas, model, facts);
    erase();
    blit(canvas, canvas.bounds());
    if (model.tab == Tab::Params && COLS >= kMinColumns && LINES >= kMinRows) {
      draw_params(2, LINES - 1);
      if (!dialog.empty()) blit(canvas, dialog);  // the dialog stays on top
    }
    refresh();
  }

  int loop() {
    auto last_snapshot = Clock::now();
    for (;;) {
      if (g_interrupted.load()) {
        stop_all(true);
        interrupted = true;
        return 130;
      }
      const int ch = getch();  // waits at most one frame (timeout below)
      if (ch != ERR && ch != KEY_RESIZE) {
        // Keys pressed while the terminal is too small still work (q quits).
        for (const auto& command : tui_key(model, translate_key(ch))) {
          if (!execute(command)) return 0;
        }
      }
      if (!runs.empty() && Clock::now() - last_snapshot >= std::chrono::milliseconds(kFrameMs)) {
        refresh();
        last_snapshot = Clock::now();
      }
      poll_jobs();
      draw();
    }
  }
};

}  // namespace

int run_screen(const ScreenOptions& options) {
  Screen screen(options);
  screen.unicode = !options.ascii;
  if (!options.watch_dir.empty()) {
    screen.attach(watch_run(options.watch_dir));
    screen.model.status = "watching " + options.watch_dir + " (read-only)   (? lists every key)";
  } else if (options.start_training) {
    // Bad input surfaces here, before the terminal is taken over.
    screen.attach(start_session(options.request));
    screen.model.status = "training " + screen.snap.algo + " in " +
                          screen.session->run_dir().string() + "   (? lists every key)";
  } else {
    screen.model.status = "? lists every key";
  }

  // The editor tab shows the given scene, else the run's.
  const std::string scene_file = !options.scene_file.empty() ? options.scene_file
                                 : screen.session            ? screen.session->scene_file()
                                                             : "";
  if (!scene_file.empty() && (options.open_editor || std::filesystem::exists(scene_file))) {
    const std::string body = input::read_input_file(scene_file, "scene file");
    // A scene with semantic problems still opens: the editor shows them in place. One that
    // does not parse is an error for `scene edit`; the dashboard opens without the editor.
    try {
      screen.model.editor = make_scene_editor(sim::parse_scene(body, scene_file), scene_file);
    } catch (const std::invalid_argument&) {
      if (options.open_editor) throw;
    }
    if (options.open_editor) screen.model.tab = Tab::Scene;
  }
  std::setlocale(LC_ALL, "");
  if (const char* lang = std::setlocale(LC_CTYPE, nullptr);
      !lang || (std::string(lang).find("UTF-8") == std::string::npos &&
                std::string(lang).find("utf8") == std::string::npos)) {
    screen.unicode = false;  // a non-UTF-8 terminal gets the ASCII charts
  }
  initscr();
  cbreak();
  noecho();
  keypad(stdscr, TRUE);
  curs_set(0);
  set_escdelay(25);
  timeout(kFrameMs);
  if (has_colors()) {
    start_color();
    use_default_colors();
    init_pair(kRipe, COLOR_RED, -1);
    init_pair(kUnripe, COLOR_GREEN, -1);
    init_pair(kLeaf, COLOR_GREEN, -1);
    init_pair(kRidge, COLOR_YELLOW, -1);
    init_pair(kReach, COLOR_BLUE, -1);
    init_pair(kProblem, COLOR_MAGENTA, -1);
    init_pair(kError, COLOR_RED, -1);
    init_pair(kGood, COLOR_CYAN, -1);
    init_pair(kAccent, COLOR_YELLOW, -1);
    screen.colors = true;
  }
  struct sigaction stop_action {};
  stop_action.sa_handler = on_interrupt;
  sigemptyset(&stop_action.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &stop_action, nullptr);
  int code = 0;
  try {
    code = screen.loop();
  } catch (...) {
    endwin();
    screen.stop_all(true);
    throw;
  }
  endwin();
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) signal(sig, SIG_DFL);
  for (const auto& r : screen.runs) {
    const std::string dir = r.session->run_dir().string();
    if (screen.interrupted && r.session->controllable()) {
      std::printf(
          "interrupted: the run stopped with a checkpoint; continue with: fragaria tui "
          "--run %s\n",
          dir.c_str());
    } else {
      std::printf("run directory: %s\n", dir.c_str());
    }
  }
  return code;
}

}  // namespace fragaria::app::tui
