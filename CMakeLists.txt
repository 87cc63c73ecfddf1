cmake_minimum_required(VERSION 3.25)
project(hopperflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Determinism: no -ffast-math/-Ofast, no FMA contraction, no -march=native by
# default. -fno-math-errno lets sqrt inline without changing any result.
# These are codegen flags that every object must share, so they stay global; warnings are hopperflow::warnings.
add_compile_options(-fno-math-errno -ffp-contract=off)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(HOPPER_NATIVE "Tune for this CPU (-march=native); results may differ from a generic build" OFF)
if(HOPPER_NATIVE)
  add_compile_options(-march=native)
endif()
# BUILD_TESTING=OFF builds the program alone: no tests, no bench_engine, and
# GoogleTest and Google Benchmark are not needed.
option(BUILD_TESTING "Build the tests and benchmarks (needs GoogleTest and Google Benchmark)" ON)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
# Vector figures (hopper figures --format pdf); Debian's libcairo2-dev.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-ft cairo-pdf)
set(HOPPER_GIT_COMMIT "" CACHE STRING "Commit to record when building outside a git checkout (default: .git_archival.txt, else unknown)")
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()
# MPI is optional: without it `hopper reproduce` runs sweeps with local
# processes or as job-array tasks, and refuses to be started by mpirun.
option(HOPPER_WITH_MPI "Build the MPI sweep executor when an MPI library is found" ON)
set(HOPPER_MPI OFF)
if(HOPPER_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(HOPPER_MPI ON)
  endif()
endif()
message(STATUS "hopperflow: MPI sweep executor ${HOPPER_MPI}")

# hopperflow::warnings — the warnings all hopperflow code is built with: every target links it
# (PRIVATE; INTERFACE for the header-only core), a warning found is fixed, not silenced.
add_library(hopperflow_warnings INTERFACE)
add_library(hopperflow::warnings ALIAS hopperflow_warnings)
target_compile_options(hopperflow_warnings INTERFACE -Wall -Wextra -Wshadow)

# Layering (enforced by the link graph):
#   core  <- scene_check       (the bounds of a valid scene; core + fmt only)
#   core, scene_check <- engine (engine knows nothing of HDF5, GL or analysis)
#   core, scene_check <- scene (toml++)  (scene text -> SceneDesc)
#   core, scene <- io (HDF5)   (H5MD run files)
#   core, io <- analysis       (never engine)
#   core, io, analysis <- render (OSMesa, FFmpeg, libpng, FreeType, cairo)
#   core, scene, io <- sweep  (plans of runs, executors, merge; MPI optional)
#   everything <- app (the `hopper` executable)
add_subdirectory(core)
add_subdirectory(engine)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(sweep)
add_subdirectory(app)

if(BUILD_TESTING)
  add_subdirectory(bench)
  enable_testing()
  add_subdirectory(tests)
endif()

option(HOPPER_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(HOPPER_FUZZ)
  add_subdirectory(fuzz)
endif()

# `cmake --install build --prefix P`: P/bin/hopper, the scenes in
# P/share/hopperflow/scenes (where reproduce finds its default scene, relative
# to the binary, so the tree can move), the documents in P/share/doc/hopperflow.
include(GNUInstallDirs)
install(TARGETS hopper RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hopperflow/scenes)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
foreach(doc ARCHITECTURE.md CHANGELOG.md io/RUNFILE.md)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${doc})
    install(FILES ${doc} DESTINATION ${CMAKE_INSTALL_DOCDIR})
  endif()
endforeach()
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
