# The `hopper` executable: one source file per subcommand.
add_executable(hopper
  main.cpp cmd_run.cpp cmd_info.cpp cmd_bench.cpp cmd_analyze.cpp
  cmd_render.cpp cmd_figures.cpp cmd_reproduce.cpp cmd_export.cpp)
target_link_libraries(hopper PRIVATE hopperflow::core hopperflow::engine hopperflow::scene
  hopperflow::io hopperflow::analysis hopperflow::render CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
