# End-to-end tests: drive the built `hopper` binary.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE hopperflow::io fmt::fmt nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE HOPPER_EXE="$<TARGET_FILE:hopper>")
add_dependencies(test_cli hopper)
gtest_discover_tests(test_cli PROPERTIES TIMEOUT 300)
