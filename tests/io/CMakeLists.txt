add_executable(test_io test_run_file.cpp test_run_file_safety.cpp)
target_link_libraries(test_io PRIVATE hopperflow::io hopperflow::scene hdf5::hdf5 fmt::fmt GTest::gtest_main
  hopperflow::warnings)
target_include_directories(test_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_io PRIVATE HOPPER_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus/run"
  HOPPER_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_io)

# Clients from Debian packages read what hopperflow writes (tests/io/clients/).
find_program(HOPPERFLOW_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HOPPERFLOW_PYTHON)
  find_program(HOPPERFLOW_PYTHON NAMES python3 REQUIRED)
endif()
# The XDMF library's own reader (libxdmf-dev; its Python module is broken in Debian 12).
find_path(XDMF_INCLUDE_DIR XdmfReader.hpp)
find_library(XDMF_LIBRARY Xdmf PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/xdmf/serial NO_DEFAULT_PATH)
find_library(XDMF_CORE_LIBRARY XdmfCore PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/xdmf/serial NO_DEFAULT_PATH)
find_package(LibXml2 QUIET)
find_package(Boost QUIET)
set(client_env "HOPPER=$<TARGET_FILE:hopper>")
if(XDMF_INCLUDE_DIR AND XDMF_LIBRARY AND XDMF_CORE_LIBRARY AND LibXml2_FOUND AND Boost_FOUND)
  add_executable(xdmf_probe clients/xdmf_probe.cpp)
  target_include_directories(xdmf_probe SYSTEM PRIVATE ${XDMF_INCLUDE_DIR} ${LIBXML2_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})
  target_link_libraries(xdmf_probe PRIVATE ${XDMF_LIBRARY} ${XDMF_CORE_LIBRARY} hdf5::hdf5
    hopperflow::warnings)
  set_target_properties(xdmf_probe PROPERTIES BUILD_RPATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/xdmf/serial")
  list(APPEND client_env "XDMF_PROBE=$<TARGET_FILE:xdmf_probe>")
else()
  message(WARNING "libxdmf-dev, libxml2-dev or libboost-dev missing: the XDMF export is not read back in tests "
                  "(scripts/install-deps.sh installs them)")
endif()
add_test(NAME export_clients
         COMMAND ${HOPPERFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/clients/test_export_clients.py)
set_tests_properties(export_clients PROPERTIES ENVIRONMENT "${client_env}" TIMEOUT 300)
add_test(NAME h5md_conformance
         COMMAND ${HOPPERFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/clients/test_h5md_conformance.py)
set_tests_properties(h5md_conformance PROPERTIES ENVIRONMENT "HOPPER=$<TARGET_FILE:hopper>" TIMEOUT 300)
