#!/usr/bin/env bash
# First README command: install what is missing, build, run the default scene
# and write its movie, figure panels and tables under out/demo/ (replacing an
# earlier demo's: the script owns out/demo).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
H=build/app/hopper
mkdir -p out/demo
$H run scenes/demo.toml -o out/demo/run.h5 --force
$H info out/demo/run.h5
$H analyze out/demo/run.h5 -o out/demo/tables --force
$H render out/demo/run.h5 -o out/demo/flow.mp4 --force
$H figures out/demo/run.h5 -o out/demo/figures --force
echo "demo: wrote out/demo/{run.h5,flow.mp4,flow.panels.csv,flow.panels.json,tables/,figures/}"
