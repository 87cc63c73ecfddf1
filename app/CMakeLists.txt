# hopperflow::app — the subcommands, one source file each (registered in
# commands.h); tests link it to drive a command in-process. The `hopper`
# executable is main.cpp over it.
add_library(hopperflow_app STATIC
  cmd_run.cpp cmd_info.cpp cmd_bench.cpp bench_render.cpp cmd_analyze.cpp
  cmd_render.cpp cmd_figures.cpp cmd_reproduce.cpp cmd_export.cpp existing_outputs.cpp)
add_library(hopperflow::app ALIAS hopperflow_app)
target_link_libraries(hopperflow_app PUBLIC hopperflow::core CLI11::CLI11
  PRIVATE hopperflow::engine hopperflow::scene hopperflow::io hopperflow::analysis hopperflow::render hopperflow::build_info hopperflow::sweep
  fmt::fmt nlohmann_json::nlohmann_json Threads::Threads hopperflow::warnings)

add_executable(hopper main.cpp)
target_link_libraries(hopper PRIVATE hopperflow::app hopperflow::build_info fmt::fmt hopperflow::warnings)

# hopper.1 from `hopper --help` when help2man is installed (optional: a failure only warns).
find_program(HELP2MAN_EXECUTABLE help2man)
if(HELP2MAN_EXECUTABLE)
  set(man_page ${CMAKE_BINARY_DIR}/hopper.1)
  add_custom_command(OUTPUT ${man_page}
    COMMAND sh -c "'${HELP2MAN_EXECUTABLE}' --no-info --no-discard-stderr --section=1 --name='simulate, analyse and render dense granular hopper flow' --output='${man_page}' '$<TARGET_FILE:hopper>' || { echo 'help2man failed: no man page' >&2; : > '${man_page}'; }"
    DEPENDS hopper
    COMMENT "Generating the hopper(1) manual page"
    VERBATIM)
  add_custom_target(man ALL DEPENDS ${man_page})
endif()
# reproduce's default scene when the binary is run from its build tree (installed: <prefix>/share/hopperflow).
target_compile_definitions(hopperflow_app PRIVATE HOPPER_SOURCE_SCENES="${PROJECT_SOURCE_DIR}/scenes")
