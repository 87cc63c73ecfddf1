#!/bin/sh
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer (and
# float-cast-overflow, which -fsanitize=undefined leaves out) in build-asan/
# and runs the default test suite there. Extra arguments go to ctest.
#   scripts/sanitize.sh                 # whole default suite
#   scripts/sanitize.sh -R 'RunFile'    # a subset
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
flags="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined,float-cast-overflow"
nice cmake --build build-asan -j2
# Mesa's OSMesa keeps allocations inside its library until exit: suppressed.
export LSAN_OPTIONS="suppressions=$root/scripts/lsan-osmesa.supp:print_suppressions=0"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan -LE validate -j2 --output-on-failure "$@"
