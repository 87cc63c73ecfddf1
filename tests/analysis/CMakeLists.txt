# Analysis tests on synthetic data with known answers (default suite, fast).
add_executable(test_analysis test_correlation.cpp test_fit.cpp test_chains.cpp test_sweep.cpp
  test_momentum_balance.cpp)
target_link_libraries(test_analysis PRIVATE hopperflow::analysis_arrays GTest::gtest_main hopperflow::warnings)
gtest_discover_tests(test_analysis)

# analyze_run and `hopper analyze` on synthetic run files written by io::RunWriter.
add_executable(test_analysis_run test_run_analysis.cpp)
target_link_libraries(test_analysis_run PRIVATE hopperflow::app hopperflow::analysis hopperflow::io hopperflow::scene
  GTest::gtest_main hopperflow::warnings)
gtest_discover_tests(test_analysis_run)

# Paper-size performance (writes a ~20 000-frame synthetic run once): ctest -L validate.
add_executable(test_analysis_paper_size test_paper_size.cpp)
target_link_libraries(test_analysis_paper_size PRIVATE hopperflow::analysis hopperflow::io hopperflow::scene
  GTest::gtest_main hopperflow::warnings)
gtest_discover_tests(test_analysis_paper_size PROPERTIES LABELS validate)

# End to end on a short real run (the engine is linked in this test only).
add_executable(test_analysis_e2e test_end_to_end.cpp)
target_link_libraries(test_analysis_e2e PRIVATE hopperflow::analysis hopperflow::engine hopperflow::io
  hopperflow::scene GTest::gtest_main hopperflow::warnings)
gtest_discover_tests(test_analysis_e2e)
