#!/usr/bin/env bash
# wbc-timing on bad input: each case must exit 2 with a message naming what is wrong,
# and must not leave a JSON report behind (nothing half-written).
#   bad_input.sh WBC_TIMING GOOD_LOG GOOD_PARAMS OTHER_ROBOT_PARAMS WORKDIR [EMULATOR...]
set -u
exe=$1 log=$2 params=$3 other=$4 dir=$5
shift 5
emu=("$@")
mkdir -p "$dir"
fails=0
expect() {  # expect NAME MESSAGE_REGEX ARGS...
  local name=$1 re=$2
  shift 2
  rm -f "$dir/out.json"
  local msg rc=0
  msg=$("${emu[@]}" "$exe" "$@" --json "$dir/out.json" 2>&1 >/dev/null) || rc=$?
  if [ "$rc" != 2 ]; then
    echo "FAIL $name: exit $rc, expected 2 ($msg)"
    fails=$((fails + 1))
  elif ! grep -Eq -e "$re" <<<"$msg"; then
    echo "FAIL $name: message '$msg' does not match /$re/"
    fails=$((fails + 1))
  elif [ -e "$dir/out.json" ]; then
    echo "FAIL $name: a JSON report was written"
    fails=$((fails + 1))
  else
    echo "ok   $name: $msg"
  fi
}
head -c 700000 "$log" >"$dir/truncated.wbclog"
head -c 100 "$log" >"$dir/stub.wbclog"
for i in $(seq 60); do echo "not a sensor log, just text"; done >"$dir/text.wbclog"
{ cat "$params"; echo "# edited"; } >"$dir/edited.yaml"
expect missing_file "missing\.wbclog.*cannot read" "$dir/missing.wbclog" --params "$params"
expect truncated "truncated\.wbclog.*truncated" "$dir/truncated.wbclog" --params "$params"
expect shorter_than_header "stub\.wbclog.*header" "$dir/stub.wbclog" --params "$params"
expect not_a_log "text\.wbclog.*not a sensor log" "$dir/text.wbclog" --params "$params"
expect wrong_robot_flag "recorded with robot 'hyq', --robot says 'anymal'" "$log" --params "$params" --robot anymal
expect wrong_robot_params "is for robot 'anymal'.*recorded with robot 'hyq'" "$log" --params "$other" --allow-params-mismatch
expect params_differ "differs from the one.*--allow-params-mismatch" "$log" --params "$dir/edited.yaml"
expect missing_params "missing\.yaml" "$log" --params "$dir/missing.yaml"
expect tick_out_of_range "--replay-tick 99999.*has [0-9]+ ticks" --replay-tick 99999 "$log" --params "$params"
expect no_log "no sensor log given"
expect bad_option "unknown option '--bogus'" --bogus
expect bad_fifo "--fifo needs an integer in \[1, 99\]" "$log" --params "$params" --fifo 0
[ $fails = 0 ] && echo "bad_input: all cases exit 2 with a clear message" || exit 1
