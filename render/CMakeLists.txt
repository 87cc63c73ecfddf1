# hopperflow::render — placeholder target until its sources land.
add_library(hopperflow_render INTERFACE)
add_library(hopperflow::render ALIAS hopperflow_render)
target_link_libraries(hopperflow_render INTERFACE hopperflow::core)
