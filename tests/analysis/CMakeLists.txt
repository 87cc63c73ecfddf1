# Analysis tests on synthetic data with known answers (default suite, fast).
add_executable(test_analysis test_correlation.cpp test_fit.cpp test_chains.cpp test_sweep.cpp)
target_link_libraries(test_analysis PRIVATE hopperflow::analysis GTest::gtest_main)
gtest_discover_tests(test_analysis)
