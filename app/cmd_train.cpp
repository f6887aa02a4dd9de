// fragaria train: one training run of the paper's protocol (or a resumed or
// transferred one), with a progress display and clean stops on SIGINT.
#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "sim/input/input_error.h"
#include "sim/input/settings.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/live_params.h"
#include "rl/experiment/trainer.h"

namespace fragaria::app {
namespace {

struct TrainOptions {
  std::string scene, algo, out, config_file, resume, transfer_from, schedule_file, fork;
  std::string transfer = "networks,buffer";
  std::vector<std::string> sets;
  std::int64_t seed = 0, steps = 0;
  int epochs = 0, threads = 0, at_epoch = 0;
  bool list_settings = false;
  // Which of the numeric options were given (their values are checked only then).
  const CLI::Option *seed_given = nullptr, *steps_given = nullptr, *epochs_given = nullptr,
                    *threads_given = nullptr, *at_given = nullptr;
};

// The numeric options given on the command line must be in range; CLI11's own range
// messages print the type's limits, so these are checked here.
void check_numbers(const TrainOptions& o) {
  auto bad = [](const std::string& option, long long value, const char* expected) {
    throw InputError(option + " " + std::to_string(value) + ": expected " + expected);
  };
  if (o.seed_given->count() > 0 && o.seed < 0) bad("--seed", o.seed, "0 or more");
  if (o.steps_given->count() > 0 && o.steps < 1) bad("--steps", o.steps, "1 or more steps");
  if (o.epochs_given->count() > 0 && o.epochs < 1) bad("--epochs", o.epochs, "1 or more epochs");
  if (o.threads_given->count() > 0 && (o.threads < 1 || o.threads > 64))
    bad("--threads", o.threads, "1 to 64");
  if (o.steps_given->count() > 0 && o.epochs_given->count() > 0 && o.steps % o.epochs != 0) {
    throw InputError("--steps " + std::to_string(o.steps) + " --epochs " +
                                std::to_string(o.epochs) +
                                ": --steps must be a multiple of --epochs (each epoch has "
                                "the same number of steps)");
  }
}

// The one place a signal handler can reach: the control block of the run in progress.
std::atomic<rl::RunControl*> g_interrupt_target{nullptr};

void on_interrupt(int) {
  if (rl::RunControl* c = g_interrupt_target.load()) c->stop.store(true);
}

// The resolved configuration (rl::resolve_config: defaults < the scene's task sections <
// --config < the named options and every --set, in order), then --steps.
rl::ExperimentConfig resolve(const TrainOptions& o) {
  rl::ConfigSources sources;
  sources.config_file = o.config_file;
  auto& a = sources.assignments;
  if (!o.scene.empty()) a.push_back({"train.scene", o.scene, "--scene"});
  if (!o.algo.empty()) a.push_back({"train.algo", o.algo, "--algo"});
  if (o.seed_given->count() > 0) a.push_back({"train.seed", std::to_string(o.seed), "--seed"});
  if (o.epochs_given->count() > 0)
    a.push_back({"train.epochs", std::to_string(o.epochs), "--epochs"});
  if (o.threads_given->count() > 0)
    a.push_back({"train.threads", std::to_string(o.threads), "--threads"});
  for (const auto& s : o.sets) {
    auto [key, value] = input::split_assignment(s, "--set");
    a.push_back({key, value, "--set"});
  }
  rl::BoundConfig b(rl::resolve_config(sources));
  if (o.steps_given->count() > 0) {
    const auto& t = b.config.train;
    std::int64_t steps_per_epoch = t.steps_per_epoch, epochs = t.epochs;
    if (o.epochs_given->count() > 0) {
      // Both: that many epochs sharing the steps.
      steps_per_epoch = o.steps / o.epochs;
    } else if (o.steps < t.steps_per_epoch) {
      // Total steps: whole epochs of steps_per_epoch; a shorter run is one epoch.
      steps_per_epoch = o.steps;
      epochs = 1;
    } else {
      epochs = (o.steps + t.steps_per_epoch - 1) / t.steps_per_epoch;
    }
    b.settings.set("train.steps_per_epoch", std::to_string(steps_per_epoch), "--steps");
    b.settings.set("train.epochs", std::to_string(epochs), "--steps");
  }
  return b.config;
}

int run_training(rl::Trainer& trainer) {
  rl::RunControl control;
  g_interrupt_target.store(&control);
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const bool tty = ::isatty(STDERR_FILENO);
  auto progress = [&](const rl::ProgressState& p, bool epoch_end) {
    if (tty) {
      std::fprintf(stderr, "\r%s\x1b[K", rl::progress_line(p, 110).c_str());
      std::fflush(stderr);
    } else if (epoch_end) {
      std::printf("%s\n", rl::epoch_line(p).c_str());
      std::fflush(stdout);
    }
  };
  const rl::RunState state = trainer.run(control, progress);
  g_interrupt_target.store(nullptr);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  if (tty) std::fprintf(stderr, "\n");
  const std::string dir = trainer.run_dir().string();
  switch (state) {
    case rl::RunState::Finished:
      std::printf("finished: %lld steps; run directory %s\n",
                  static_cast<long long>(trainer.step()), dir.c_str());
      return 0;
    case rl::RunState::Stopped:
      std::printf("stopped at step %lld with a checkpoint; continue with: fragaria train --resume %s\n",
                  static_cast<long long>(trainer.step()), dir.c_str());
      return 130;
    case rl::RunState::Failed:
      std::fprintf(stderr, "fragaria train: %s\n", trainer.failure().c_str());
      return 1;
    default:
      return 1;
  }
}

}  // namespace

void add_train_command(CLI::App& cli, Runner& run) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = cli.add_subcommand(
      "train", "Train a learner on a scene (the paper's protocol by default: 111 epochs of 1,980 steps)");
  cmd->add_option("--scene", o->scene, "Scene file (TOML), e.g. scenes/four.toml");
  cmd->add_option("--algo", o->algo, "tqc, tqc+dl2, tqc+gfwn, drfw-tqc, sac or ddpg");
  o->seed_given = cmd->add_option("--seed", o->seed, "Seed of every random generator of the run");
  cmd->add_option("--out", o->out, "Run directory to create (must not exist)");
  o->steps_given = cmd->add_option(
      "--steps", o->steps,
      "Total environment steps: whole epochs of train.steps_per_epoch (one shorter epoch "
      "below that), or with --epochs, that many epochs sharing the steps");
  o->epochs_given = cmd->add_option("--epochs", o->epochs, "Number of epochs");
  o->threads_given = cmd->add_option(
      "--threads", o->threads, "Learner threads, 1 to 64 (default: train.threads, 0 = automatic: the "
      "cores this process may use, at most 2; `sweep run` gives each of its runs the cores over "
      "its jobs)");
  cmd->add_option("--config", o->config_file, "TOML file with any of the settings");
  cmd->add_option("--set", o->sets, "Override one setting: section.key=value (repeatable)");
  cmd->add_option("--schedule", o->schedule_file,
                  "Live changes to apply: lines of 'STEP key=value'");
  cmd->add_option("--resume", o->resume, "Continue a stopped or killed run from its checkpoint");
  cmd->add_option("--fork", o->fork,
                  "Start a new run (--out) from a checkpoint of this run, with --set changes "
                  "applied there as live changes");
  o->at_given = cmd->add_option("--at", o->at_epoch,
                                "With --fork: the checkpoint of the end of this epoch (kept with "
                                "train.keep_checkpoints; default: the latest checkpoint)");
  cmd->add_option("--transfer-from", o->transfer_from,
                  "Start from a finished run's networks and replay buffer");
  cmd->add_option("--transfer", o->transfer, "What to transfer: networks,buffer (or one)");
  cmd->add_flag("--list-settings", o->list_settings,
                "Print every setting (default, range, unit, live, applies to) and exit");
  cmd->callback([o, &run] {
    run = [o]() -> int {
      if (o->list_settings) {
        std::cout << rl::settings_reference();
        return 0;
      }
      check_numbers(*o);
      std::vector<rl::ParamChange> schedule;
      if (!o->schedule_file.empty()) schedule = rl::read_schedule(o->schedule_file);
      std::unique_ptr<rl::Trainer> trainer;
      if (o->at_given->count() > 0 && o->fork.empty())
        throw InputError("--at EPOCH: only with --fork DIR");
      if (!o->fork.empty()) {
        const bool other = !o->resume.empty() || !o->config_file.empty() || !o->scene.empty() ||
                           !o->algo.empty() || !o->transfer_from.empty() ||
                           o->seed_given->count() > 0 || o->steps_given->count() > 0 ||
                           o->epochs_given->count() > 0;
        if (other) {
          throw InputError(
              "--fork continues another run with its configuration and --set's live changes; "
              "--resume, --scene, --algo, --seed, --steps, --epochs, --config and "
              "--transfer-from do not apply (--out, --at, --set, --schedule and --threads do)");
        }
        if (o->out.empty()) throw InputError("--fork: --out DIR is required (the new run)");
        if (o->at_given->count() > 0 && o->at_epoch < 1)
          throw InputError("--at " + std::to_string(o->at_epoch) + ": expected an epoch, 1 or more");
        rl::ForkOptions fork;
        fork.parent = o->fork;
        if (o->at_given->count() > 0) fork.at_epoch = o->at_epoch;
        for (const auto& s : o->sets) fork.settings.push_back(input::split_assignment(s, "--set"));
        if (o->threads_given->count() > 0) fork.threads = o->threads;
        trainer = rl::Trainer::fork(fork, o->out, std::move(schedule));
        std::printf("forked %s at step %lld into %s\n", o->fork.c_str(),
                    static_cast<long long>(trainer->step()), o->out.c_str());
        std::fflush(stdout);
      } else if (!o->resume.empty()) {
        const bool other = !o->out.empty() || !o->sets.empty() || !o->config_file.empty() ||
                           !o->scene.empty() || !o->algo.empty() || !o->transfer_from.empty() ||
                           o->seed_given->count() > 0 || o->steps_given->count() > 0 ||
                           o->epochs_given->count() > 0 || o->threads_given->count() > 0;
        if (other) {
          throw InputError(
              "--resume continues a run with its own configuration; --out, --scene, --algo, "
              "--seed, --steps, --epochs, --threads, --config, --set and --transfer-from do not "
              "apply (--schedule does)");
        }
        trainer = rl::Trainer::resume(o->resume, std::move(schedule));
        if (trainer->state() == rl::RunState::Finished) {
          std::printf("%s: finished already at step %lld: nothing to do\n", o->resume.c_str(),
                      static_cast<long long>(trainer->step()));
          return 0;
        }
      } else {
        if (o->out.empty()) throw InputError("--out DIR is required for a new run");
        rl::TransferOptions transfer;
        if (!o->transfer_from.empty()) {
          transfer.from = o->transfer_from;
          transfer.networks = o->transfer.find("networks") != std::string::npos;
          transfer.buffer = o->transfer.find("buffer") != std::string::npos;
          for (const auto& part : CLI::detail::split(o->transfer, ',')) {
            if (part != "networks" && part != "buffer") {
              throw InputError("--transfer '" + o->transfer +
                                          "': expected networks, buffer or networks,buffer");
            }
          }
        }
        trainer = rl::Trainer::create(resolve(*o), o->out, transfer, std::move(schedule));
      }
      return run_training(*trainer);
    };
  });
}

}  // namespace fragaria::app
