// What the TUI costs per frame: copying a full trainer snapshot (the only work done under
// the trainer's lock, ten times a second), the charts and the scene views. Compared with
// the 100 ms between frames, these bound the TUI's share of a core.
#include <benchmark/benchmark.h>

#include "app/tui/charts.h"
#include "app/tui/views.h"
#include "app/tui/scene_editor.h"
#include "rl/experiment/trainer.h"

namespace {

using namespace fragaria;

// The largest snapshot of the paper's protocol: 111 epochs, 20 episodes, 50 event lines.
rl::TrainerSnapshot full_snapshot() {
  rl::TrainerSnapshot s;
  s.algo = "drfw-tqc";
  s.scene = "scenes/four.toml";
  for (int i = 0; i < 111; ++i) {
    rl::EpochRow r;
    r.epoch = 1980 * (i + 1);
    r.success_rate = i / 111.0;
    s.epochs.push_back(r);
  }
  for (int i = 0; i < 20; ++i) s.recent_episodes.push_back(rl::EpisodeRecord{});
  for (int i = 0; i < 50; ++i) {
    s.recent_events.push_back(
        "{\"step\":4000,\"type\":\"param\",\"key\":\"reward.delta1\",\"value\":80,\"previous\":"
        "100}");
  }
  s.change_steps = {4000, 8000, 12000};
  return s;
}

void BM_SnapshotCopy(benchmark::State& state) {
  const rl::TrainerSnapshot s = full_snapshot();
  for (auto _ : state) {
    rl::TrainerSnapshot copy = s;
    benchmark::DoNotOptimize(copy);
  }
}
BENCHMARK(BM_SnapshotCopy);

void BM_TwoCharts(benchmark::State& state) {
  app::tui::EpochChart chart;
  chart.series.resize(1);
  for (int i = 0; i < 111; ++i) chart.series[0].values.push_back(i / 111.0);
  chart.series[0].change_epochs = {2, 4, 6};
  chart.smoothing = 0.6;
  app::tui::Canvas canvas(95, 40);
  for (auto _ : state) {
    app::tui::draw_epoch_chart(canvas, {0, 0, 20, 95}, chart);
    app::tui::draw_epoch_chart(canvas, {20, 0, 20, 95}, chart);
    benchmark::DoNotOptimize(canvas.at(0, 0));
  }
}
BENCHMARK(BM_TwoCharts);

// The whole dashboard drawn into a canvas at 160x48, as the front end does every frame.
void BM_DashboardFrame(benchmark::State& state) {
  const rl::TrainerSnapshot s = full_snapshot();
  app::tui::TuiModel model;
  model.has_session = true;
  model.smoothing = 0.6;
  app::tui::ViewFacts facts;
  facts.snap = &s;
  for (auto _ : state) {
    app::tui::Canvas canvas(160, 48);
    app::tui::draw_screen(canvas, model, facts);
    benchmark::DoNotOptimize(canvas.at(0, 0));
  }
}
BENCHMARK(BM_DashboardFrame);

void BM_SceneViews(benchmark::State& state) {
  sim::SceneSpec spec;
  for (int i = 0; i < 8; ++i) {
    sim::FruitSpec f;
    f.position_m = {0.6, -0.25 + 0.07 * i, 0.3};
    spec.fruits.push_back(f);
  }
  spec.leaves.resize(4);
  const auto editor = app::tui::make_scene_editor(spec, "");
  for (auto _ : state) {
    benchmark::DoNotOptimize(app::tui::top_view(editor, 85, 18));
    benchmark::DoNotOptimize(app::tui::side_view(editor, 85, 18));
  }
}
BENCHMARK(BM_SceneViews);

void BM_SceneCheck(benchmark::State& state) {
  // Run after every edit key (problems in place).
  sim::SceneSpec spec;
  for (int i = 0; i < 8; ++i) {
    sim::FruitSpec f;
    f.position_m = {0.6, -0.25 + 0.07 * i, 0.3};
    spec.fruits.push_back(f);
  }
  for (auto _ : state) benchmark::DoNotOptimize(sim::check_scene(spec));
}
BENCHMARK(BM_SceneCheck);

}  // namespace

BENCHMARK_MAIN();
