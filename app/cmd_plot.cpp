// `fragaria plot`: the paper's figures from run directories.
//   plot grasp      Figure 7, final grasp points (episodes.csv) of one or more runs
//   plot curves     Figures 6 and 9, mean learning curves (epochs.csv, learner.csv) of groups
//                   of runs, or runs side by side (a fork and its parent) with their changes
//   plot confusion  Figure 8, contacts by target and angle error (contacts.csv)
// The CSVs are read here and handed to the renderer as plain numbers.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/run_groups.h"
#include "sim/input/input_error.h"
#include "render/figures.h"
#include "render/image.h"
#include "rl/analysis/report.h"
#include "rl/analysis/table_text.h"
#include "rl/experiment/run_files.h"
#include "rl/rundir/epochs.h"
#include "rl/rundir/contacts.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/events.h"
#include "rl/rundir/learner.h"

namespace fragaria::app {
namespace {

namespace fs = std::filesystem;

// The rows of a run directory's CSV, read by `read` (rl/rundir), at least one; errors name
// the folder and the file.
template <class Read>
auto read_run_rows(const fs::path& run, std::string_view file, const char* what, Read read) {
  if (run.empty()) throw InputError("run directory: empty path");
  if (!fs::exists(run))
    throw InputError("run directory '" + run.string() + "' does not exist");
  if (!fs::is_directory(run))
    throw InputError("run directory '" + run.string() + "' is not a directory");
  const fs::path path = run / file;
  if (!fs::exists(path))
    throw InputError("run directory '" + run.string() + "' has no " + std::string(file) +
                     " (" + what + ")");
  decltype(read(path)) rows;
  try {
    rows = read(path);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (rows.empty())
    throw InputError(path.string() + ": no rows (the run has not logged any " + what +
                                " yet)");
  return rows;
}

void require_png(const std::string& out) {
  fs::path path(out);
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png") throw InputError("--out '" + out + "': expected a .png file");
}

std::string run_name(const fs::path& run) {
  fs::path clean = run;
  if (clean.filename().empty()) clean = clean.parent_path();
  return clean.filename().string();
}

// ---- grasp --------------------------------------------------------------------------------

struct GraspArgs {
  std::string run;
  std::vector<std::string> runs;
  std::vector<std::string> titles;
  std::string out;
  int columns = 3;
  std::string panel_size = "640x600";
  double target_margin_m = 0.0;
};

int run_grasp(const GraspArgs& args) {
  require_png(args.out);
  std::vector<std::string> runs = args.runs;
  if (!args.run.empty()) runs.insert(runs.begin(), args.run);
  if (runs.empty()) throw InputError("plot grasp: give --run DIR or --runs DIR...");
  if (runs.size() > 26) throw InputError("plot grasp: at most 26 panels");
  if (!args.titles.empty() && args.titles.size() != runs.size())
    throw InputError("plot grasp: " + std::to_string(args.titles.size()) +
                                " titles for " + std::to_string(runs.size()) + " runs");
  if (!(args.target_margin_m >= 0.0))
    throw InputError("--target-margin: expected >= 0 m");
  std::vector<render::GraspPanel> panels;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto episodes = read_run_rows(runs[i], rl::kEpisodesFile, "episodes",
                                        [](const fs::path& f) { return rl::read_episodes(f); });
    render::GraspPanel panel;
    const std::string name = args.titles.empty() ? run_name(runs[i]) : args.titles[i];
    panel.title =
        runs.size() > 1 ? "(" + std::string(1, static_cast<char>('a' + i)) + ") " + name : name;
    // The target region: where the targets were at the ends of the episodes.
    Eigen::AlignedBox3d region;
    for (const rl::EpisodeRecord& e : episodes) {
      panel.points.push_back({Eigen::Vector3d(e.ee[0], e.ee[1], e.ee[2]), e.grasp_correct});
      region.extend(Eigen::Vector3d(e.target[0], e.target[1], e.target[2]));
    }
    region.min().array() -= args.target_margin_m;
    region.max().array() += args.target_margin_m;
    panel.target_region = region;
    panels.push_back(std::move(panel));
  }
  render::GraspFigureOptions options;
  std::tie(options.panel_width_px, options.panel_height_px) =
      render::parse_image_size(args.panel_size);
  options.columns = args.columns;
  if (args.columns < 1)
    throw InputError("--columns " + std::to_string(args.columns) + ": expected >= 1");
  const render::Image image = render::plot_grasp_scatter(panels, options);
  render::write_png(image, args.out);
  std::printf("wrote %s (%dx%d, %zu panel%s)\n", args.out.c_str(), image.width, image.height,
              panels.size(), panels.size() == 1 ? "" : "s");
  return 0;
}

// ---- curves -------------------------------------------------------------------------------

struct CurvesArgs {
  std::vector<std::string> groups;
  std::vector<std::string> runs;  // each its own line, named by its folder
  std::vector<std::string> metrics = {"success_rate", "reward"};
  std::string x = "epoch";
  std::string out;
  std::string size = "800x560";
  std::string title;
  std::string legend_title;
  double smooth = 0.0;  // TensorBoard's EMA weight, 0: none
  bool no_changes = false;
};

// A run's live changes as marks on the x axis of `group`'s colour, one per change (the
// seeds of a group that changed alike share one mark), and a fork's start (read_fork). A
// fork's log holds its parent's changes before the fork point: those share the mark of
// any run drawn with the same change at the same step (the parent's).
void add_change_marks(const fs::path& run, const rl::EpochsLog& log, bool x_in_steps,
                      std::size_t group, std::vector<render::CurveMark>& marks) {
  if (log.steps_per_epoch <= 0) return;
  const fs::path dir = fs::is_regular_file(run) ? run.parent_path() : run;
  const auto x_of = [&](std::int64_t step) {
    return x_in_steps ? static_cast<double>(step)
                      : static_cast<double>(step) / static_cast<double>(log.steps_per_epoch);
  };
  const auto fork = rl::read_fork(dir);
  for (const auto& change : rl::read_live_changes(dir)) {
    render::CurveMark mark;
    mark.x = x_of(change.step);
    mark.series = group;
    mark.label = change.key + " = " + change.value;
    const bool inherited = fork && change.step < fork->step;
    const bool known = std::any_of(marks.begin(), marks.end(), [&](const render::CurveMark& m) {
      return (m.series == mark.series || inherited) && m.x == mark.x && m.label == mark.label;
    });
    if (!known) marks.push_back(std::move(mark));
  }
  if (fork) {
    render::CurveMark mark;
    mark.x = x_of(fork->step);
    mark.series = group;
    mark.label = "fork of " + fs::path(fork->parent).filename().string() + " (epoch " +
                 std::to_string(fork->epoch) + ")";
    marks.push_back(std::move(mark));
  }
}

// The y axis of a column, with its unit, and a panel title in the paper's words.
std::string y_label_of(const std::string& column) {
  if (column == "success_rate") return "picking success rate (successful / ended episodes)";
  if (column == "reward") return "cumulative reward per epoch (sum of step rewards)";
  if (column == "angle_error") return "mean angle error of the picks so far (rad)";
  if (column == "success_count") return "successful episodes per epoch";
  if (column == "reset_count") return "ended episodes per epoch";
  if (column == "collision" || column == "collsion") return "collision steps (cumulative)";
  if (column == "timeout" || column == "outtime") return "truncated episodes (cumulative)";
  if (column == "first_success") return "step of the first successful episode";
  if (column == "critic_loss") return "critic loss (mean over the epoch's updates)";
  if (column == "actor_loss") return "actor loss (mean over the epoch's updates)";
  if (column == "alpha_loss") return "entropy-coefficient loss (mean over the epoch's updates)";
  if (column == "entropy") return "entropy, mean -log pi of the sampled actions";
  if (column == "dl2_term") return "DL2 term, mean pairwise quantile spread (Eq. 16)";
  if (column == "alpha") return "entropy coefficient alpha at the epoch's end";
  if (column == "lambda") return "DL2 weight lambda (Eq. 17)";
  if (column == "steps_per_s") return "environment steps per second";
  if (column == "updates_per_s") return "gradient updates per second";
  return column;
}
std::string panel_title_of(const std::string& column) {
  if (column == "success_rate") return "picking success rate";
  if (column == "reward") return "average cumulative reward";
  if (column == "angle_error") return "angle error";
  return column;
}

// True for a column of learner.csv (not of epochs.csv).
bool learner_metric(const std::string& column) {
  return column != "epoch" && std::find(rl::kLearnerColumns.begin(), rl::kLearnerColumns.end(),
                                        column) != rl::kLearnerColumns.end();
}

// The learner's rows of a run, for a learner.csv metric.
std::vector<rl::LearnerRow> learner_rows(const fs::path& run) {
  const fs::path dir = fs::is_regular_file(run) ? run.parent_path() : run;
  const fs::path file = dir / rl::kLearnerFile;
  if (!fs::exists(file))
    throw InputError(file.string() +
                     ": no such file (a run from before learner.csv, or the authors' logs, "
                     "has only epochs.csv's columns)");
  auto rows = rl::read_learner(file);
  if (rows.empty()) throw InputError(file.string() + ": no rows (no epoch has ended yet)");
  return rows;
}

int run_curves(const CurvesArgs& args) {
  require_png(args.out);
  if (args.groups.empty() && args.runs.empty())
    throw InputError("plot curves: give at least one --group NAME=PATTERN or --run DIR");
  if (args.metrics.empty()) throw InputError("--metric: give at least one column");
  for (const auto& column : args.metrics) {
    if (column == "epoch") throw InputError("--metric epoch: that is the x axis");
    if (learner_metric(column)) continue;
    try {
      rl::epoch_value(rl::EpochRow{}, column);
    } catch (const std::invalid_argument& e) {
      std::string learner;
      for (const auto name : rl::kLearnerColumns)
        if (name != "epoch") learner += (learner.empty() ? "" : ", ") + std::string(name);
      throw InputError(std::string("--metric: ") + e.what() + "; or one of learner.csv's: " +
                       learner);
    }
  }
  if (args.x != "epoch" && args.x != "steps")
    throw InputError("--x '" + args.x + "': expected epoch or steps");
  if (!(args.smooth >= 0.0 && args.smooth < 1.0))
    throw InputError("--smooth " + rl::format_number(args.smooth) +
                                ": expected a weight in [0, 1) (0: no smoothing)");
  const auto [width_px, height_px] = render::parse_image_size(args.size);

  // Every run through the one epochs reader (the checks of summary and report) before
  // anything is drawn.
  const bool any_learner = std::any_of(args.metrics.begin(), args.metrics.end(), learner_metric);
  std::vector<rl::RunGroup> groups;
  // Per group, each run's learner.csv rows, for learner metrics.
  std::vector<std::vector<std::vector<rl::LearnerRow>>> learner;
  std::set<std::int64_t> steps_per_epoch;
  std::vector<render::CurveMark> marks;
  // Each --run is a group of one, named by its folder.
  std::vector<std::string> group_texts = args.groups;
  for (const auto& run : args.runs) {
    if (run.empty()) throw InputError("--run: empty path");
    if (!fs::is_directory(run)) throw InputError("--run " + run + ": no such run directory");
    std::string name = fs::path(run).lexically_normal().filename().string();
    if (name.empty()) name = fs::path(run).lexically_normal().parent_path().filename().string();
    group_texts.push_back(name + "=" + run);
  }
  const std::vector<NamedRuns> named = expand_groups(group_texts, false, "plot");
  std::vector<fs::path> all;
  for (const auto& g : named) all.insert(all.end(), g.runs.begin(), g.runs.end());
  // One error names every refused file.
  std::vector<rl::EpochsLog> logs = read_logs(all, RunReading::kCurves, "plot");
  std::size_t next = 0;
  for (const auto& [name, runs] : named) {
    rl::RunGroup g{name, {}};
    learner.emplace_back();
    for (const auto& run : runs) {
      if (any_learner) learner.back().push_back(learner_rows(run));
      rl::EpochsLog log = std::move(logs[next++]);
      steps_per_epoch.insert(log.steps_per_epoch);
      if (!args.no_changes) add_change_marks(run, log, args.x == "steps", groups.size(), marks);
      g.runs.push_back(std::move(log));
    }
    groups.push_back(std::move(g));
  }
  for (const auto& note : rl::comparability_notes(groups))
    std::fprintf(stderr, "fragaria plot: note: %s\n", note.c_str());

  std::vector<render::CurvePanel> panels;
  for (std::size_t p = 0; p < args.metrics.size(); ++p) {
    const std::string& column = args.metrics[p];
    render::CurvePanel panel;
    panel.y_label = y_label_of(column);
    panel.title = "(" + std::string(1, static_cast<char>('a' + p)) + ") " + panel_title_of(column);
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
      const rl::RunGroup& g = groups[gi];
      std::vector<std::vector<double>> xs, ys, raw_ys;
      for (std::size_t r = 0; r < g.runs.size(); ++r) {
        const auto& log = g.runs[r];
        std::vector<double> x, y;
        if (learner_metric(column)) {
          // An epoch without updates (before learning starts) has no loss: no point.
          const auto& rows = learner[gi][r];
          for (std::size_t i = 0; i < rows.size(); ++i) {
            const double v = rl::learner_value(rows[i], column);
            if (!std::isfinite(v)) continue;
            x.push_back(args.x == "epoch" ? static_cast<double>(i + 1)
                                          : static_cast<double>(rows[i].epoch));
            y.push_back(v);
          }
          if (x.empty())
            throw InputError(log.file.parent_path().string() + ": learner.csv has no " + column +
                             " yet (no epoch with updates)");
        }
        for (std::size_t i = 0; !learner_metric(column) && i < log.rows.size(); ++i) {
          x.push_back(args.x == "epoch" ? static_cast<double>(i + 1)
                                        : static_cast<double>(log.rows[i].epoch));
          y.push_back(rl::epoch_value(log.rows[i], column));
        }
        xs.push_back(std::move(x));
        // Each seed smoothed as TensorBoard smooths a run, then the mean and band over seeds.
        ys.push_back(render::smooth_ema(y, args.smooth));
        raw_ys.push_back(std::move(y));
      }
      // The legend says how many seeds there are and, where runs end early, how many go on.
      const bool one_run = static_cast<std::size_t>(&g - groups.data()) >= args.groups.size();
      std::vector<std::size_t> epochs_per_run;
      for (const auto& log : g.runs) epochs_per_run.push_back(log.rows.size());
      const std::string seeds = render::seeds_text(epochs_per_run);
      const std::string label = one_run ? g.name : g.name + " (" + seeds + ")";
      if (p == 0 && !one_run && seeds.find(" after epoch ") != std::string::npos)
        std::fprintf(stderr, "fragaria plot: note: group %s: %s; no band where one remains\n",
                     g.name.c_str(), seeds.c_str());
      render::CurveSeries series = render::mean_and_standard_error(label, xs, ys);
      if (args.smooth > 0.0)
        series.raw_mean = render::mean_and_standard_error(label, xs, raw_ys).mean;
      panel.series.push_back(std::move(series));
    }
    panels.push_back(std::move(panel));
  }
  render::CurveFigureOptions options;
  options.width_px = width_px;
  options.height_px = height_px;
  options.title = args.title;
  options.x_label = args.x == "steps" ? "environment steps"
                    : steps_per_epoch.size() == 1
                        ? "epoch (" + rl::with_thousands(std::to_string(*steps_per_epoch.begin())) +
                              " environment steps each)"
                        : "epoch";
  options.legend_title = args.legend_title;
  options.note = args.groups.empty()
                     ? "lines: one run each"
                     : "lines: mean over seeds; bands: +/- standard error, sd (ddof 0) / sqrt(n)";
  const bool uneven = std::any_of(groups.begin(), groups.end(), [](const rl::RunGroup& g) {
    return std::any_of(g.runs.begin(), g.runs.end(), [&](const rl::EpochsLog& log) {
      return log.rows.size() != g.runs.front().rows.size();
    });
  });
  if (!args.groups.empty() && uneven) options.note += "; no band where one seed remains";
  if (args.smooth > 0.0)
    options.note += "\nsmoothed: each seed's EMA, weight " + rl::format_number(args.smooth) +
                    " (as TensorBoard); faint: the unsmoothed mean";
  if (!marks.empty())
    options.note += "\ndashed: the runs' live changes and fork points (events.jsonl)";
  const std::size_t marked = marks.size();
  const std::size_t fork_marks = static_cast<std::size_t>(
      std::count_if(marks.begin(), marks.end(),
                    [](const render::CurveMark& m) { return m.label.rfind("fork of ", 0) == 0; }));
  options.marks = std::move(marks);
  // One column is one plot with the figure's title; several are panels (a), (b), ... under it.
  if (panels.size() == 1) {
    panels[0].title = args.title;
    options.title.clear();
  }
  const render::Image image = render::plot_curve_panels(panels, options);
  render::write_png(image, args.out);
  std::string forks;
  if (fork_marks > 0)
    forks = ", " + std::to_string(fork_marks) + " fork point" + (fork_marks == 1 ? "" : "s");
  std::printf("wrote %s (%dx%d, %zu group%s, %zu panel%s, %zu live change%s%s marked)\n",
              args.out.c_str(), image.width, image.height, groups.size(),
              groups.size() == 1 ? "" : "s", panels.size(), panels.size() == 1 ? "" : "s",
              marked - fork_marks, marked - fork_marks == 1 ? "" : "s", forks.c_str());
  return 0;
}

// ---- confusion ----------------------------------------------------------------------------

struct ConfusionArgs {
  std::string run;
  std::string out;
  double threshold_rad = 0.05;
  bool picks_only = false;
  std::string size = "760x620";
  std::string title;
};

int run_confusion(const ConfusionArgs& args) {
  require_png(args.out);
  if (!(args.threshold_rad > 0.0))
    throw InputError("--threshold: expected a positive angle (rad)");
  const auto contacts = read_run_rows(args.run, rl::kContactsFile, "contacts",
                                      [](const fs::path& f) { return rl::read_contacts(f); });
  std::vector<bool> is_target;
  std::vector<double> angle_error;
  for (const rl::ContactRow& c : contacts) {
    if (args.picks_only && !c.picked) continue;
    is_target.push_back(c.target);
    angle_error.push_back(c.angle_error);
  }
  const render::ConfusionCounts counts =
      render::count_confusion(is_target, angle_error, args.threshold_rad);
  render::ConfusionFigureOptions options;
  std::tie(options.width_px, options.height_px) = render::parse_image_size(args.size);
  options.threshold_rad = args.threshold_rad;
  options.title = args.title;
  const render::Image image = render::plot_confusion(counts, options);
  render::write_png(image, args.out);
  std::printf("wrote %s: target %lld / %lld, non-target %lld / %lld (below / at or above %g rad)\n",
              args.out.c_str(), counts.cells[0][0], counts.cells[0][1], counts.cells[1][0],
              counts.cells[1][1], args.threshold_rad);
  return 0;
}

}  // namespace

