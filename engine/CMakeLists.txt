# hopperflow::engine — the event-driven simulation. Links only core + fmt.
add_library(hopperflow_engine STATIC
  simulation.cpp predictors.cpp initial_state.cpp watchdog.cpp)
add_library(hopperflow::engine ALIAS hopperflow_engine)
target_link_libraries(hopperflow_engine PUBLIC hopperflow::core PRIVATE fmt::fmt)
