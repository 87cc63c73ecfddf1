# hopperflow::scene_check — the bounds of every scene value and the memory
# estimate (core + fmt only: the engine calls it too).
add_library(hopperflow_scene_check STATIC scene_check.cpp)
add_library(hopperflow::scene_check ALIAS hopperflow_scene_check)
target_link_libraries(hopperflow_scene_check PUBLIC hopperflow::core PRIVATE fmt::fmt hopperflow::warnings)

# hopperflow::scene — TOML scene text -> validated SceneDesc (toml++).
add_library(hopperflow_scene STATIC scene_parser.cpp scene_values.cpp)
add_library(hopperflow::scene ALIAS hopperflow_scene)
target_link_libraries(hopperflow_scene PUBLIC hopperflow::core hopperflow::scene_check PRIVATE tomlplusplus::tomlplusplus fmt::fmt
  hopperflow::warnings)
