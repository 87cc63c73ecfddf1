#!/bin/sh
# Runs a libFuzzer target for RUNS inputs in libFuzzer's fork mode, and passes
# only if nothing was found but faults inside libhdf5 that the reader's crash
# guard contained. Such a fault ends the process that reads the file (exit
# status 1 and the guard's message, as `hopper` does), so in-process fuzzing
# would stop at the first one; in fork mode it ends one job and fuzzing goes on.
# Every input a job crashed on is replayed alone and must end with the guard's
# message; any sanitizer report, timeout, out-of-memory or other ending fails.
#   fuzz/run_in_forks.sh TARGET RUNS WORKDIR [libFuzzer options] CORPUS...
# Afterwards WORKDIR holds the log, libFuzzer's artifacts and the contained
# inputs (libhdf5-faults/). An earlier run's WORKDIR with findings in it is
# kept as WORKDIR.<date-time>; one without is replaced.
set -eu
target=$1 runs=$2 work=$3
shift 3
if [ -n "$(find "$work/artifacts" "$work/libhdf5-faults" -type f 2>/dev/null | head -n 1)" ]; then
  kept="$work.$(date +%Y%m%d-%H%M%S)"
  mv "$work" "$kept"
  echo "run_in_forks: the earlier run's findings are kept in $kept"
fi
rm -rf "$work"
mkdir -p "$work/inputs" "$work/artifacts" "$work/replay" "$work/libhdf5-faults"
jobs=$(nproc 2>/dev/null || echo 1)
status=0
HOPPER_FUZZ_WORKDIR="$work/inputs" "$target" -fork="$jobs" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
  -runs="$runs" -artifact_prefix="$work/artifacts/" "$@" >"$work/log" 2>&1 || status=$?
tail -n 3 "$work/log"
fail() {
  echo "run_in_forks: $*" >&2
  exit 1
}
grep -q "INFO: fuzzed for [0-9]* iterations" "$work/log" || fail "the run did not reach $runs inputs (log: $work/log)"

# The last "oom/timeout/crash: O/T/C" line is libFuzzer's count of failed jobs.
counts=$(grep -o "oom/timeout/crash: [0-9]*/[0-9]*/[0-9]*" "$work/log" | tail -n 1 | sed 's|.*: ||')
ooms=${counts%%/*}
rest=${counts#*/}
timeouts=${rest%%/*}
crashes=${rest#*/}
: "${ooms:=0}" "${timeouts:=0}" "${crashes:=0}"

# libFuzzer's fork mode ends with the status of the last job that failed.
[ "$status" -eq 0 ] || [ "$crashes" -gt 0 ] || fail "$target ended with status $status (log: $work/log)"

contained=0
for input in "$work"/inputs/*; do
  [ -e "$input" ] || continue
  name=$(basename "$input")
  if HOPPER_FUZZ_WORKDIR="$work/replay" "$target" "$input" >"$work/replay/$name.log" 2>&1; then
    replay=0
  else
    replay=$?
  fi
  if [ "$replay" -eq 1 ] && grep -q "damaged: the HDF5 library crashed reading it" "$work/replay/$name.log" &&
    ! grep -q "ERROR:\|runtime error:" "$work/replay/$name.log"; then
    mv "$input" "$work/libhdf5-faults/$name"
    contained=$((contained + 1))
  else
    mv "$input" "$work/artifacts/unexplained-$name"
  fi
done

rm -f "$work"/replay/*.h5  # the replays' own copies
found=$(find "$work/artifacts" -type f | wc -l)
if [ "$found" -gt 0 ] || [ "$ooms" -gt 0 ] || [ "$timeouts" -gt 0 ] || [ "$crashes" -gt "$contained" ] ||
  grep -q "runtime error:" "$work/log"; then
  find "$work/artifacts" -type f >&2
  fail "findings: $found input(s) in $work/artifacts, libFuzzer counted $ooms out-of-memory, $timeouts timeout and" \
    "$crashes crashed job(s), of which $contained were faults inside libhdf5 contained by the crash guard (log: $work/log)"
fi
echo "run_in_forks: nothing found; $contained input(s) ended at a fault inside libhdf5 that the crash guard contained" \
  "(inputs in $work/libhdf5-faults/)"
