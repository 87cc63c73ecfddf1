# hopperflow::analysis — fields, correlations, fits, chains, tables (paper §III).
# Array-level algorithms (correlation, fit, chains, field_stats, region, sweep,
# tables) do not touch io; run_analysis.cpp is the only reader of run files.
add_library(hopperflow_analysis STATIC
  batch.cpp chains.cpp correlation.cpp field_stats.cpp fit.cpp measure.cpp region.cpp run_analysis.cpp sweep.cpp
  table_reader.cpp tables.cpp)
add_library(hopperflow::analysis ALIAS hopperflow_analysis)
target_link_libraries(hopperflow_analysis PUBLIC hopperflow::core hopperflow::io Eigen3::Eigen fmt::fmt
  nlohmann_json::nlohmann_json)