void add_plot_command(CLI::App& cli, Runner& run) {
  CLI::App* plot = cli.add_subcommand("plot", "Draw the paper's figures from run directories");
  plot->require_subcommand(1);

  auto grasp = std::make_shared<GraspArgs>();
  CLI::App* g =
      plot->add_subcommand("grasp", "Figure 7: final grasp points in 3D with projections");
  g->add_option("--run", grasp->run, "One run directory");
  g->add_option("--runs", grasp->runs, "Several run directories, one panel each ((a), (b), ...)");
  g->add_option("--titles", grasp->titles, "Panel titles (default: the run folders' names)");
  g->add_option("--columns", grasp->columns, "Panels per row")->capture_default_str();
  g->add_option("--panel-size", grasp->panel_size, "Size of one panel WIDTHxHEIGHT")
      ->capture_default_str();
  g->add_option("--target-margin", grasp->target_margin_m,
                "Grow the target region by this much (m)");
  g->add_option("--out", grasp->out, "Output PNG")->required();
  g->callback([grasp, &run] { run = [grasp] { return run_grasp(*grasp); }; });

  auto curves = std::make_shared<CurvesArgs>();
  CLI::App* c = plot->add_subcommand(
      "curves",
      "Figures 6 and 9: per epoch, the mean over seeds with a standard-error band (sd with ddof "
      "0, as the tables), one line per group; (a) success rate and (b) reward by default");
  c->add_option("--group", curves->groups,
                "NAME=PATTERN[,PATTERN...]: one line (a method, or a K of Figure 9); each "
                "PATTERN a run folder or a glob(3) pattern of them (quote it); a folder of run "
                "folders counts as all of them; ours or the authors' logs");
  c->add_option("--run", curves->runs,
                "DIR: one run, its own line named by its folder (repeatable: a fork beside its "
                "parent, with the fork point and each run's changes marked)");
  c->add_option("--metric", curves->metrics,
                "columns, one panel each ((a), (b), ...): epochs.csv's success_rate, reward, "
                "angle_error, ... (the authors' names too) or learner.csv's critic_loss, "
                "actor_loss, alpha_loss, entropy, dl2_term, alpha, lambda, updates, "
                "epoch_updates, steps_per_s, updates_per_s")
      ->delimiter(',')
      ->capture_default_str();
  c->add_option("--x", curves->x, "x axis: epoch or steps (environment steps)")
      ->capture_default_str();
  c->add_option("--size", curves->size, "Size of one panel WIDTHxHEIGHT")->capture_default_str();
  c->add_option("--title", curves->title, "Figure title");
  c->add_option("--legend-title", curves->legend_title,
                "A heading over the legend, e.g. K for Figure 9's groups");
  c->add_option("--smooth", curves->smooth,
                "EMA smoothing weight in [0, 1), as TensorBoard's (e.g. 0.6): each seed "
                "smoothed, the unsmoothed mean drawn faint; 0: none")
      ->capture_default_str();
  c->add_flag("--no-changes", curves->no_changes,
              "do not mark the runs' live changes (events.jsonl) on the x axis");
  c->add_option("--out", curves->out, "Output PNG")->required();
  c->callback([curves, &run] { run = [curves] { return run_curves(*curves); }; });

  auto confusion = std::make_shared<ConfusionArgs>();
  CLI::App* m =
      plot->add_subcommand("confusion", "Figure 8: contacts by target fruit and angle error");
  m->add_option("--run", confusion->run, "Run directory (reads contacts.csv)")->required();
  m->add_option("--threshold", confusion->threshold_rad, "Angle-error threshold (rad)")
      ->capture_default_str();
  m->add_flag("--picks-only", confusion->picks_only, "Count only contacts that ended in a pick");
  m->add_option("--size", confusion->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  m->add_option("--title", confusion->title, "Figure title");
  m->add_option("--out", confusion->out, "Output PNG")->required();
  m->callback([confusion, &run] { run = [confusion] { return run_confusion(*confusion); }; });
}

}  // namespace fragaria::app
