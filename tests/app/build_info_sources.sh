#!/usr/bin/env bash
# cmake/build_info.cmake outside a git checkout (a source tarball): the commit
# comes from .git_archival.txt as `git archive` fills it in, else from
# -DHOPPER_GIT_COMMIT, else it is "unknown"; never from an enclosing checkout.
#   build_info_sources.sh SOURCE_DIR
set -euo pipefail
script=$1/cmake/build_info.cmake
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/src"
gen() { cmake -DSOURCE_DIR="$tmp/src" -DOUTPUT="$tmp/out.cpp" -DVERSION=0.1.0 "-DBUILD_FLAGS=Release | x" "$@" -P "$script"; }
expect() { grep -q "$1" "$tmp/out.cpp" || { echo "expected $1 in:"; cat "$tmp/out.cpp"; exit 1; }; }
printf 'commit: 0123456789abcdef0123456789abcdef01234567\n' > "$tmp/src/.git_archival.txt"
gen
expect '"0123456789abcdef0123456789abcdef01234567", false'
printf 'commit: $Format:%%H$\n' > "$tmp/src/.git_archival.txt"   # not exported by git archive
gen
expect '"unknown", false'
gen -DHOPPER_GIT_COMMIT=fedcba9876543210fedcba9876543210fedcba98
expect '"fedcba9876543210fedcba9876543210fedcba98"'
# Unpacked inside another checkout: that checkout's commit is not ours.
git -C "$tmp" init -q outer
mkdir "$tmp/outer/src" && cp "$tmp/src/.git_archival.txt" "$tmp/outer/src/"
git -C "$tmp/outer" -c user.email=t@t -c user.name=t commit -q --allow-empty -m outer
cmake -DSOURCE_DIR="$tmp/outer/src" -DOUTPUT="$tmp/out.cpp" -DVERSION=0.1.0 -DBUILD_FLAGS=x -P "$script"
expect '"unknown", false'
echo "build info ok"
