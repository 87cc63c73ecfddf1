# hopperflow::io — placeholder target until its sources land.
add_library(hopperflow_io INTERFACE)
add_library(hopperflow::io ALIAS hopperflow_io)
target_link_libraries(hopperflow_io INTERFACE hopperflow::core)
