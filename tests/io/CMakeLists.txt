add_executable(test_io test_run_file.cpp)
target_link_libraries(test_io PRIVATE hopperflow::io hopperflow::scene hdf5::hdf5 fmt::fmt GTest::gtest_main)
target_include_directories(test_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(test_io)
