#!/usr/bin/env bash
# The main job: builds everything out of source (build/), then runs the paper's
# Figure 9 experiment with HyQ in wbc-sim (crawl with roll/pitch references, switch
# to trot at 15 s, yaw/height/roll/pitch references while trotting) and writes
#   out/fig9/fig9.csv      the log (ground truth, sensors, commands, controller telemetry)
#   out/fig9/summary.json  the run summary          out/fig9/*.png  Figure-9-style plots
#   out/fig9/table3.json   the paper's Table 3 rows, printed next to the paper's values
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh main
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DWBC_BUILD_TESTS=OFF
cmake --build build -j "$(nproc)"
for robot in hyq anymal; do
  build/codegen/wbc-codegen --urdf robots/$robot/$robot.urdf --name $robot --summary
done
mkdir -p out/fig9
build/sim_host/wbc-sim --robot hyq --controller wbc --stack S1 \
  --scenario sim_host/scenarios/fig9_walk_orientation_height.txt \
  --log out/fig9/fig9.csv --json out/fig9/summary.json
build/wbc-plot out/fig9/fig9.csv out/fig9
build/sim_host/wbc-table3 out/fig9/fig9.csv --from 2 --json out/fig9/table3.json
echo "demo: log, plots and tables in out/fig9/"
