# hopperflow::io — H5MD run files (layout: io/RUNFILE.md).
add_library(hopperflow_io STATIC h5.cpp hdf5_crash_guard.cpp output_claim.cpp undo_journal.cpp run_writer.cpp run_reader.cpp checkpoint_file.cpp
  export.cpp export_gsd.cpp export_xyz.cpp export_xdmf.cpp)
add_library(hopperflow::io ALIAS hopperflow_io)
target_link_libraries(hopperflow_io PUBLIC hopperflow::core PRIVATE hopperflow::scene hopperflow::build_info hdf5::hdf5 fmt::fmt
  hopperflow::warnings ${CMAKE_DL_LIBS})
