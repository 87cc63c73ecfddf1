# hopperflow::engine — placeholder target until its sources land.
add_library(hopperflow_engine INTERFACE)
add_library(hopperflow::engine ALIAS hopperflow_engine)
target_link_libraries(hopperflow_engine INTERFACE hopperflow::core)
