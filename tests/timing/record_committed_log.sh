#!/usr/bin/env bash
# Re-records tests/data/timing/hyq_trot_short.wbclog (committed: < 1 MB, used where no
# simulator exists: the aarch64 cross build's CTest and cross-test.sh's qemu smoke run).
# HyQ, params tests/data/timing/hyq_fast_standup.yaml (0.2 s stand-up), trot vx 0.3 m/s
# commanded from the start, 850 ticks: stand-up until 0.45 s, then 400 whole-body ticks.
#   tests/timing/record_committed_log.sh [BUILD_DIR]
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$src/build}
cmake --build "$build" --target wbc-sim >/dev/null
cd "$src"  # relative params path in the header: the log does not name this checkout
"$build/sim_host/wbc-sim" --robot hyq --controller wbc --params tests/data/timing/hyq_fast_standup.yaml \
  --gait trot --vx 0.3 --duration 0.85 --quiet \
  --record-sensors tests/data/timing/hyq_trot_short.wbclog
ls -l tests/data/timing/hyq_trot_short.wbclog
