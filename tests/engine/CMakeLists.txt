# Engine tests. Default suite: unit + physics regression and the kinetic
# theory known answers that take seconds (test_kinetic_theory).
# `ctest -L validate`: kinetic theory and long hopper runs (minutes).
foreach(name test_predictors test_neighbour_lists test_cell_grid test_simulation test_kinetic_theory test_engine_validate test_watchdog test_checkpoint)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hopperflow::engine GTest::gtest_main hopperflow::warnings)
endforeach()
gtest_discover_tests(test_predictors DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_neighbour_lists DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_cell_grid DISCOVERY_TIMEOUT 60)
gtest_discover_tests(test_simulation DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
gtest_discover_tests(test_watchdog DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
gtest_discover_tests(test_checkpoint DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
gtest_discover_tests(test_kinetic_theory DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
gtest_discover_tests(test_engine_validate DISCOVERY_TIMEOUT 60 PROPERTIES LABELS validate TIMEOUT 3000)
