#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (WBC_SANITIZE=ON), in
# its own build tree (build-asan/). RelWithDebInfo, not Debug: the closed-loop and suite
# tests replay seconds of 1 kHz control, which Eigen at -O0 makes ~20x slower; the sanitizers
# work the same at -O2 (-fno-omit-frame-pointer keeps the reports readable). Any report
# aborts its test (-fno-sanitize-recover=all), so a finding is a failed test.
#
# Not in .ci/run (a second full build does not fit CI's ~30 min on 2 cores); run it before
# merging a change to firmware/, hal/ or sim_host/. Left out: can_vm (a qemu guest with its
# own kernel, nothing of ours to instrument) and fuzz (the libFuzzer targets are built with
# their own sanitizers by tests/fuzz). Extra arguments go to ctest (e.g. -R CanHal).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh test
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWBC_SANITIZE=ON \
  -DWBC_BUILD_TESTS=ON -DWBC_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j "$(nproc)"
# detect_leaks: the host tools and tests must not leak either; halt_on_error is implied by
# -fno-sanitize-recover for UBSan and is ASan's default.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" --timeout 1800 -LE 'can_vm|fuzz' "$@"
