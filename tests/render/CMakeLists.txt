# Renderer tests; every file is test_<what>.cpp, and the lists below say which
# executable it belongs to.
# test_render: the renderer core (render_base).
add_executable(test_render
  test_colormap.cpp test_contour.cpp test_draw.cpp test_hopper_view.cpp test_image.cpp test_text.cpp
  test_video.cpp)
target_link_libraries(test_render PRIVATE hopperflow::render_base PkgConfig::FFMPEG GTest::gtest_main
  hopperflow::warnings)
# Golden images by absolute path: __FILE__ may be relative (ccache's base_dir).
target_compile_definitions(test_render PRIVATE HOPPER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
# Designated initialisers that leave members at their defaults are the point.
target_compile_options(test_render PRIVATE -Wno-missing-field-initializers)
gtest_discover_tests(test_render DISCOVERY_TIMEOUT 60)

# test_render_movie: `hopper render` end to end on synthetic run files (needs io + scene).
add_executable(test_render_movie test_movie_run.cpp test_dashboard_layout.cpp)
target_link_libraries(test_render_movie PRIVATE hopperflow::render hopperflow::io hopperflow::scene PkgConfig::FFMPEG
  GTest::gtest_main hopperflow::warnings)
target_compile_definitions(test_render_movie PRIVATE HOPPER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
target_compile_options(test_render_movie PRIVATE -Wno-missing-field-initializers)
gtest_discover_tests(test_render_movie DISCOVERY_TIMEOUT 60)

# test_figures: the figure panels and the plotting library (hopperflow::render).
add_executable(test_figures test_figures.cpp test_plot_golden.cpp test_plot_ticks.cpp test_plot_vector.cpp)
target_link_libraries(test_figures PRIVATE hopperflow::render GTest::gtest_main hopperflow::warnings)
target_include_directories(test_figures PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_figures PRIVATE HOPPER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(test_figures DISCOVERY_TIMEOUT 60)
