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
#include "rl/agents/agent.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/live_params.h"
#include "rl/experiment/trainer.h"

namespace fragaria::app {
namespace {

struct TrainOptions {
  std::string scene, algo, out, config_file, resume, transfer_from, schedule_file;
  std::string transfer = "networks,buffer";
  std::vector<std::string> sets;
  std::int64_t seed = -1;
  std::int64_t steps = 0;
  int epochs = 0;
  int threads = 0;
  bool list_settings = false;
};

// The one place a signal handler can reach: the control block of the run in progress.
std::atomic<rl::RunControl*> g_interrupt_target{nullptr};

void on_interrupt(int) {
  if (rl::RunControl* c = g_interrupt_target.load()) c->stop.store(true);
}

// Builds the resolved configuration text: defaults, --config, the named
// options, then every --set in order.
std::string resolve_config(const TrainOptions& o) {
  rl::BoundConfig b;
  if (!o.config_file.empty()) b.settings.load_toml_file(o.config_file);
  if (!o.scene.empty()) b.settings.set("train.scene", o.scene, "--scene");
  if (!o.algo.empty()) b.settings.set("train.algo", o.algo, "--algo");
  if (o.seed >= 0) b.settings.set("train.seed", std::to_string(o.seed), "--seed");
  if (o.epochs > 0) b.settings.set("train.epochs", std::to_string(o.epochs), "--epochs");
  if (o.threads > 0) b.settings.set("train.threads", std::to_string(o.threads), "--threads");
  for (const auto& s : o.sets) {
    auto [key, value] = rl::split_assignment(s, "--set");
    b.settings.set(key, value, "--set");
  }
  if (o.steps > 0) {
    // Total steps: whole epochs of steps_per_epoch; a shorter run is one epoch.
    auto& t = b.config.train;
    if (o.steps < t.steps_per_epoch) {
      t.steps_per_epoch = static_cast<int>(o.steps);
      t.epochs = 1;
    } else {
      t.epochs = static_cast<int>((o.steps + t.steps_per_epoch - 1) / t.steps_per_epoch);
    }
  }
  // Check the variant name now, with the list of valid ones.
  rl::agents::config_for_variant(b.config.train.algo);
  return b.settings.to_toml();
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
  cmd->add_option("--seed", o->seed, "Seed of every random generator of the run");
  cmd->add_option("--out", o->out, "Run directory to create (must not exist)");
  cmd->add_option("--steps", o->steps, "Total environment steps (whole epochs)");
  cmd->add_option("--epochs", o->epochs, "Number of epochs");
  cmd->add_option("--threads", o->threads, "Threads for the network products (1 or 2)");
  cmd->add_option("--config", o->config_file, "TOML file with any of the settings");
  cmd->add_option("--set", o->sets, "Override one setting: section.key=value (repeatable)");
  cmd->add_option("--schedule", o->schedule_file,
                  "Live changes to apply: lines of 'STEP key=value'");
  cmd->add_option("--resume", o->resume, "Continue a stopped or killed run from its checkpoint");
  cmd->add_option("--transfer-from", o->transfer_from,
                  "Start from a finished run's networks and replay buffer");
  cmd->add_option("--transfer", o->transfer, "What to transfer: networks,buffer (or one)");
  cmd->add_flag("--list-settings", o->list_settings, "Print every setting with its default and exit");
  cmd->callback([o, &run] {
    run = [o]() -> int {
      if (o->list_settings) {
        rl::BoundConfig b;
        std::cout << b.settings.to_toml();
        return 0;
      }
      std::vector<rl::ParamChange> schedule;
      if (!o->schedule_file.empty()) schedule = rl::read_schedule(o->schedule_file);
      std::unique_ptr<rl::Trainer> trainer;
      if (!o->resume.empty()) {
        if (!o->out.empty() || !o->sets.empty() || !o->config_file.empty()) {
          throw std::invalid_argument(
              "--resume continues a run with its own configuration; --out, --config and --set "
              "do not apply");
        }
        trainer = rl::Trainer::resume(o->resume, std::move(schedule));
      } else {
        if (o->out.empty()) throw std::invalid_argument("--out DIR is required for a new run");
        rl::TransferOptions transfer;
        if (!o->transfer_from.empty()) {
          transfer.from = o->transfer_from;
          transfer.networks = o->transfer.find("networks") != std::string::npos;
          transfer.buffer = o->transfer.find("buffer") != std::string::npos;
          for (const auto& part : CLI::detail::split(o->transfer, ',')) {
            if (part != "networks" && part != "buffer") {
              throw std::invalid_argument("--transfer '" + o->transfer +
                                          "': expected networks, buffer or networks,buffer");
            }
          }
        }
        trainer = rl::Trainer::create(resolve_config(*o), o->out, transfer, std::move(schedule));
      }
      return run_training(*trainer);
    };
  });
}

}  // namespace fragaria::app
