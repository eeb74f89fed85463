#!/usr/bin/env bash
# tests/fuzz — runs one libFuzzer target for a bounded time over its committed seed
# corpus (read-only: new inputs go to the work dir) and fails on a crash, a leak, a
# sanitizer report, a timeout of one input, or a run that did not execute.
#
# Room: tests (host script run by CTest). Writes only WORK_DIR.
# Usage: run_fuzz.sh [--expect-crash] FUZZER_EXE SEED_CORPUS_DIR WORK_DIR SECONDS
#   --expect-crash: the harness self-check: pass only if the target crashed and
#   left a crash-* reproducer (fuzz_selftest).
set -uo pipefail
expect_crash=0
if [ "${1:-}" = --expect-crash ]; then expect_crash=1; shift; fi
exe=$1 seeds=$2 work=$3 seconds=$4
if [ ! -x "$exe" ]; then
  echo "FAIL: fuzz target $exe was not built (needs clang++ and libclang-rt-14-dev: scripts/deps.sh test)" >&2
  exit 1
fi
[ -d "$seeds" ] || { echo "FAIL: no seed corpus at $seeds" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work/new"
"$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/new" "$seeds" >"$work/log" 2>&1
rc=$?
tail -n 25 "$work/log"
if [ $expect_crash = 1 ]; then
  if [ $rc -ne 0 ] && ls "$work"/crash-* >/dev/null 2>&1; then
    echo "fuzz: the harness reports a crash (exit $rc) and keeps its reproducer"
    exit 0
  fi
  echo "FAIL: $(basename "$exe") should have crashed on its seed (exit $rc)" >&2
  exit 1
fi
if [ $rc -ne 0 ]; then
  echo "FAIL: $(basename "$exe") exited $rc; reproducer(s): $(ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* 2>/dev/null | tr '\n' ' ')" >&2
  exit 1
fi
runs=$(grep -oE 'Done [0-9]+ runs' "$work/log" | grep -oE '[0-9]+' | tail -n1)
if [ -z "$runs" ] || [ "$runs" -lt 1 ]; then
  echo "FAIL: $(basename "$exe") did not report any run" >&2
  exit 1
fi
echo "fuzz: $(basename "$exe") $runs runs in ${seconds} s, no crash"
