# hopperflow::core — plain data shared by every layer: Vec2, SceneDesc, Frame,
# FieldGrid, Error. No dependencies beyond the standard library.
add_library(hopperflow_core INTERFACE)
add_library(hopperflow::core ALIAS hopperflow_core)
target_include_directories(hopperflow_core INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(hopperflow_core INTERFACE cxx_std_20)
target_link_libraries(hopperflow_core INTERFACE hopperflow::warnings)

# hopperflow::build_info — the binary's version, git commit (+ dirty flag) and
# build flags (core/build_info.h). build_info.cpp is regenerated at every build
# by cmake/build_info.cmake and rewritten only when its text changes.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
get_directory_property(hopper_compile_options COMPILE_OPTIONS)
string(JOIN " " hopper_build_flags ${CMAKE_BUILD_TYPE} "|" ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} "|"
       ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} ${hopper_compile_options}
       "| HOPPER_NATIVE=${HOPPER_NATIVE} HOPPER_MPI=${HOPPER_MPI}")
set(build_info_cpp ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(hopperflow_build_info_text
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info_cpp}
          -DVERSION=${PROJECT_VERSION} "-DBUILD_FLAGS=${hopper_build_flags}" -DHOPPER_GIT_COMMIT=${HOPPER_GIT_COMMIT}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${build_info_cpp}
  COMMENT "Provenance (git commit, build flags)" VERBATIM)
add_library(hopperflow_build_info STATIC ${build_info_cpp})
add_library(hopperflow::build_info ALIAS hopperflow_build_info)
add_dependencies(hopperflow_build_info hopperflow_build_info_text)
target_link_libraries(hopperflow_build_info PUBLIC hopperflow::core PRIVATE hopperflow::warnings)
