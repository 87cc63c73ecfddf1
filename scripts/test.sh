#!/usr/bin/env bash
# Second README command: install what is missing, build, run the default test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j 2 -LE validate --timeout 900
