# hopperflow::scene — TOML scene text -> validated SceneDesc (toml++).
add_library(hopperflow_scene STATIC scene_parser.cpp scene_values.cpp)
add_library(hopperflow::scene ALIAS hopperflow_scene)
target_link_libraries(hopperflow_scene PUBLIC hopperflow::core PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
