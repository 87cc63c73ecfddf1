#!/bin/sh
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in
# build-fuzz/ and runs each for RUNS inputs (default 100000) from the seed
# corpus in fuzz/corpus/. The reader runs in libFuzzer's fork mode
# (fuzz/run_in_forks.sh); its log and findings go to
# build-fuzz/fuzz/run_reader-findings/.
#   scripts/fuzz.sh            # 1e5 inputs per target
#   RUNS=1000000 scripts/fuzz.sh
set -eu
cd "$(dirname "$0")/.."
runs=${RUNS:-100000}
# clang and its libFuzzer runtime (Debian: clang, libclang-rt-dev).
if ! command -v clang++ >/dev/null || ! clang++ -print-file-name=libclang_rt.fuzzer-"$(uname -m)".a | grep -q /; then
  apt-get install -y clang libclang-rt-dev
fi
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DHOPPER_FUZZ=ON -DHOPPER_FUZZ_RUNS="$runs" \
  -DCMAKE_C_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined"
nice cmake --build build-fuzz -j2 --target fuzz_scene_parser fuzz_run_reader
ctest --test-dir build-fuzz -L validate -R '^Fuzz\.' --output-on-failure
