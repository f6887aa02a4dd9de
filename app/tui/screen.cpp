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

#include "app/tui/charts.h"
#include "app/tui/keys.h"
#include "app/tui/tui_model.h"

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

std::string duration_text(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "--";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

const char* state_name(rl::RunState s) {
  switch (s) {
    case rl::RunState::Running:
      return "running";
    case rl::RunState::Paused:
      return "paused";
    case rl::RunState::Finished:
      return "finished";
    case rl::RunState::Stopped:
      return "stopped";
    case rl::RunState::Failed:
      return "FAILED";
  }
  return "";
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
  Job job{-1, std::move(what), std::move(png), ""};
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

struct Screen {
  const ScreenOptions& options;
  TuiModel model;
  std::unique_ptr<TrainingSession> session;
  rl::TrainerSnapshot snap;
  std::string config_file;
  std::vector<Job> jobs;
  std::string last_event;  // the newest event line already followed
  bool unicode = true;
  bool colors = false;

  bool interrupted = false;  // the loop ended on a signal

  explicit Screen(const ScreenOptions& o) : options(o) {}

  attr_t color(short pair) const { return colors ? COLOR_PAIR(pair) : A_NORMAL; }

  void attach(std::unique_ptr<TrainingSession> s) {
    session = std::move(s);
    model.has_session = session != nullptr;
    model.paused = false;
    if (session) {
      model.params = make_param_panel(session->hidden_units(), session->param_values());
      snap = session->snapshot();
      panel_mark_unavailable(model.params, snap.algo, session->has_gfwn(), session->has_dl2());
    }
  }

  void start(const SessionRequest& request) {
    try {
      attach(start_session(request));
      model.status = "training " + snap.algo + " on " + session->scene_file() + " in " +
                     session->run_dir().string();
    } catch (const std::exception& e) {
      model.status = std::string("cannot start a run: ") + e.what();
    }
  }

  std::string run_scene() const {
    if (session) return session->scene_file();
    return model.editor ? model.editor->file : "";
  }

  void launch(const std::vector<std::string>& args, const std::string& what,
              const std::string& png) {
    std::string error;
    if (auto job = spawn_self(args, what, png, &error)) {
      model.status = what + ": rendering to " + png + " ...";
      jobs.push_back(*job);
    } else {
      model.status = what + ": " + error;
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
        if (session) {
          session->stop(c.checkpoint);
        }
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
        const auto dir = session->run_dir();
        const std::string png =
            (dir / "frames" / ("frame-" + std::to_string(snap.progress.step) + ".png")).string();
        launch({"render", "--scene", session->scene_file(), "--out", png}, "frame", png);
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
        if (session) {
          session->stop();
          session.reset();
          model.has_session = false;
        }
        start(request);
        model.tab = Tab::Dashboard;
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
        const std::filesystem::path file = model.editor->file;
        const std::string png =
            (file.parent_path() / (file.stem().string() + "-preview.png")).string();
        launch({"render", "--scene", file.string(), "--out", png}, "preview", png);
        break;
      }
      case Kind::TrainOnScene:
        break;
    }
    return true;
  }

  // The panel's applied values follow what the trainer reports it applied (the TUI's own
  // changes, a schedule's); a refused change is shown on the status line.
  void follow_events() {
    const auto& events = snap.recent_events;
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
      std::string type, key, value, message;
      for (const auto& [k, v] : fields) {
        if (k == "type") type = v;
        if (k == "key") key = v;
        if (k == "value") value = v;
        if (k == "message") message = v;
      }
      if (type == "param" && !key.empty()) panel_sync_applied(model.params, key, value);
      if (type == "error" && !key.empty()) panel_refused(model.params, key);
      if (type == "error" && i + 1 == events.size()) model.status = "trainer: " + message;
    }
    if (!events.empty()) last_event = events.back();
  }

  // --- drawing -------------------------------------------------------------------

  void draw_tabs() {
    move(0, 0);
    clrtoeol();
    int col = 0;
    text(0, col, " fragaria ", 10, A_BOLD | color(kAccent));
    col += 11;
    const int count = model.editor ? 3 : 2;
    for (int i = 0; i < count; ++i) {
      const Tab t = static_cast<Tab>(i);
      const std::string name = std::string(" ") + tab_name(t) + " ";
      text(0, col, name, COLS - col, t == model.tab ? A_REVERSE | A_BOLD : A_NORMAL);
      col += static_cast<int>(name.size()) + 1;
    }
    const std::string hint = "Tab panels  ? help  q quit";
    text(0, COLS - static_cast<int>(hint.size()) - 1, hint, static_cast<int>(hint.size()), A_DIM);
  }

  void draw_header() {
    std::string line;
    if (!session) {
      line = training_available() ? "no training run: t (or n) starts one"
                                  : "no training run (this build has no trainer)";
    } else {
      const auto& p = snap.progress;
      const double eta = p.steps_per_s > 0 && p.total_steps > p.step
                             ? (p.total_steps - p.step) / p.steps_per_s
                             : -1.0;
      const std::string scene = std::filesystem::path(snap.scene).filename().string();
      const std::string state = !session->controllable() ? "watching"
                                : model.paused && snap.state == rl::RunState::Running
                                    ? "pausing"
                                    : state_name(snap.state);
      // While paused (or stopped) the last rates would be stale: none are shown.
      const bool moving = !model.paused && snap.state == rl::RunState::Running;
      std::ostringstream s;
      s << snap.algo << " on " << scene << "  seed " << snap.seed << "  " << state << "  step "
        << p.step << "/" << p.total_steps << "  epoch " << p.epoch << "/" << p.epochs;
      if (moving)
        s << "  " << fmt("%.0f", p.steps_per_s) << " steps/s  " << fmt("%.1f", p.updates_per_s)
          << " updates/s  ETA " << duration_text(eta);
      if (static_cast<int>(s.str().size()) > COLS - 2) {  // the short form for narrow terminals
        s.str("");
        s << snap.algo << " " << scene << " s" << snap.seed << " " << state << " " << p.step << "/"
          << p.total_steps << " ep " << p.epoch << "/" << p.epochs;
        if (moving)
          s << " " << fmt("%.0f", p.steps_per_s) << "/s " << fmt("%.1f", p.updates_per_s)
            << "u/s ETA " << duration_text(eta);
      }
      if (snap.state == rl::RunState::Failed && !snap.message.empty()) s << "  " << snap.message;
      line = s.str();
    }
    move(1, 0);
    clrtoeol();
    text(1, 1, line, COLS - 2, A_BOLD);
  }

  void draw_status() {
    move(LINES - 1, 0);
    clrtoeol();
    text(LINES - 1, 1, model.status, COLS - 2, color(kAccent));
  }

  int steps_per_epoch() const {
    return snap.progress.epochs > 0
               ? static_cast<int>(snap.progress.total_steps / snap.progress.epochs)
               : 1;
  }

  void draw_chart(int row, int col, int width, int height, const std::string& title,
                  const std::vector<double>& values, double y_min, double y_max) {
    box_title(row, col, width, title);
    ChartOptions o;
    o.width = width - 1;
    o.height = height - 2;
    o.unicode = unicode;
    o.y_min = y_min;
    o.y_max = y_max;
    std::vector<int> marks;
    const int per_epoch = std::max(1, steps_per_epoch());
    const auto count = static_cast<std::int64_t>(values.size());
    for (auto step : snap.change_steps) {
      // A change at step t applies within epoch t / steps_per_epoch (0-based).
      const std::int64_t epoch_index = step / per_epoch;
      if (count > 0 && epoch_index < count)
        marks.push_back(bucket_column(epoch_index, count, o.width));
    }
    const auto lines = column_chart(values, marks, o);
    for (int i = 0; i < static_cast<int>(lines.size()); ++i) {
      glyphs(row + 1 + i, col + 1, lines[i],
             i + 1 == static_cast<int>(lines.size()) ? A_DIM : color(kGood));
    }
  }

  void draw_dashboard(int top, int bottom) {
    if (!session) {
      text(top + 1, 2,
           training_available() ? "No training run. Press n to start one, e for the scene editor."
                                : "This build of fragaria has no trainer yet; the scene editor "
                                  "(Tab or e) works.",
           COLS - 4);
      return;
    }
    const int left_w = COLS / 2;
    const int right_c = left_w + 1, right_w = COLS - right_c - 1;
    const auto& cur = snap.current;
    // No epoch finished yet: nothing to show on the right.
    const bool any_finished = !snap.epochs.empty();
    const std::string last_reward = any_finished ? fmt("%.1f", snap.epochs.back().reward) : "-";
    const std::string last_success =
        any_finished ? fmt("%.3f", snap.epochs.back().success_rate) : "-";
    int row = top;
    box_title(row++, 0, left_w, "Metrics (this epoch | last finished)");
    text(row++, 1, "AR reward  " + fmt("%.1f", cur.reward) + " | " + last_reward, left_w - 2);
    text(row++, 1, "PS success " + fmt("%.3f", cur.success_rate) + " | " + last_success,
         left_w - 2);
    text(row++, 1,
         "AE " + fmt("%.4f", cur.angle_error) + " rad  FS " + std::to_string(cur.first_success) +
             "  TO " + std::to_string(cur.timeout) + "  col " + std::to_string(cur.collision),
         left_w - 2);
    std::vector<double> success, reward;
    for (const auto& e : snap.epochs) {
      success.push_back(e.success_rate);
      reward.push_back(e.reward);
    }
    const int chart_rows = std::clamp((bottom - top - 15) / 2, 4, 9);
    draw_chart(row, 0, left_w, chart_rows, "Success rate per epoch (0..1; marks: live changes)",
               success, 0.0, 1.0);
    row += chart_rows;
    draw_chart(row, 0, left_w, chart_rows, "Reward per epoch", reward, 0.0, 0.0);
    row += chart_rows;

    int r = top;
    box_title(r++, right_c, right_w, "Last episode: reward terms");
    if (!snap.recent_episodes.empty()) {
      const auto& e = snap.recent_episodes.back();
      text(r++, right_c + 1,
           "#" + std::to_string(e.episode) + "  " + std::to_string(e.steps) + " steps  return " +
               fmt("%.1f", e.episode_return) + "  picks " + std::to_string(e.picks) + "/" +
               std::to_string(e.targets) + (e.success ? "  success" : "") +
               (e.truncated ? "  truncated" : ""),
           right_w - 2);
      if (!session->controllable()) {
        text(r++, right_c + 1, "(not logged in the run directory)", right_w - 2, A_DIM);
      } else
        text(r++, right_c + 1,
             "r_dis " + fmt("%.1f", e.r_dis) + "  r_tru " + fmt("%.1f", e.r_tru) + "  r_col " +
                 fmt("%.1f", e.r_col) + "  r_suc " + fmt("%.1f", e.r_suc),
             right_w - 2);
    } else {
      text(r++, right_c + 1, "no episode has ended yet", right_w - 2, A_DIM);
      ++r;
    }
    box_title(r++, right_c, right_w, "Learner");
    if (!session->controllable()) {
      text(r++, right_c + 1, "(shown only while training here)", right_w - 2, A_DIM);
      ++r;
    } else {
      text(r++, right_c + 1,
           "critic loss " + fmt("%.4g", snap.critic_loss) + "  actor loss " +
               fmt("%.4g", snap.actor_loss) + "  updates " + std::to_string(snap.updates),
           right_w - 2);
      text(r++, right_c + 1,
           "alpha " + fmt("%.4g", snap.alpha) + "  lambda " + fmt("%.3g", snap.lambda) +
               "  DL2 term " + fmt("%.3g", snap.dl2_term),
           right_w - 2);
    }
    box_title(r++, right_c, right_w, "Recent episodes");
    text(r++, right_c + 1, "   #  steps   return picks ok", right_w - 2, A_DIM);
    const int episode_rows = std::max(0, row - r);
    const int n = static_cast<int>(snap.recent_episodes.size());
    for (int i = std::max(0, n - episode_rows); i < n; ++i) {
      const auto& e = snap.recent_episodes[i];
      char buf[96];
      std::snprintf(buf, sizeof buf, "%4lld %6d %8.1f %2d/%-2d %s",
                    static_cast<long long>(e.episode), e.steps, e.episode_return, e.picks,
                    e.targets, e.success ? "yes" : "");
      text(r++, right_c + 1, buf, right_w - 2, e.success ? color(kGood) : A_NORMAL);
    }

    row = std::max(row, r);
    box_title(row++, 0, COLS, "Events (up/down scroll)");
    const int lines = bottom - row;
    const int total = static_cast<int>(snap.recent_events.size());
    model.event_scroll = std::clamp(model.event_scroll, 0, std::max(0, total - lines));
    const int end = total - model.event_scroll;
    for (int i = std::max(0, end - lines); i < end; ++i) {
      const auto& line = snap.recent_events[i];
      const bool error = line.find("\"error\"") != std::string::npos;
      text(row++, 1, format_event(line), COLS - 2, error ? color(kError) | A_BOLD : A_NORMAL);
    }
  }

  void draw_params(int top, int bottom) {
    const auto& p = model.params;
    int row = top;
    box_title(row++, 0, COLS, "Live parameters (Enter edit, a apply, u revert)");
    text(row++, 2, "parameter            typed           applied         ", COLS - 4, A_DIM);
    for (int i = 0; i < static_cast<int>(p.fields.size()); ++i) {
      const auto& f = p.fields[i];
      const bool focused = i == p.focused;
      char buf[128];
      std::string typed = f.text;
      if (focused && p.editing) typed += "_";
      std::snprintf(buf, sizeof buf, "%-20s %-15s %-15s", f.label.c_str(), typed.c_str(),
                    f.applied.c_str());
      attr_t attr = focused ? A_REVERSE : A_NORMAL;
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
      }
      if (!f.choices.empty() && focused)
        note += (note.empty() ? "" : "; ") + std::string("left/right: divisors of ") +
                std::to_string(p.hidden_units);
      text(row, 56, note, COLS - 57, f.error.empty() ? A_DIM : color(kError) | A_BOLD);
      ++row;
    }
    ++row;
    for (const auto& f : p.fields) {
      if (f.key == "dl2.lambda0" && !f.unavailable.empty()) {
        box_title(row++, 0, COLS, "DL2 schedule: " + f.unavailable.substr(5));  // no "n/a: "
        return;
      }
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

  attr_t ink_attr(Ink ink) const {
    switch (ink) {
      case Ink::Ridge:
        return color(kRidge);
      case Ink::Reach:
        return color(kReach) | A_DIM;
      case Ink::Base:
        return A_BOLD;
      case Ink::Ripe:
        return color(kRipe) | A_BOLD;
      case Ink::Unripe:
        return color(kUnripe);
      case Ink::Leaf:
        return color(kLeaf);
      case Ink::Selected:
        return A_REVERSE | A_BOLD;
      case Ink::Problem:
        return color(kProblem) | A_BOLD | A_UNDERLINE;
      case Ink::None:
        return A_NORMAL;
    }
    return A_NORMAL;
  }

  void draw_grid(const CellGrid& g, int row, int col) {
    for (int r = 0; r < g.height; ++r) {
      for (int c = 0; c < g.width; ++c) {
        const attr_t attr = ink_attr(g.ink(c, r));
        attron(attr);
        mvaddch(row + r, col + c, static_cast<unsigned char>(g.glyph(c, r)));
        attroff(attr);
      }
    }
  }

  void draw_editor(int top, int bottom) {
    auto& e = *model.editor;
    const int side_w = 34;  // the item list / ranges column on the right
    const int views_w = COLS - side_w - 1;
    const int view_h = (bottom - top - 2) / 2;
    box_title(top, 0, views_w,
              "Top view (up: +x, left: +y)  " + std::filesystem::path(e.file).filename().string() +
                  (e.dirty ? " [modified]" : ""));
    draw_grid(top_view(e, views_w, view_h), top + 1, 0);
    box_title(top + 1 + view_h, 0, views_w, "Side view (right: +x, up: +z)");
    draw_grid(side_view(e, views_w, bottom - top - 2 - view_h), top + 2 + view_h, 0);

    const int c = views_w + 1;
    int row = top;
    if (e.ranges_mode) {
      box_title(row++, c, side_w, "Randomisation (Esc back)");
      for (int i = 0; i <= range_count() && row < bottom; ++i) {
        const bool focused = i == e.range_focused;
        std::string value = i == range_count()
                                ? (e.spec.randomisation.redraw_layout_y ? "yes" : "no")
                                : range_value(e.spec.randomisation, i);
        if (focused && e.range_editing) value = e.range_text + "_";
        char buf[80];
        std::snprintf(buf, sizeof buf, "%-20s %s",
                      i == range_count() ? "redraw layout y" : range_label(i).c_str(),
                      value.c_str());
        text(row++, c, buf, side_w, focused ? A_REVERSE : A_NORMAL);
      }
      if (!e.range_error.empty() && row < bottom)
        text(row++, c, e.range_error, side_w, color(kError));
    } else {
      box_title(row++, c, side_w,
                std::string("Items ([ ] select, ") + (e.fine ? "fine" : "coarse") + ")");
      const int n = item_count(e);
      const int list_rows = std::max(1, bottom - top - 12);
      const int first = std::clamp(e.selected - list_rows / 2, 0, std::max(0, n - list_rows));
      for (int i = first; i < n && i < first + list_rows; ++i) {
        const bool bad = !item_problems(e, i).empty();
        std::string label =
            (bad ? "! " : "  ") + item_key(e, i) + " " +
            (item_is_fruit(e, i) ? (e.spec.fruits[i].ripe ? "ripe" : "unripe") : "leaf");
        text(row++, c, label, side_w,
             i == e.selected ? A_REVERSE : (bad ? color(kProblem) | A_BOLD : A_NORMAL));
      }
      row = top + 1 + list_rows;
      box_title(row++, c, side_w, "Selected");
      const auto summary = wrap_words(item_summary(e, e.selected), side_w);
      for (std::size_t i = 0; i < summary.size() && i < 2; ++i) text(row++, c, summary[i], side_w);
    }
    box_title(bottom - 7, c, side_w, "Problems (" + std::to_string(e.problems.size()) + ")");
    int prow = bottom - 6;
    auto list = e.selected >= 0 ? item_problems(e, e.selected) : std::vector<sim::SceneProblem>{};
    if (list.empty()) list = e.problems;
    for (const auto& p : list) {
      if (prow >= bottom) break;
      for (const auto& line : wrap_words(p.key_path + ": " + p.message, side_w)) {
        if (prow >= bottom) break;
        text(prow++, c, line, side_w, color(kProblem));
      }
    }
    if (e.problems.empty()) text(prow, c, "none", side_w, color(kGood));
  }

  void draw_overlay_box(int width, int height, const std::string& title, int& row, int& col) {
    width = std::min(width, COLS - 2);
    height = std::min(height, LINES - 2);
    row = (LINES - height) / 2;
    col = (COLS - width) / 2;
    for (int r = 0; r < height; ++r) {
      move(row + r, col);
      for (int i = 0; i < width; ++i) addch(' ');
    }
    attron(A_BOLD);
    mvhline(row, col, ACS_HLINE, width);
    mvhline(row + height - 1, col, ACS_HLINE, width);
    mvvline(row, col, ACS_VLINE, height);
    mvvline(row, col + width - 1, ACS_VLINE, height);
    mvaddch(row, col, ACS_ULCORNER);
    mvaddch(row, col + width - 1, ACS_URCORNER);
    mvaddch(row + height - 1, col, ACS_LLCORNER);
    mvaddch(row + height - 1, col + width - 1, ACS_LRCORNER);
    attroff(A_BOLD);
    text(row, col + 2, " " + title + " ", width - 4, A_BOLD);
  }

  void draw_overlay() {
    int row = 0, col = 0;
    switch (model.overlay) {
      case Overlay::None:
        return;
      case Overlay::Help: {
        const auto& lines = help_lines();
        draw_overlay_box(78, LINES - 2, "Keys (Esc closes, up/down scroll)", row, col);
        const int rows = std::min(LINES - 2, LINES) - 2;
        for (int i = 0; i < rows && model.help_scroll + i < static_cast<int>(lines.size()); ++i) {
          const auto& l = lines[model.help_scroll + i];
          text(row + 1 + i, col + 2, l, 74, l.empty() || l[0] == ' ' ? A_NORMAL : A_BOLD);
        }
        return;
      }
      case Overlay::QuitConfirm: {
        draw_overlay_box(60, 7, "Quit", row, col);
        if (session) {
          text(row + 2, col + 2, "Checkpoint the run before quitting?", 56);
          text(row + 3, col + 2, "y checkpoint and quit   n quit   Esc cancel", 56, A_BOLD);
          text(row + 4, col + 2, "(without one, a resume starts from the last epoch end)", 56, A_DIM);
        } else {
          text(row + 2, col + 2,
               model.editor && model.editor->dirty ? "The scene has unsaved changes (w saves)."
                                                   : "Quit fragaria?",
               56);
          text(row + 3, col + 2, "y quits (so does n)   Esc cancels", 56, A_BOLD);
        }
        return;
      }
      case Overlay::NewRun: {
        const int n = static_cast<int>(model.algorithms.size());
        draw_overlay_box(56, n + 5, "New run: algorithm (Enter starts, Esc cancels)", row, col);
        const std::string scene = model.new_run_scene.empty() ? run_scene() : model.new_run_scene;
        text(row + 1, col + 2, "scene: " + scene, 52, A_DIM);
        for (int i = 0; i < n; ++i) {
          text(row + 2 + i, col + 4, model.algorithms[i], 40,
               i == model.new_run_choice ? A_REVERSE : A_NORMAL);
        }
        if (session && session->controllable())
          text(row + 3 + n, col + 2, "the current run stops with a checkpoint", 46, A_DIM);
        return;
      }
    }
  }

  void draw() {
    erase();
    if (COLS < kMinColumns || LINES < kMinRows) {
      const std::string need = "terminal too small: " + std::to_string(COLS) + "x" +
                               std::to_string(LINES) + ", fragaria needs at least " +
                               std::to_string(kMinColumns) + "x" + std::to_string(kMinRows);
      const std::vector<std::string> lines = wrap_words(need, COLS);
      for (std::size_t row = 0; row < lines.size(); ++row) {
        text(static_cast<int>(row), 0, lines[row], COLS);
      }
      refresh();
      return;
    }
    draw_tabs();
    draw_header();
    const int top = 2, bottom = LINES - 1;
    switch (model.tab) {
      case Tab::Dashboard:
        draw_dashboard(top, bottom);
        break;
      case Tab::Params:
        draw_params(top, bottom);
        break;
      case Tab::Scene:
        if (model.editor) draw_editor(top, bottom);
        break;
    }
    draw_status();
    draw_overlay();
    refresh();
  }

  int loop() {
    auto last_snapshot = Clock::now();
    for (;;) {
      if (g_interrupted.load()) {
        if (session) session->stop(true);
        interrupted = true;
        return 130;
      }
      const int ch = getch();  // waits at most 100 ms (timeout below)
      if (ch != ERR && ch != KEY_RESIZE) {
        // Keys pressed while the terminal is too small still work (q quits).
        for (const auto& command : tui_key(model, translate_key(ch))) {
          if (!execute(command)) return 0;
        }
      }
      if (session && Clock::now() - last_snapshot >= std::chrono::milliseconds(100)) {
        snap = session->snapshot();
        last_snapshot = Clock::now();
        follow_events();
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
    std::ifstream in(scene_file, std::ios::binary);
    if (!in) throw std::invalid_argument(scene_file + ": cannot open the scene file");
    std::ostringstream body;
    body << in.rdbuf();
    // A scene with semantic problems still opens: the editor shows them in place. One that
    // does not parse is an error for `scene edit`; the dashboard opens without the editor.
    try {
      screen.model.editor = make_scene_editor(sim::parse_scene(body.str(), scene_file), scene_file);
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
  timeout(100);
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
    if (screen.session) screen.session->stop();
    throw;
  }
  endwin();
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) signal(sig, SIG_DFL);
  if (screen.interrupted && screen.session && screen.session->controllable()) {
    std::printf("interrupted: the run stopped with a checkpoint; continue with: fragaria tui "
                "--run %s\n",
                screen.session->run_dir().string().c_str());
  } else if (screen.session) {
    std::printf("run directory: %s\n", screen.session->run_dir().string().c_str());
  }
  return code;
}

}  // namespace fragaria::app::tui
