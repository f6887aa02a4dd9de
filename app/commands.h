// The fragaria subcommands. Each add_*_command registers one subcommand on the
// command line; when it is chosen, its callback stores the work to run in `run`.
// Bad input is reported by throwing an exception derived from
// std::invalid_argument (exit 2); any other failure is exit 1.
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace fragaria::app {

using Runner = std::function<int()>;

// fragaria report: Tables 1 to 3 from groups of run directories (app/cmd_report.cpp).
void add_report_command(CLI::App& cli, Runner& run);
void add_sweep_command(CLI::App& cli, Runner& run);

}  // namespace fragaria::app
