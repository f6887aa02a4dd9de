// The fragaria subcommands. Each add_*_command registers one subcommand on the
// command line; when it is chosen, its callback stores the work to run in `run`.
// Bad input is reported by throwing fragaria::InputError (sim/input/input_error.h; exit 2);
// any other failure is exit 1.
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace fragaria::app {

using Runner = std::function<int()>;

// fragaria scene check FILE (app/cmd_scene.cpp)
void add_scene_command(CLI::App& cli, Runner& run);
// fragaria train (app/cmd_train.cpp)
void add_train_command(CLI::App& cli, Runner& run);
// fragaria eval (app/cmd_eval.cpp)
void add_eval_command(CLI::App& cli, Runner& run);
// fragaria report: Tables 1 to 3 from groups of run directories (app/cmd_report.cpp).
void add_report_command(CLI::App& cli, Runner& run);
// fragaria summary (app/cmd_summary.cpp)
void add_summary_command(CLI::App& cli, Runner& run);
// fragaria rescore --run DIR --set key=value (app/cmd_rescore.cpp)
void add_rescore_command(CLI::App& cli, Runner& run);
// fragaria schedule --run DIR: its live changes as a --schedule file (app/cmd_schedule.cpp)
void add_schedule_command(CLI::App& cli, Runner& run);
// fragaria sweep plan|run|submit|status|task (app/cmd_sweep.cpp)
void add_sweep_command(CLI::App& cli, Runner& run);

// fragaria rollout --scene FILE --policy scripted|random ... (app/cmd_rollout.cpp)
void add_rollout_command(CLI::App& cli, Runner& run);
void add_render_command(CLI::App& cli, Runner& run);  // app/cmd_render.cpp
void add_plot_command(CLI::App& cli, Runner& run);    // app/cmd_plot.cpp
// fragaria tui, and fragaria scene edit FILE (app/cmd_tui.cpp; after add_scene_command)
void add_tui_command(CLI::App& cli, Runner& run);

}  // namespace fragaria::app
