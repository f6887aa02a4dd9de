#!/usr/bin/env bash
# fragaria's set-up in one step: install what is missing, build, then run.
#   ./build.sh run    the main job
#   ./build.sh test   every test (what CI runs)
set -euo pipefail
cd "$(dirname "$0")"
mode=${1:-run}
case $mode in run|test) ;; *) echo "usage: ./build.sh run|test" >&2; exit 2 ;; esac

.ci/install-packages
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"

case $mode in
  run)
    # The workbench: a new DRFW-TQC run on the simple scene, in the TUI.
    exec build/app/fragaria tui --scene scenes/four.toml --algo drfw-tqc ;;
  test)
    exec ctest --test-dir build --output-on-failure -j "$(nproc)" ;;
esac
