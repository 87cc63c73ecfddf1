#!/usr/bin/env bash
# `cmake --install` into a temporary prefix gives a hopper that works from any
# directory: it finds its shipped scenes under <prefix>/share, not in the cwd.
#   installed_hopper.sh BUILD_DIR
set -euo pipefail
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
hopper=$tmp/prefix/bin/hopper
test -x "$hopper"
for f in share/hopperflow/scenes/paper.toml share/hopperflow/scenes/demo.toml share/doc/hopperflow/README.md; do
  test -f "$tmp/prefix/$f" || { echo "not installed: $f"; exit 1; }
done
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
"$hopper" --version | grep -q '^hopperflow '
"$hopper" --version | grep -q '^commit '
# The default scene comes from the installed share directory.
"$hopper" reproduce --plan --openings 5 -o sweep > /dev/null
grep -q "\"scene\": \"$tmp/prefix/share/hopperflow/scenes/paper.toml\"" sweep/plan.json ||
  { echo "plan does not use the installed scene:"; cat sweep/plan.json; exit 1; }
# A moved prefix still finds them (the lookup is relative to the binary).
mv "$tmp/prefix" "$tmp/moved"
"$tmp/moved/bin/hopper" reproduce --plan --openings 5 -o sweep2 > /dev/null
grep -q "\"scene\": \"$tmp/moved/share/hopperflow/scenes/paper.toml\"" sweep2/plan.json
# And the installed binary runs a shipped scene.
"$tmp/moved/bin/hopper" run "$tmp/moved/share/hopperflow/scenes/demo.toml" --set run.duration=0.5 -o run.h5 --quiet
"$tmp/moved/bin/hopper" info run.h5 --json | grep -q '"complete": true'
echo "installed hopper ok"
