#!/usr/bin/env bash
# Builds everything out of source (build/) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh test
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DWBC_BUILD_TESTS=ON
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 900
# aarch64 cross build of the firmware + HAL, their tests under qemu-aarch64, and the
# float firmware build (toolchain/README.md).
toolchain/cross-test.sh
