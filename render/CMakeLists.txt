# hopperflow::render — off-screen OpenGL (OSMesa/llvmpipe), PNG, FreeType text,
# colormaps, contours and FFmpeg movies; cairo for PDF figures.
#
# Two libraries, so that drawing does not depend on run files:
#   hopperflow::render_base  the files directly in render/ (context, image, text,
#                            draw, contour, colormap, video encoder, hopper view);
#                            core only: it draws Frames/fields handed to it
#   hopperflow::render       render/plot/, render/figures/, render/movie/
#                            (run files -> movies and figures), linking render_base, io and analysis
# A new source file is added to its list here.
add_library(hopperflow_render_base STATIC
  color_scale.cpp colormap.cpp colormap_tables.cpp contour.cpp draw.cpp gl_context.cpp hopper_view.cpp image.cpp
  text.cpp video_encoder.cpp yuv.cpp)
add_library(hopperflow::render_base ALIAS hopperflow_render_base)
target_link_libraries(hopperflow_render_base
  PUBLIC hopperflow::core fmt::fmt
  PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG Freetype::Freetype Threads::Threads hopperflow::warnings)
if(TARGET PkgConfig::EGL)  # optional second GL backend (EGL surfaceless)
  target_link_libraries(hopperflow_render_base PRIVATE PkgConfig::EGL)
  target_compile_definitions(hopperflow_render_base PRIVATE HOPPER_HAVE_EGL=1)
endif()

add_library(hopperflow_render STATIC
  plot/figure.cpp plot/figure_file.cpp plot/layout.cpp plot/plot_csv.cpp plot/plot_render.cpp plot/rich_text.cpp
  plot/ticks.cpp
  figures/curves.cpp figures/figures.cpp figures/maps.cpp figures/sweep.cpp
  movie/comparison.cpp movie/dashboard.cpp movie/dashboard_layout.cpp movie/live_analysis.cpp movie/movie.cpp
  movie/movie_data.cpp movie/panel_table.cpp movie/run_colors.cpp)
target_link_libraries(hopperflow_render PUBLIC hopperflow_render_base hopperflow::io hopperflow::analysis
  PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG Freetype::Freetype PkgConfig::CAIRO hopperflow::warnings)
add_library(hopperflow::render ALIAS hopperflow_render)
