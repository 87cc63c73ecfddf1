# hopperflow::sweep — a sweep as a plan of runs (plan.json), its executors
# (local processes; MPI ranks when built with MPI) and the merge. Runs are
# `hopper run` processes; sweep/ reads run files (io) and scenes (scene) only.
add_library(hopperflow_sweep STATIC
  plan.cpp run_state.cpp claim.cpp process.cpp executor.cpp merge.cpp mpi_launch.cpp)
add_library(hopperflow::sweep ALIAS hopperflow_sweep)
target_link_libraries(hopperflow_sweep PUBLIC hopperflow::core hopperflow::io nlohmann_json::nlohmann_json
  PRIVATE hopperflow::scene fmt::fmt hopperflow::warnings)
if(HOPPER_MPI)
  target_sources(hopperflow_sweep PRIVATE mpi_executor.cpp)
  # The C API only (no deprecated C++ bindings, no libmpi_cxx).
  target_link_libraries(hopperflow_sweep PRIVATE MPI::MPI_C)
  target_compile_definitions(hopperflow_sweep PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
else()
  target_sources(hopperflow_sweep PRIVATE no_mpi.cpp)
endif()
