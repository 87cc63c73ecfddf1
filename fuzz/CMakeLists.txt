# Fuzz targets (libFuzzer; configure with clang and -DHOPPER_FUZZ=ON, see
# scripts/fuzz.sh). Each target also gets a validate-labelled test that runs
# it for a bounded number of inputs, starting from the seed corpus in
# fuzz/corpus/. New inputs go to the build tree (libFuzzer writes into its
# first corpus directory), never into the sources.
set(HOPPER_FUZZ_RUNS 100000 CACHE STRING "Inputs per fuzz target in the validate-labelled fuzz tests")
foreach(target scene_parser run_reader)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${target} PRIVATE hopperflow::warnings)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
endforeach()
target_link_libraries(fuzz_scene_parser PRIVATE hopperflow::scene hopperflow::scene_check)
target_link_libraries(fuzz_run_reader PRIVATE hopperflow::io)
add_test(NAME Fuzz.SceneParser COMMAND fuzz_scene_parser -runs=${HOPPER_FUZZ_RUNS} -max_len=4096
         ${CMAKE_CURRENT_BINARY_DIR}/corpus/scene_parser ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scene)
# fuzz_run_reader.cpp sets its ASan/LSan defaults (HDF5's own allocations). A
# fault inside libhdf5 ends the process (the crash guard), so the reader is
# fuzzed in libFuzzer's fork mode and judged by run_in_forks.sh.
add_test(NAME Fuzz.RunReader COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_in_forks.sh $<TARGET_FILE:fuzz_run_reader>
         ${HOPPER_FUZZ_RUNS} ${CMAKE_CURRENT_BINARY_DIR}/run_reader-findings -max_len=262144 -timeout=10
         ${CMAKE_CURRENT_BINARY_DIR}/corpus/run_reader ${CMAKE_CURRENT_SOURCE_DIR}/corpus/run)
set_tests_properties(Fuzz.SceneParser Fuzz.RunReader PROPERTIES LABELS validate TIMEOUT 14400)
