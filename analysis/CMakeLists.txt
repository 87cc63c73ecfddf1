# Fields, correlations, fits, chains, tables (paper §III), in two libraries:
#   hopperflow::analysis_arrays  the array-level algorithms on fields and pair counts, and the
#                                result tables: core only
#   hopperflow::analysis         adds what reads run files (run_analysis.cpp, batch.cpp): io
add_library(hopperflow_analysis_arrays STATIC
  chains.cpp correlation.cpp field_stats.cpp fit.cpp measure.cpp region.cpp sweep.cpp table_reader.cpp tables.cpp)
add_library(hopperflow::analysis_arrays ALIAS hopperflow_analysis_arrays)
target_link_libraries(hopperflow_analysis_arrays PUBLIC hopperflow::core Eigen3::Eigen fmt::fmt
  nlohmann_json::nlohmann_json PRIVATE hopperflow::warnings)

add_library(hopperflow_analysis STATIC batch.cpp run_analysis.cpp)
add_library(hopperflow::analysis ALIAS hopperflow_analysis)
target_link_libraries(hopperflow_analysis PUBLIC hopperflow::analysis_arrays hopperflow::io fmt::fmt
  PRIVATE hopperflow::warnings)
