#!/usr/bin/env bash
# Worst-case stack use of the controller tick, from GCC's -fstack-usage /
# -fcallgraph-info=su (what is measured and what is not: scripts/tick_stack.py).
#
#   scripts/tick_stack.sh [BUILD_DIR [OUT_DIR]]   # defaults: build, BUILD_DIR/timing-figures
#
# Configures a separate tree <repo>/build-stack (-DWBC_STACK_USAGE=ON, firmware only,
# no ccache: the .su/.ci files are side outputs of the compiler), builds the tick's
# libraries (about 1 min on 2 cores), then prints two figures:
#   any tick        every path GCC's call graph has from Controller::tick, including
#                   the mode-transition call WbcStack::reset()
#   steady state    the same without WbcStack::reset() (called on stand-up -> active
#                   and on an S1 <-> S3 switch only)
# and writes OUT_DIR/stack.json, OUT_DIR/stack_steady.json.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
out=${2:-$build/timing-figures}
mkdir -p "$out"
cmake --build "$build" --target wbc-codegen >/dev/null
cmake -S "$src" -B "$src/build-stack" -G Ninja -DCMAKE_BUILD_TYPE=Release -DWBC_STACK_USAGE=ON \
  -DWBC_HOST_TOOLS=OFF -DWBC_BUILD_TESTS=OFF -DWBC_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_COMPILER_LAUNCHER= -DWBC_CODEGEN_EXECUTABLE="$build/codegen/wbc-codegen" >/dev/null
cmake --build "$src/build-stack" --target wbc_controller wbc_robots -j "${WBC_JOBS:-2}" >/dev/null
echo "== any tick (mode transitions included)"
python3 "$src/scripts/tick_stack.py" "$src/build-stack" --json "$out/stack.json"
echo "== steady state (without the transition-only WbcStack::reset)"
python3 "$src/scripts/tick_stack.py" "$src/build-stack" --exclude "WbcStack::reset" \
  --json "$out/stack_steady.json" | sed -n '2,12p'
