// fragaria sweep plan|run|submit|status (and task, what a Slurm array task
// runs): many training runs of one protocol, locally or on a Slurm cluster.
// See docs/sweeps.md.
#include <signal.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "rl/experiment/sweep.h"
#include "rl/experiment/sweep_runner.h"

#ifdef FRAGARIA_HAS_TRAINER
#include "rl/experiment/experiment_config.h"
#include "sim/input/input_error.h"
#endif

namespace fragaria::app {
namespace {
namespace fs = std::filesystem;

struct SweepOptions {
  // plan
  std::string methods = "tqc,tqc+dl2,tqc+gfwn,drfw-tqc,sac,ddpg";
  std::string seeds = "0-29";
  std::string scene, config, out, transfer_from;
  std::vector<std::string> sets, grids;
  // run / submit / status / task
  std::string dir;
  int jobs = 0;
  bool retry_failed = false;
  bool all = false;
  bool dry_run = false;
  int index = -1;
  rl::SbatchOptions sbatch;
};

std::atomic<int> g_stop_requests{0};
void on_stop_signal(int) {
  g_stop_requests.fetch_add(1);
}

// The configuration of one run, resolved the way `fragaria train` would: defaults, the
// scene's task sections, then each override, every value and rule checked.
rl::ResolvedConfig resolve_overrides(const std::string& config_file,
                                     const std::vector<rl::Override>& overrides) {
#ifdef FRAGARIA_HAS_TRAINER
  // The same resolution and checks as `fragaria train --config` (the scene's task
  // sections included); the runs start in the planning folder, so paths are read from here.
  rl::ConfigSources sources;
  sources.config_file = config_file;
  sources.assignments = overrides;
  const rl::BoundConfig b(rl::resolve_config(sources));
  return {b.settings.to_toml(), b.config.train.epochs, b.config.train.steps_per_epoch};
#else
  if (!config_file.empty())
    throw InputError("--config " + config_file +
                     ": this build has no trainer to resolve a configuration file with");
  return rl::overrides_only_config(overrides);
#endif
}

int plan(const SweepOptions& o) {
  if (o.out.empty()) throw InputError("sweep plan: --out DIR is required");
  rl::SweepPlanRequest req;
  req.methods = rl::parse_name_list(o.methods, "--methods");
  req.seeds = rl::parse_seed_list(o.seeds, "--seeds");
  if (!o.scene.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(o.scene, ec)) {
      throw InputError("--scene " + o.scene + ": no such file");
    }
    req.scene = fs::absolute(o.scene).lexically_normal().string();  // runs may start elsewhere
  }
  if (!o.config.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(o.config, ec)) throw InputError("--config " + o.config + ": no such file");
    req.config_file = fs::absolute(o.config).lexically_normal().string();
  }
  req.workdir = fs::current_path().string();
  req.sets = o.sets;
  for (const auto& g : o.grids) req.grid.push_back(rl::parse_grid_axis(g, "--grid"));
  std::optional<rl::SweepManifest> source;
  if (!o.transfer_from.empty()) source = rl::read_manifest(o.transfer_from);
  const auto resolve = [&req](const std::vector<rl::Override>& overrides) {
    return resolve_overrides(req.config_file, overrides);
  };
  rl::SweepManifest m =
      rl::plan_sweep(req, resolve, source ? &*source : nullptr, o.transfer_from);
#ifndef FRAGARIA_HAS_TRAINER
  m.configs_resolved = false;
  std::fprintf(stderr,
               "fragaria sweep plan: this build has no trainer: the configurations hold the "
               "overrides only and were not checked\n");
#endif
  rl::write_sweep_directory(o.out, m);
  std::int64_t steps = 0;
  for (const auto& r : m.runs) steps += r.total_steps();
  std::printf("planned %zu runs (%zu methods x %zu seeds%s), %lld environment steps, in %s\n",
              m.runs.size(), m.methods.size(), m.seeds.size(), m.grid.empty() ? "" : " x grid",
              static_cast<long long>(steps), o.out.c_str());
  if (source)
    std::printf("each run starts from its same-seed run of %s\n", o.transfer_from.c_str());
  std::printf("run it with: fragaria sweep run %s   (or: fragaria sweep submit %s)\n",
              o.out.c_str(), o.out.c_str());
  return 0;
}

int run_local(const SweepOptions& o) {
  rl::read_manifest(o.dir);  // bad directory: exit 2 before anything starts
  if (o.jobs < 0)
    throw InputError("--jobs " + std::to_string(o.jobs) + ": expected 1 or more");
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  rl::LocalRunOptions opt;
  opt.jobs = o.jobs;
  opt.retry_failed = o.retry_failed;
  opt.tty = ::isatty(STDOUT_FILENO);
  opt.stop_requests = &g_stop_requests;
  const int code = rl::run_sweep_local(o.dir, opt);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  if (code == 1) {
    const rl::SweepStatus st = rl::sweep_status(o.dir, false);
    std::printf("%s", rl::format_status(st, false).c_str());
  }
  return code;
}

}  // namespace

