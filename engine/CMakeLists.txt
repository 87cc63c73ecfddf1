# hopperflow::engine — the event-driven simulation. Links only core, scene_check
# (the scene bounds) and fmt.
add_library(hopperflow_engine STATIC
  simulation.cpp boundary.cpp frame_accumulator.cpp watchdog.cpp predictors.cpp initial_state.cpp)
add_library(hopperflow::engine ALIAS hopperflow_engine)
target_link_libraries(hopperflow_engine PUBLIC hopperflow::core PRIVATE hopperflow::scene_check fmt::fmt
  hopperflow::warnings)
