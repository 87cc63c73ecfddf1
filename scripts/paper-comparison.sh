#!/usr/bin/env bash
# Regenerates the paper comparison from the committed per-run tables under
# docs/results/paper-range/ (no run files needed):
#   docs/results/paper-range/sweep/<variant>/    `hopper analyze` of all runs of that variant together
#                                                (ensembles, v_flow(A), A0, power laws side by side)
#   docs/results/paper-range/fig{03,08,10,13}_*_<variant>.png       the sweep figures
#   docs/results/paper-range/comparison-tables.md  every number of docs/paper-comparison.md
# Variants: column (dense column, y in [10, 48]), from-top (the paper's y = 35..70 read
# downward from the insertion line), column-geometric (the column, geometric-mean normalisation).
#
#   scripts/paper-comparison.sh [hopper binary]
set -euo pipefail
cd "$(dirname "$0")/.."
H=${1:-build/app/hopper}
res=docs/results/paper-range
shopt -s nullglob
for v in column from-top column-geometric; do
  dirs=("$res"/A*_s*/"$v")
  [ ${#dirs[@]} -gt 0 ] || { echo "no tables of variant $v under $res" >&2; exit 1; }
  rm -rf "$res/sweep/$v.new"
  "$H" analyze "${dirs[@]}" -o "$res/sweep/$v.new" -q
  rm -rf "$res/sweep/$v"
  mv "$res/sweep/$v.new" "$res/sweep/$v"
  fig=out/paper-range/figures-$v
  "$H" figures "${dirs[@]}" -o "$fig" -q --force
  # The sweep figures (skipped, with the reason printed above, while fewer than two openings are in).
  for f in "$fig"/fig03_*.png "$fig"/fig08_*.png "$fig"/fig10_*.png "$fig"/fig13_*.png; do
    b=$(basename "$f" .png)
    cp "$f" "$res/${b}_$v.png"
  done
done
python3 scripts/paper_comparison_tables.py "$res" > "$res/comparison-tables.md"
echo "wrote $res/sweep/, $res/fig*_<variant>.png, $res/comparison-tables.md"
