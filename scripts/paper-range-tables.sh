#!/usr/bin/env bash
# Analyses every complete run file A<opening>_s<seed>.h5 of a paper-range
# sweep directory and keeps its tables under docs/results/paper-range/, one
# directory per run, so the results outlive the run files:
#   A<A>_s<S>/scene.toml           the scene the run was made with: RUN_DIR/paper.toml with the
#                                  run's --set hopper.opening=A --set run.seed=S applied
#   A<A>_s<S>/RUN_COMMIT           the commit of the binary that made the run
#   A<A>_s<S>/ANALYSIS_COMMIT      the commit of this tree that analysed it
#   A<A>_s<S>/column/              `hopper analyze --region-y 10,48` (the dense column)
#   A<A>_s<S>/from-top/            `hopper analyze --region-from-top 35,70` (the paper's y read downward)
#   A<A>_s<S>/column-geometric/    the column with the geometric-mean spatial normalisation
# All with the paper's discard of 500 and the paper's Eq. (space) unless named.
#
#   scripts/paper-range-tables.sh [--all] RUN_DIR [hopper binary]
# RUN_DIR holds the run files, paper.toml and COMMIT (the run binary's commit).
# Runs whose tables are already committed are skipped unless --all is given
# (after a change of the analysis, re-analyse everything).
set -euo pipefail
cd "$(dirname "$0")/.."
all=false
[ "${1:-}" = --all ] && { all=true; shift; }
runs=${1:?usage: scripts/paper-range-tables.sh [--all] RUN_DIR [hopper binary]}
H=${2:-build/app/hopper}
out=docs/results/paper-range
commit=$(git rev-parse HEAD)
git diff --quiet HEAD -- analysis app core io || commit="$commit+uncommitted"
mkdir -p "$out"
for f in "$runs"/A*_s*.h5; do
  [ -e "$f" ] || continue
  name=$(basename "$f" .h5)
  A=${name#A}; A=${A%_s*}; S=${name##*_s}
  d="$out/$name"
  if ! $all && [ -e "$d/ANALYSIS_COMMIT" ]; then echo "$d: kept (--all re-analyses)"; continue; fi
  new="$d.new"
  rm -rf "$new"
  mkdir -p "$new"
  { echo "# hopper run paper.toml --set hopper.opening=$A --set run.seed=$S (values applied below)"
    sed -e "s/^opening = .*/opening = $A/" -e "s/^seed = .*/seed = $S/" "$runs/paper.toml"; } > "$new/scene.toml"
  cp "$runs/COMMIT" "$new/RUN_COMMIT"
  echo "$commit" > "$new/ANALYSIS_COMMIT"
  common=(--discard 500 -q)
  "$H" analyze "$f" -o "$new/column" --region-y 10,48 "${common[@]}"
  "$H" analyze "$f" -o "$new/from-top" --region-from-top 35,70 --chain-windows 0 "${common[@]}"
  "$H" analyze "$f" -o "$new/column-geometric" --region-y 10,48 --spatial-norm geometric --chain-windows 0 \
    "${common[@]}"
  # The tables name the run file as given: keep only its name, not this machine's path.
  for t in "$new"/*/; do
    sed -i "s|$runs/||g" "$t"*.csv "$t"summary.json
  done
  # Replace the earlier tables of this run only once the new ones are complete.
  rm -rf "$d"
  mv "$new" "$d"
  echo "$d"
done
