#!/usr/bin/env bash
# Records the sensor logs wbc-timing replays (issue #7): what Controller::tick was
# given every tick, from HyQ in wbc-sim (MuJoCo), format firmware/app/sensor_log.hpp.
#
#   scripts/record_timing_logs.sh [BUILD_DIR [OUT_DIR]]   # defaults: build, BUILD_DIR/timing-logs
#
# Logs (S1, 1 kHz, robots/hyq/params.yaml; every log starts with the 1.75 s stand-up):
#   trot.wbclog    trot vx 0.3 m/s, 15 s
#   crawl.wbclog   crawl vx 0.1 m/s, 12 s
#   switch.wbclog  crawl vx 0.1 from 2 s, switch to trot vx 0.2 at 15 s, 21 s
#   rough.wbclog   sim_host/scenarios/rough_trot.txt: omnidirectional trot over random
#                  boxes up to 6 cm high, 20 s (the script fails if HyQ falls there)
#   fall.wbclog    trot, then a 2500 N x 0.2 s sideways shove at 4 s; the sim runs on
#                  until the trunk lands (--fall-tilt 3 --fall-height 0), the controller
#                  must be in damping by then (wbc-timing reports the last mode)
# The logs are ~1 MB per simulated second: they stay in the build tree, not in git.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
out=${2:-$build/timing-logs}
mkdir -p "$out"
cmake --build "$build" --target wbc-sim >/dev/null
sim=$build/sim_host/wbc-sim
scen=$src/tests/timing/scenarios

rec() {  # rec NAME EXPECTED_EXIT ARGS...
  local name=$1 want=$2
  shift 2
  local rc=0
  "$sim" --robot hyq --controller wbc --quiet --record-sensors "$out/$name.wbclog" "$@" \
    >"$out/$name.txt" 2>&1 || rc=$?
  if [ "$rc" != "$want" ]; then
    echo "record_timing_logs: $name: wbc-sim exited $rc, expected $want:" >&2
    cat "$out/$name.txt" >&2
    exit 1
  fi
  echo "record_timing_logs: $out/$name.wbclog ($(stat -c %s "$out/$name.wbclog") bytes)"
}
rec trot 0 --gait trot --vx 0.3 --duration 15
rec crawl 0 --gait crawl --vx 0.1 --duration 12
rec switch 0 --scenario "$scen/crawl_to_trot.txt"
rec rough 0 --scenario "$src/sim_host/scenarios/rough_trot.txt"
rec fall 1 --scenario "$scen/fall_push.txt" --fall-tilt 3 --fall-height 0
