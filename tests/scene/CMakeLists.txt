add_executable(test_scene test_scene_parser.cpp)
target_link_libraries(test_scene PRIVATE hopperflow::scene fmt::fmt GTest::gtest_main)
gtest_discover_tests(test_scene)
