#!/usr/bin/env bash
# Instruction count of the worst recorded controller ticks (deterministic, unlike
# wall time on a shared VM), with valgrind --tool=callgrind.
#
#   [TIMING_LOGS=DIR] scripts/tick_instructions.sh [BUILD_DIR [OUT_DIR]]   # defaults: build, BUILD_DIR/timing-figures
#
#  1. the sensor logs of scripts/record_timing_logs.sh (recorded if BUILD_DIR/timing-logs
#     has none) are replayed by wbc-timing (3 passes) to pick the candidates: the 5
#     slowest ticks by their minimum over the passes and the 3 with the most QP
#     iterations (wbc-timing --json "candidates"), plus one ordinary trot tick
#  2. each candidate runs alone under callgrind: wbc-timing --replay-tick K LOG
#     --callgrind replays ticks 0..K-1 uninstrumented, restores the state before K and
#     collects only around that one Controller::tick (CALLGRIND_START_INSTRUMENTATION +
#     CALLGRIND_TOGGLE_COLLECT, valgrind --instr-atstart=no --collect-atstart=no)
#  3. prints Ir per candidate, the maximum, and the top functions of the maximum
# Only the candidates are counted, not every tick (callgrind is ~50x slower). The count
# includes the controller's own stage timestamps (clock_gettime through the vDSO) and
# repeats to +-1 instruction between runs.
# Output: OUT_DIR/instructions.json, OUT_DIR/callgrind.*.out, OUT_DIR/instructions_top.txt
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
out=${2:-$build/timing-figures}
mkdir -p "$out"
command -v valgrind >/dev/null || { echo "tick_instructions: valgrind missing (scripts/deps.sh test)" >&2; exit 1; }
[ -f /usr/include/valgrind/callgrind.h ] || { echo "tick_instructions: /usr/include/valgrind/callgrind.h missing (package valgrind)" >&2; exit 1; }
cmake --build "$build" --target wbc-timing >/dev/null
timing=$build/firmware/app/wbc-timing
logs=${TIMING_LOGS:-$build/timing-logs}  # TIMING_LOGS=DIR: another set of recorded logs
[ -f "$logs/trot.wbclog" ] || "$src/scripts/record_timing_logs.sh" "$build" "$logs"
"$timing" "$logs"/{trot,crawl,switch,rough,fall}.wbclog --passes 3 --json "$out/candidates.json" >/dev/null

python3 - "$out/candidates.json" "$logs/trot.wbclog" >"$out/candidates.txt" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
seen = []
for c in [j["worst"]] + j["candidates"]:
    k = (c["log"], c["tick"], c["why"])
    if (k[0], k[1]) not in [(a, b) for a, b, _ in seen]:
        seen.append(k)
seen.append((sys.argv[2], 10000, "ordinary_trot_tick"))
for log, tick, why in seen:
    print(log, tick, why)
PY

results=()
i=0
while read -r log tick why; do
  f="$out/callgrind.$i.out"
  valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no --callgrind-out-file="$f" \
    "$timing" --replay-tick "$tick" "$log" --callgrind >"$out/callgrind.$i.txt" 2>&1
  ir=$(awk '/^totals:/ {print $2}' "$f")
  iters=$(sed -n 's/.*QP iterations \([0-9]*\);.*/\1/p' "$out/callgrind.$i.txt")
  same=$(sed -n 's/.*recording in \([0-9]*\/[0-9]*\) rep.*/\1/p' "$out/callgrind.$i.txt")
  printf '  %-9s Ir  %-44s tick %6s  %2s QP iterations  (%s; output = recording %s)\n' \
    "$ir" "$(basename "$log")" "$tick" "$iters" "$why" "$same"
  results+=("$ir $log $tick $iters $why $i")
  i=$((i + 1))
done <"$out/candidates.txt"

printf '%s\n' "${results[@]}" | sort -n -r | python3 -c '
import json, sys
rows = [l.split() for l in sys.stdin if l.strip()]
res = [{"instructions": int(r[0]), "log": r[1], "tick": int(r[2]), "qp_iterations": int(r[3]),
        "why": r[4], "callgrind_out": "callgrind.%s.out" % r[5]} for r in rows]
worst = max(res, key=lambda r: r["instructions"])
json.dump({"worst": worst, "counted": res, "target_instructions": 300000,
           "target_met": worst["instructions"] <= 300000}, open(sys.argv[1], "w"), indent=1)
print("worst counted tick: %d instructions (%s tick %d, %d QP iterations); target <= 300000: %s"
      % (worst["instructions"], worst["log"], worst["tick"], worst["qp_iterations"],
         "met" if worst["instructions"] <= 300000 else
         "MISSED by %d (%.0f%%)" % (worst["instructions"] - 300000,
                                    100.0 * (worst["instructions"] - 300000) / 300000)))
print(worst["callgrind_out"])
' "$out/instructions.json" >"$out/instructions_summary.txt"
head -1 "$out/instructions_summary.txt"
worst_out=$out/$(tail -1 "$out/instructions_summary.txt")
callgrind_annotate --inclusive=no "$worst_out" 2>/dev/null | sed -n '/^Ir/,$p' | head -25 \
  >"$out/instructions_top.txt" || true
echo "top functions (self Ir) of the worst counted tick ($out/instructions_top.txt):"
sed -n '1,18p' "$out/instructions_top.txt" | cut -c1-150
