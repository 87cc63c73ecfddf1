# Each area keeps its tests in its own folder and CMakeLists.
#   default suite: `ctest`            long physics validations: `ctest -L validate`
include(GoogleTest)
foreach(area engine scene io analysis render app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
