#!/usr/bin/env bash
# The main job: builds everything out of source (build/) and runs the demo.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh main
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DWBC_BUILD_TESTS=OFF
cmake --build build -j "$(nproc)"
for robot in hyq anymal; do
  build/codegen/wbc-codegen --urdf robots/$robot/$robot.urdf --name $robot --summary
done
