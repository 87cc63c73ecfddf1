# End-to-end tests: drive the built `hopper` binary.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE hopperflow::io hopperflow::analysis fmt::fmt nlohmann_json::nlohmann_json GTest::gtest_main
  hopperflow::warnings)
target_compile_definitions(test_cli PRIVATE HOPPER_EXE="$<TARGET_FILE:hopper>" TINY_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/tiny.toml")
add_dependencies(test_cli hopper)
gtest_discover_tests(test_cli PROPERTIES TIMEOUT 300)

# Exit statuses, error prefixes and --json of the CLI (docs/cli.md), driven from Python.
find_program(HOPPERFLOW_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HOPPERFLOW_PYTHON)
  find_program(HOPPERFLOW_PYTHON NAMES python3 REQUIRED)
endif()
add_test(NAME cli_conventions COMMAND ${HOPPERFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_conventions.py)
set_tests_properties(cli_conventions PROPERTIES ENVIRONMENT "HOPPER=$<TARGET_FILE:hopper>" TIMEOUT 300)

add_executable(test_sweep test_sweep.cpp)
target_link_libraries(test_sweep PRIVATE hopperflow::io fmt::fmt nlohmann_json::nlohmann_json GTest::gtest_main
  hopperflow::warnings)
target_compile_definitions(test_sweep PRIVATE HOPPER_EXE="$<TARGET_FILE:hopper>" TINY_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/tiny.toml")
if(HOPPER_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_sweep PRIVATE HOPPER_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(test_sweep hopper)
gtest_discover_tests(test_sweep PROPERTIES TIMEOUT 600)

add_test(NAME installed_hopper COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_hopper.sh ${PROJECT_BINARY_DIR})
set_tests_properties(installed_hopper PROPERTIES TIMEOUT 300)

add_test(NAME build_info_sources COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_info_sources.sh ${PROJECT_SOURCE_DIR})

add_test(NAME cluster_recipes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_recipes.sh $<TARGET_FILE:hopper> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_recipes PROPERTIES TIMEOUT 300)
# The same sweeps under a real Slurm on this host (`ctest -L validate`); skipped without one.
if(HOPPER_MPI)
  add_test(NAME srun_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/srun_sweep.sh $<TARGET_FILE:hopper> ${PROJECT_SOURCE_DIR})
  set_tests_properties(srun_sweep PROPERTIES LABELS validate SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# Checkpoint and resume, compared dataset by dataset with h5py (tests/app/test_resume.py).
add_test(NAME resume COMMAND ${HOPPERFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_resume.py)
set_tests_properties(resume PROPERTIES ENVIRONMENT "HOPPER=$<TARGET_FILE:hopper>" TIMEOUT 300)
