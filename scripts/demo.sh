#!/usr/bin/env bash
# First README command: install what is missing, build, run the default scene
# and write its movie, figure panels and tables under out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
H=build/app/hopper
mkdir -p out/demo
$H run scenes/demo.toml -o out/demo/run.h5
$H info out/demo/run.h5
$H analyze out/demo/run.h5 -o out/demo/tables
$H render out/demo/run.h5 -o out/demo/flow.mp4
$H figures out/demo/run.h5 -o out/demo/figures
echo "demo: wrote out/demo/{run.h5,flow.mp4,flow.panels.csv,flow.panels.json,tables/,figures/}"
