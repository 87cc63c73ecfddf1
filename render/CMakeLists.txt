# hopperflow::render — off-screen OpenGL (OSMesa/llvmpipe), PNG, FreeType text,
# colormaps, contours and FFmpeg movies; cairo for PDF figures.
#
# Two libraries, so that drawing does not depend on run files:
#   hopperflow::render_base  render/*.cpp (context, image, text, draw, contour,
#                            colormap, video encoder, hopper view); core only:
#                            it draws Frames/fields handed to it
#   hopperflow::render       render/plot/*.cpp + render/figures/*.cpp + render/movie/*.cpp
#                            (run files -> movies and figures), linking render_base, io and analysis
# The globs pick up new files (CONFIGURE_DEPENDS re-runs them at build time).
file(GLOB HOPPER_RENDER_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hopperflow_render_base STATIC ${HOPPER_RENDER_BASE_SOURCES})
add_library(hopperflow::render_base ALIAS hopperflow_render_base)
target_link_libraries(hopperflow_render_base
  PUBLIC hopperflow::core fmt::fmt
  PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG Freetype::Freetype Threads::Threads)
if(TARGET PkgConfig::EGL)  # optional second GL backend (EGL surfaceless)
  target_link_libraries(hopperflow_render_base PRIVATE PkgConfig::EGL)
  target_compile_definitions(hopperflow_render_base PRIVATE HOPPER_HAVE_EGL=1)
endif()

file(GLOB HOPPER_RENDER_FIGURE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/plot/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/figures/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/movie/*.cpp)
if(HOPPER_RENDER_FIGURE_SOURCES)
  add_library(hopperflow_render STATIC ${HOPPER_RENDER_FIGURE_SOURCES})
  target_link_libraries(hopperflow_render PUBLIC hopperflow_render_base hopperflow::io hopperflow::analysis
    PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG Freetype::Freetype PkgConfig::CAIRO)
else()
  add_library(hopperflow_render INTERFACE)
  target_link_libraries(hopperflow_render INTERFACE hopperflow_render_base hopperflow::io hopperflow::analysis)
endif()
add_library(hopperflow::render ALIAS hopperflow_render)
