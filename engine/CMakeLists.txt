# hopperflow::engine — the event-driven simulation. Links only core, scene_check
# (the scene bounds) and fmt.
add_library(hopperflow_engine STATIC
  simulation.cpp boundary.cpp frame_accumulator.cpp watchdog.cpp predictors.cpp initial_state.cpp)
add_library(hopperflow::engine ALIAS hopperflow_engine)
target_link_libraries(hopperflow_engine PUBLIC hopperflow::core PRIVATE hopperflow::scene_check fmt::fmt)
# The engine is free of shadowed names; the other layers are to follow.
target_compile_options(hopperflow_engine PRIVATE -Wshadow)
