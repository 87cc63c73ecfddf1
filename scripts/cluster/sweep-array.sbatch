#!/usr/bin/env bash
# A sweep as a Slurm job array: one array task per run of the plan.
#
#   hopper reproduce --plan --openings 4,5,6,7,8 --seeds 1,2,3 -o $SWEEP   # once, on the login node
#   N=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['runs']) - 1)" $SWEEP/plan.json)
#   jobid=$(sbatch --parsable --array=0-$N --export=ALL,SWEEP=$SWEEP sweep-array.sbatch)
#   sbatch --dependency=afterany:$jobid --output=hopper-merge-%j.log --export=ALL,SWEEP=$SWEEP,MERGE=1 sweep-array.sbatch
#
# HOPPER=/path/to/hopper (in --export) when hopper is not on the tasks' PATH.
#
# A task killed at its time limit leaves its run as OUT.h5.part; submitting the
# same array again resumes the unfinished runs and skips the finished ones.
#SBATCH --job-name=hopper-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=hopper-sweep-%A_%a.log
set -euo pipefail
: "${SWEEP:?set SWEEP to the sweep directory (the one holding plan.json)}"
HOPPER=${HOPPER:-hopper}
if [[ -n "${MERGE:-}" ]]; then
  exec "$HOPPER" reproduce --merge -o "$SWEEP"
fi
: "${SLURM_ARRAY_TASK_ID:?submit as an array job (sbatch --array=0-N)}"
# At the time limit Slurm sends SIGTERM to the job's processes: hopper stops
# at the last finished frame and keeps its .part.
exec "$HOPPER" reproduce --task "$SLURM_ARRAY_TASK_ID" -o "$SWEEP"
