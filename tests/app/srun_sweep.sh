#!/usr/bin/env bash
# A sweep under a real Slurm on this host (docs/running-on-a-cluster.md, "Tested
# under Slurm"): `srun --mpi=pmix -n 3`, the job array of
# scripts/cluster/sweep-array.sbatch with its merge job, and an srun step that
# loses a task mid-sweep and is repeated all give the sequential sweep's tables;
# `srun --mpi=none -n 3` is refused. Skipped (exit 77) unless srun reaches a
# controller and this host is one of its nodes with PMIx: every step is pinned
# to it, so a claim left by a killed task is one of this host's and is taken over.
#   srun_sweep.sh HOPPER SOURCE_DIR
set -euo pipefail
hopper=$1
src=$2
skip() { echo "skipped: $*"; exit 77; }
command -v srun > /dev/null && command -v sbatch > /dev/null || skip "no srun/sbatch"
node=$(hostname -s)
timeout 20 scontrol show node "$node" > /dev/null 2>&1 || skip "no Slurm controller reachable, or $node is not a Slurm node"
timeout 20 srun --mpi=list 2>&1 | grep -q pmix || skip "srun offers no PMIx plugin"
state=$(timeout 20 sinfo -h -n "$node" -o %t | head -1)
case $state in idle* | mix* | alloc*) ;; *) skip "node $node is '$state'" ;; esac

tmp=$(mktemp -d "$PWD/srun_sweep.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
cp "$src/tests/app/tiny.toml" tiny.toml
sed 's/^\[run\]/[run]\ncheckpoint_every = 0.25/' tiny.toml > ckpt.toml
spec=(--scene "$tmp/ckpt.toml" --openings 3,3.5 --seeds 1,2 --duration 2 --quiet)
# --immediate: fail rather than wait when the node is busy; timeout: a hung step fails the test.
run=(timeout -k 10 240 srun -w "$node" --immediate=60 --overcommit --kill-on-bad-exit=1 --mpi=pmix -n 3)
fail() { echo "FAILED: $*"; exit 1; }

same_tables() {  # same_tables A B: every table of A equals B's, the directory names aside
  local n=0
  for f in "$1"/tables/*; do
    diff <(sed "s#$1#DIR#g" "$f") <(sed "s#$2#DIR#g" "$2/tables/$(basename "$f")") > /dev/null ||
      fail "$(basename "$f") of $2 differs from the sequential sweep's"
    n=$((n + 1))
  done
  [[ $n -ge 5 ]] || fail "only $n tables in $1"
}
only_run_files() {  # no .part, .claim or checkpoint left, the four runs complete
  [[ $(ls "$1/runs" | grep -vc '\.h5$') == 0 ]] || fail "left in $1/runs: $(ls "$1/runs")"
  grep -q "^4 runs of .* 0 partial, 0 missing, 0 foreign" "$1/report.md" || fail "$(head -3 "$1/report.md")"
}

"$hopper" reproduce "${spec[@]}" --jobs 1 -o "$tmp/seq" > /dev/null 2>&1

# One MPI step: rank 0 hands out the runs.
"${run[@]}" "$hopper" reproduce "${spec[@]}" -o "$tmp/mpi" > mpi.log 2>&1 || fail "srun: $(tail -5 mpi.log)"
grep -q "on 3 ranks" mpi.log || fail "not on 3 ranks: $(tail -5 mpi.log)"
same_tables "$tmp/seq" "$tmp/mpi"
only_run_files "$tmp/mpi"

# Without an MPI plugin the tasks would each run the whole sweep: refused, nothing written.
if timeout -k 10 120 srun -w "$node" --immediate=60 --overcommit --mpi=none -n 3 \
  "$hopper" reproduce "${spec[@]}" -o "$tmp/none" > none.log 2>&1; then
  fail "srun --mpi=none was not refused"
fi
grep -q "srun --mpi=pmix" none.log || fail "$(tail -3 none.log)"
[[ ! -e $tmp/none ]] || fail "srun --mpi=none wrote $tmp/none"

# The job array of the repository's script, then its merge job, as the doc says.
"$hopper" reproduce --plan "${spec[@]}" -o "$tmp/array" > /dev/null
N=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['runs']) - 1)" "$tmp/array/plan.json")
sbatch_=(timeout -k 10 300 sbatch --wait --parsable -w "$node" --chdir="$tmp" --time=5)
jobid=$("${sbatch_[@]}" --array=0-"$N" --export=ALL,SWEEP="$tmp/array",HOPPER="$hopper" \
  "$src/scripts/cluster/sweep-array.sbatch") || fail "array job: $(cat hopper-sweep-*.log 2>/dev/null | tail -5)"
"${sbatch_[@]}" --dependency=afterany:"$jobid" --output="$tmp/merge-%j.log" \
  --export=ALL,SWEEP="$tmp/array",HOPPER="$hopper",MERGE=1 "$src/scripts/cluster/sweep-array.sbatch" > /dev/null ||
  fail "merge job: $(tail -5 merge-*.log)"
same_tables "$tmp/seq" "$tmp/array"
only_run_files "$tmp/array"

# Task 2 is SIGKILLed right after its run's first checkpoint (test hook of hopper run);
# Slurm ends the step, the same srun command again completes the sweep.
killer='[ "$SLURM_PROCID" = 2 ] && export HOPPERFLOW_TEST_KILL_PARENT_AFTER_CHECKPOINT=1; exec "$0" "$@"'
if "${run[@]}" bash -c "$killer" "$hopper" reproduce "${spec[@]}" -o "$tmp/lost" > lost.log 2>&1; then
  fail "the step with a killed task exited 0"
fi
grep -q "task 2" lost.log || fail "srun did not name the lost task: $(tail -5 lost.log)"
ls "$tmp/lost/runs" | grep -q '\.part\.ckpt$' || fail "no checkpointed .part after the loss: $(ls "$tmp/lost/runs")"
for i in $(seq 1 40); do  # the runs of the lost step stop at their next frame
  pgrep -f "$tmp/lost" > /dev/null || break
  sleep 0.5
done
"${run[@]}" "$hopper" reproduce "${spec[@]}" -o "$tmp/lost" > again.log 2>&1 || fail "repeat: $(tail -5 again.log)"
same_tables "$tmp/seq" "$tmp/lost"
only_run_files "$tmp/lost"
echo "sweeps under srun and sbatch ok"
