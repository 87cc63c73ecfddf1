#!/usr/bin/env bash
# The recipes of docs/running-on-a-cluster.md, as written there: the Slurm
# array script (its tasks run one after another here, as sbatch would run
# them side by side) and the GNU parallel line give the same tables.
#   cluster_recipes.sh HOPPER SOURCE_DIR
set -euo pipefail
hopper=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
cp "$src/tests/app/tiny.toml" tiny.toml
spec=(--scene "$tmp/tiny.toml" --openings 3,3.5 --seeds 1 --duration 2)

# Slurm: plan, one task per array index, then the merge job.
"$hopper" reproduce --plan "${spec[@]}" -o "$tmp/array" > /dev/null
N=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['runs']) - 1)" "$tmp/array/plan.json")
test "$N" = 1
for i in $(seq 0 "$N"); do
  SWEEP=$tmp/array HOPPER=$hopper SLURM_ARRAY_TASK_ID=$i bash "$src/scripts/cluster/sweep-array.sbatch" 2> "task$i.log"
done
SWEEP=$tmp/array HOPPER=$hopper MERGE=1 bash "$src/scripts/cluster/sweep-array.sbatch" > merge.log 2>&1
grep -q "2 complete" "$tmp/array/report.md"

# GNU parallel (xargs where it is not installed: the same lines).
"$hopper" reproduce --plan "${spec[@]}" -o "$tmp/par" > /dev/null
if command -v parallel > /dev/null; then
  "$hopper" reproduce --print-commands -o "$tmp/par" | parallel -j 2 && "$hopper" reproduce --merge -o "$tmp/par" > /dev/null 2>&1
else
  "$hopper" reproduce --print-commands -o "$tmp/par" | xargs -P 2 -I{} sh -c {} && "$hopper" reproduce --merge -o "$tmp/par" > /dev/null 2>&1
fi
grep -q "2 complete" "$tmp/par/report.md"

for f in "$tmp"/array/tables/*; do
  name=$(basename "$f")
  diff <(sed "s#$tmp/array#DIR#g" "$f") <(sed "s#$tmp/par#DIR#g" "$tmp/par/tables/$name") > /dev/null ||
    { echo "tables differ: $name"; exit 1; }
done
echo "cluster recipes ok"
