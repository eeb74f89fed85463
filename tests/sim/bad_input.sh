#!/usr/bin/env bash
# tests/sim — wbc-sim on bad input: clear message, non-zero exit, no (half-written) log.
# Usage: bad_input.sh WBC_SIM ROBOTS_DIR
set -u
sim=$1
robots=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

expect_fail() {  # expect_fail "pattern" args...
  local pattern=$1
  shift
  rm -f "$tmp/log.csv" "$tmp/log.csv.partial"
  "$sim" --quiet --duration 0.5 --log "$tmp/log.csv" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -eq 1 ]; then
    echo "FAIL ($*): exit $rc, expected >= 2"; fails=$((fails + 1))
  elif ! grep -q -- "$pattern" "$tmp/err"; then
    echo "FAIL ($*): message lacks '$pattern':"; cat "$tmp/err"; fails=$((fails + 1))
  elif [ -e "$tmp/log.csv" ] || [ -e "$tmp/log.csv.partial" ]; then
    echo "FAIL ($*): a log file was left behind"; fails=$((fails + 1))
  else
    echo "ok   ($*): exit $rc: $(head -1 "$tmp/err")"
  fi
}

# A URDF MuJoCo cannot compile: a moving link with zero mass and inertia.
sed -e '0,/<mass value="0.9"\/>/s//<mass value="0.0"\/>/' \
    -e '0,/ixx="0.011"/s//ixx="0"/' "$robots/hyq/hyq.urdf" |
  sed -e '0,/<inertia ixx="0" ixy="0.0001" ixz="5e-05" iyy="0.0006" iyz="-0.0001" izz="0.011"\/>/s//<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"\/>/' >"$tmp/massless.urdf"
printf '<robot name="x"><link name="base"/>\n' >"$tmp/truncated.urdf"
printf 'at 0 vx=0.1\nat 1 vx=0.2\nat 2 vx=nan\n' >"$tmp/nan.txt"
printf 'at 0 vx=0.1\nrun forward\n' >"$tmp/malformed.txt"
printf 'at 0 gait=gallop\n' >"$tmp/gait.txt"

expect_fail "unknown robot 'nosuchbot'" --robot nosuchbot
expect_fail "MuJoCo cannot compile" --urdf "$tmp/massless.urdf"
expect_fail "URDF" --urdf "$tmp/truncated.urdf"
expect_fail "unknown terrain 'lava'" --terrain lava
expect_fail "bad terrain 'slope:abc'" --terrain slope:abc
expect_fail "nan.txt:3: value of 'vx' is not finite" --scenario "$tmp/nan.txt"
expect_fail "malformed.txt:2: unknown statement 'run'" --scenario "$tmp/malformed.txt"
expect_fail "unknown gait 'gallop'" --scenario "$tmp/gait.txt"
expect_fail "cannot open scenario file" --scenario "$tmp/missing.txt"
expect_fail "is not a finite number" --vx nan
expect_fail "unknown controller 'magic'" --controller magic
expect_fail "unknown option '--bogus'" --bogus
expect_fail "multiple of the physics" --control-period 0.0015

# And a good run does write the log (so the checks above can fail).
"$sim" --quiet --duration 0.2 --log "$tmp/good.csv" >/dev/null 2>&1 || { echo "FAIL: good run"; fails=$((fails + 1)); }
[ -s "$tmp/good.csv" ] && [ ! -e "$tmp/good.csv.partial" ] || { echo "FAIL: good run wrote no log"; fails=$((fails + 1)); }

[ "$fails" -eq 0 ] && echo "all bad-input checks passed"
exit "$fails"
