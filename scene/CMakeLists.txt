# hopperflow::scene — placeholder target until its sources land.
add_library(hopperflow_scene INTERFACE)
add_library(hopperflow::scene ALIAS hopperflow_scene)
target_link_libraries(hopperflow_scene INTERFACE hopperflow::core)
