# Google Benchmark targets (not part of ctest): building blocks of the engine.
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE hopperflow::engine benchmark::benchmark hopperflow::warnings)
