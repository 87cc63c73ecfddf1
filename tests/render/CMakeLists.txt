# Renderer tests. test_*.cpp: the renderer core (render_base); plot_*.cpp and
# figures_*.cpp: the figure panels, in their own executable linking
# hopperflow::render (globbed, like the sources they test).
file(GLOB HOPPER_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_render ${HOPPER_RENDER_TESTS})
target_link_libraries(test_render PRIVATE hopperflow::render_base PkgConfig::FFMPEG GTest::gtest_main)
# Golden images by absolute path: __FILE__ may be relative (ccache's base_dir).
target_compile_definitions(test_render PRIVATE HOPPER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
# Designated initialisers that leave members at their defaults are the point.
target_compile_options(test_render PRIVATE -Wno-missing-field-initializers)
gtest_discover_tests(test_render DISCOVERY_TIMEOUT 60)

# movie_*.cpp: `hopper render` end to end on synthetic run files (needs io + scene).
file(GLOB HOPPER_MOVIE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/movie_*.cpp)
add_executable(test_render_movie ${HOPPER_MOVIE_TESTS})
target_link_libraries(test_render_movie PRIVATE hopperflow::render hopperflow::io hopperflow::scene PkgConfig::FFMPEG
  GTest::gtest_main)
target_compile_options(test_render_movie PRIVATE -Wno-missing-field-initializers)
gtest_discover_tests(test_render_movie DISCOVERY_TIMEOUT 60)

file(GLOB HOPPER_FIGURE_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/figures_*.cpp)
if(HOPPER_FIGURE_TESTS)
  add_executable(test_figures ${HOPPER_FIGURE_TESTS})
  target_link_libraries(test_figures PRIVATE hopperflow::render GTest::gtest_main)
  target_include_directories(test_figures PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_figures PRIVATE HOPPER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  gtest_discover_tests(test_figures DISCOVERY_TIMEOUT 60)
endif()
