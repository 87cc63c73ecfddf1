#!/bin/sh
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer (and
# float-cast-overflow, which -fsanitize=undefined leaves out) in build-asan/
# and runs the default test suite there. Extra arguments go to ctest (one run
# of that subset, leak checks on).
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
# Libraries' allocations kept until exit are suppressed (scripts/lsan.supp).
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
# A damaged run file can make HDF5 ask for terabytes: malloc then fails, as it
# does outside ASan, and HDF5 reports an error the reader must turn into a message.
asan="abort_on_error=1:allocator_may_return_null=1"
# libhdf5's own overreads on damaged files, where it calls memcpy (scripts/asan.supp).
asan="$asan:suppressions=$root/scripts/asan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The MPI sweeps run without leak checks: OpenMPI's components are unloaded
# before exit, so the memory they keep has no stack to suppress it by.
mpi='^Sweep\.(Mpirun|AKilledRank)'
if [ $# -gt 0 ]; then  # a chosen subset: one run, leak checks on
  ASAN_OPTIONS="detect_leaks=1:$asan" exec ctest --test-dir build-asan -LE validate -j2 --output-on-failure "$@"
fi
status=0
ASAN_OPTIONS="detect_leaks=1:$asan" ctest --test-dir build-asan -LE validate -E "$mpi" -j2 --output-on-failure || status=$?
ASAN_OPTIONS="detect_leaks=0:$asan" ctest --test-dir build-asan -LE validate -R "$mpi" -j2 --output-on-failure || status=$?
exit $status