void add_sweep_command(CLI::App& cli, Runner& run) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = cli.add_subcommand(
      "sweep", "Many training runs of one protocol (methods x seeds x grid), locally or on Slurm");
  cmd->require_subcommand(1);

  CLI::App* p = cmd->add_subcommand("plan", "Write a sweep directory: a manifest of every run");
  p->add_option("--methods", o->methods, "Comma-separated train.algo variants")
      ->capture_default_str();
  p->add_option("--seeds", o->seeds, "Seeds: ranges and lists such as 0-29 or 0,3,5-7")
      ->capture_default_str();
  p->add_option("--scene", o->scene, "Scene file of every run (default: the trainer's)");
  p->add_option("--config", o->config,
                "A configuration file under every run's method, seed, --set and --grid values, "
                "as `train --config` reads it (e.g. scenes/configs/authors.toml)");
  p->add_option("--out", o->out, "Sweep directory to create")->required();
  p->add_option("--set", o->sets, "Setting of every run: section.key=value (repeatable)");
  p->add_option("--grid", o->grids,
                "Cross the runs with values of a setting: section.key=v1,v2,... (repeatable)");
  p->add_option("--transfer-from", o->transfer_from,
                "Sweep directory whose same-method, same-seed runs each run starts from");
  p->callback([o, &run] { run = [o] { return plan(*o); }; });

  CLI::App* r = cmd->add_subcommand(
      "run", "Run the sweep here: N trainers at once; stop and start again at any time");
  r->add_option("dir", o->dir, "Sweep directory")->required();
  r->add_option("--jobs,-j", o->jobs, "Trainer processes at once (default: one per core)")
      ->check(integer_at_least(1, "trainer processes"));
  r->add_flag("--retry-failed", o->retry_failed, "Start failed runs again");
  r->callback([o, &run] { run = [o] { return run_local(*o); }; });

  CLI::App* s = cmd->add_subcommand(
      "submit", "Submit the unfinished runs as a Slurm job array (sbatch), requeue-safe");
  s->add_option("dir", o->dir, "Sweep directory")->required();
  s->add_option("--partition", o->sbatch.partition, "Slurm partition");
  s->add_option("--time", o->sbatch.time_limit,
                "Time limit of each task (Slurm's forms: MM, HH:MM:SS, D-HH:MM, ...)")
      ->check(matches(R"(^(\d+-)?\d+(:\d{1,2}){0,2}$)", "a Slurm time such as 12:00:00 or 1-00:00"));
  s->add_option("--cpus-per-task", o->sbatch.cpus_per_task, "CPUs of each task")
      ->capture_default_str();
  s->add_option("--mem", o->sbatch.mem, "Memory of each task (e.g. 4G)")
      ->check(matches(R"(^\d+[KMGT]?$)", "a Slurm memory size such as 4000, 4G or 512M"));
  s->add_option("--max-parallel", o->sbatch.max_parallel, "At most N tasks at once (%N)");
  s->add_option("--job-name", o->sbatch.job_name, "Slurm job name")->capture_default_str();
  s->add_option("--sbatch-option", o->sbatch.extra, "A further #SBATCH option (repeatable)");
  s->add_flag("--dry-run", o->dry_run, "Write the script, do not submit it");
  s->add_flag("--retry-failed", o->retry_failed, "Submit runs whose trainer failed too");
  s->callback([o, &run] {
    run = [o] {
      if (o->sbatch.cpus_per_task < 1)
        throw InputError("--cpus-per-task: expected 1 or more");
      const rl::SubmitResult res = rl::submit_sweep(o->dir, o->sbatch, o->dry_run, o->retry_failed);
      if (res.indices.empty()) {
        std::printf(
            "nothing to submit: every run is done, queued, running or failed "
            "(--retry-failed submits those)\n");
        return 0;
      }
      std::printf("%s %zu runs (array %s)%s%s: %s\n", o->dry_run ? "wrote" : "submitted",
                  res.indices.size(), rl::array_spec(res.indices).c_str(),
                  res.dependency.empty() ? "" : ", dependency ", res.dependency.c_str(),
                  res.script.c_str());
      if (!res.job_id.empty()) std::printf("job %s\n", res.job_id.c_str());
      return 0;
    };
  });

  CLI::App* st = cmd->add_subcommand("status", "Done / running / pending / failed, with reasons");
  st->add_option("dir", o->dir, "Sweep directory")->required();
  st->add_flag("--all", o->all, "List the finished runs too");
  st->callback([o, &run] {
    run = [o] {
      const rl::SweepStatus status = rl::sweep_status(o->dir, true);
      std::printf("%s", rl::format_status(status, o->all).c_str());
      return 0;
    };
  });

  CLI::App* t = cmd->add_subcommand(
      "task", "Start or resume one run of the sweep (what each Slurm array task runs)");
  t->add_option("dir", o->dir, "Sweep directory")->required();
  t->add_option("--index", o->index, "Run index (the array task id)")->required();
  t->callback([o, &run] {
    run = [o] {
      std::string backend = "task";
      if (const char* j = std::getenv("SLURM_ARRAY_JOB_ID")) {
        backend = std::string("slurm ") + j + "_" + std::to_string(o->index);
      }
      return rl::run_sweep_task(o->dir, o->index, backend);
    };
  });
}

}  // namespace fragaria::app
