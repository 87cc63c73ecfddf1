add_executable(test_scene test_scene_parser.cpp test_scene_bounds.cpp test_scene_mutations.cpp test_shipped_scenes.cpp)
target_link_libraries(test_scene PRIVATE hopperflow::scene fmt::fmt GTest::gtest_main hopperflow::warnings)
target_compile_definitions(test_scene PRIVATE HOPPER_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
gtest_discover_tests(test_scene)
