# hopperflow::analysis — placeholder target until its sources land.
add_library(hopperflow_analysis INTERFACE)
add_library(hopperflow::analysis ALIAS hopperflow_analysis)
target_link_libraries(hopperflow_analysis INTERFACE hopperflow::core)
