#!/usr/bin/env bash
# tests/sim — wbc-plot on a real wbc-sim log gives non-empty PNGs; a non-log is refused.
# Usage: plot_smoke.sh WBC_SIM PLOT_LOG_PY
set -u
sim=$1
plot=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
command -v gnuplot >/dev/null || { echo "gnuplot not installed (scripts/deps.sh main)"; exit 1; }
"$sim" --quiet --duration 1.5 --log "$tmp/run.csv" >/dev/null || { echo "FAIL: wbc-sim run"; exit 1; }
python3 "$plot" "$tmp/run.csv" "$tmp/png" >/dev/null || { echo "FAIL: wbc-plot"; exit 1; }
for f in base feet_LF feet_RH joints forces; do
  p="$tmp/png/$f.png"
  [ -s "$p" ] || { echo "FAIL: $f.png missing"; exit 1; }
  [ "$(head -c 4 "$p" | tail -c 3)" = "PNG" ] || { echo "FAIL: $f.png is not a PNG"; exit 1; }
  [ "$(stat -c %s "$p")" -gt 10000 ] || { echo "FAIL: $f.png suspiciously small"; exit 1; }
done
printf 'a,b\n1,2\n' >"$tmp/other.csv"
if python3 "$plot" "$tmp/other.csv" "$tmp/png2" 2>"$tmp/err"; then echo "FAIL: accepted a non-log"; exit 1; fi
grep -q "not a wbc-sim log" "$tmp/err" || { echo "FAIL: message"; cat "$tmp/err"; exit 1; }
echo "wbc-plot smoke test passed"
