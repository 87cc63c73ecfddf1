#!/usr/bin/env bash
# The sensitivity of the paper comparison to the model choices the paper leaves
# open. Each variant changes one choice of scenes/paper.toml; each runs at two
# openings of the paper's range with two seeds, 350 time units, analysed over
# t in [100, 350] (the flow is steady from t ~ 50: docs/paper-comparison.md).
# The baseline is the paper-range sweep's own runs, analysed over the same span.
#
#   scripts/paper-sensitivity.sh run  RUN_DIR [hopper]   make the runs neither in RUN_DIR nor analysed (JOBS=2 for two at once)
#   scripts/paper-sensitivity.sh tables RUN_DIR [hopper] [PAPER_RANGE_DIR]
#                                                        analyse the finished ones into
#                                                        docs/results/paper-sensitivity/<variant>/A<A>_s<S>/
#   scripts/paper-sensitivity.sh list                    print the variants
#
# Tables of runs already analysed are kept (delete a directory to redo it).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:?usage: scripts/paper-sensitivity.sh run|tables|list RUN_DIR [hopper]}

# name|scene overrides (one choice each; the scene name keeps variants apart in a sweep)
variants=(
  "wall-normal-1|--set collisions.wall_normal=1.0"
  "reinsert-zero|--set hopper.reinsert_velocity=zero"
  "reinsert-column|--set hopper.reinsert_velocity=column"
  "insert-66.5|--set hopper.insert_height=66.5"
  "funnel-30|--set hopper.funnel_angle=30"
  "funnel-60|--set hopper.funnel_angle=60"
  "ucut-1e-4|--set collisions.u_cut=1e-4"
)
openings=(7 9)
seeds=(1 2)
duration=350
discard=100
if [ "$mode" = list ]; then printf '%s\n' "${variants[@]}"; exit 0; fi

runs=${2:?usage: scripts/paper-sensitivity.sh $mode RUN_DIR [hopper]}
H=${3:-build/app/hopper}
mkdir -p "$runs"

one_run() {  # variant-name overrides A S
  local name=$1 over=$2 A=$3 S=$4 out="$runs/$1/A$3_s$4.h5"
  [ -e "$out" ] && return 0
  # Already analysed and committed: the tables stand for the run.
  [ -e "docs/results/paper-sensitivity/$1/A$3_s$4/ANALYSIS_COMMIT" ] && return 0
  mkdir -p "$runs/$name"
  # shellcheck disable=SC2086
  "$H" run scenes/paper.toml -o "$out" --force --quiet $over --set name="paper-$name" \
    --set hopper.opening="$A" --set run.seed="$S" --set run.duration=$duration > "$runs/$name/log_A${A}_s${S}.txt" 2>&1 ||
    echo "$out failed: see $runs/$name/log_A${A}_s${S}.txt" >&2
}

if [ "$mode" = run ]; then
  # The commit the binary was built from (its --version), not this tree's.
  "$H" --version | sed -n 's/^commit //p' > "$runs/COMMIT"
  export -f one_run; export runs H duration
  for v in "${variants[@]}"; do
    for A in "${openings[@]}"; do for S in "${seeds[@]}"; do
      printf '%s\t%s\t%s\t%s\n' "${v%%|*}" "${v#*|}" "$A" "$S"
    done; done
  done | xargs -P "${JOBS:-1}" -d '\n' -n 1 bash -c 'IFS=$'"'"'\t'"'"' read -r n o a s <<< "$0"; one_run "$n" "$o" "$a" "$s"'
  exit 0
fi

[ "$mode" = tables ] || { echo "unknown mode $mode (run, tables or list)" >&2; exit 2; }
range=${4:-/work/runs/paper-range}
out=docs/results/paper-sensitivity
commit=$(git rev-parse HEAD)
git diff --quiet HEAD -- analysis app core io || commit="$commit+uncommitted"
analyse() {  # run-file table-dir command-line run-commit
  local f=$1 d=$2 new="$2.new"
  [ -e "$d/ANALYSIS_COMMIT" ] && return 0
  rm -rf "$new"; mkdir -p "$new"
  # The run's own scene (every key, as stored in the run file) and the command that made it.
  "$H" info "$f" --json | python3 -c 'import json, sys; j = json.load(sys.stdin)
json.dump({"command": sys.argv[1], "scene": j["scene"], "creator": j["creator"]}, sys.stdout, indent=1)' "$3" \
    > "$new/scene.json"
  echo "$4" > "$new/RUN_COMMIT"
  echo "$commit" > "$new/ANALYSIS_COMMIT"
  "$H" analyze "$f" -o "$new/column" --region-y 10,48 --discard $discard --until $duration -q
  sed -i "s|$(dirname "$f")/||g" "$new"/column/*.csv "$new"/column/summary.json
  rm -rf "$d"; mv "$new" "$d"; echo "$d"
}
for A in "${openings[@]}"; do for S in "${seeds[@]}"; do
  f="$range/A${A}_s${S}.h5"
  [ -e "$f" ] && analyse "$f" "$out/baseline/A${A}_s${S}" \
    "scenes/paper.toml --set hopper.opening=$A --set run.seed=$S (the paper-range run, first $duration time units)" \
    "$(cat "$range/COMMIT")"
  for v in "${variants[@]}"; do
    f="$runs/${v%%|*}/A${A}_s${S}.h5"
    [ -e "$f" ] && analyse "$f" "$out/${v%%|*}/A${A}_s${S}" \
      "scenes/paper.toml ${v#*|} --set name=paper-${v%%|*} --set hopper.opening=$A --set run.seed=$S --set run.duration=$duration" \
      "$(cat "$runs/COMMIT")"
  done
done; done
echo "tables under $out/"
