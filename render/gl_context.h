#pragma once
// GlContext — an off-screen OpenGL 3.3 core context of a fixed size, on Mesa's
// OSMesa (llvmpipe; default) or EGL surfaceless (same Mesa, `backend = EGL` or
// HOPPER_GL_BACKEND=egl). Drawing always goes to the context's own framebuffer
// object, so both backends behave the same. It refuses any renderer but llvmpipe (softpipe is ~70x
// slower) unless HOPPER_ALLOW_SOFTPIPE=1, and sets GALLIUM_DRIVER=llvmpipe if
// the environment does not choose. With samples > 1 drawing goes to a
// multisampled framebuffer that read_pixels() resolves. read_pixels() copies
// framebuffer row k to image row k: drawing code puts the picture's top at
// framebuffer row 0 (Canvas maps y down), so no row flip is needed.
//
//   render::GlContext gl(1920, 1080, {.samples = 4});
//   render::Canvas canvas(gl);            // render/draw.h
//   canvas.clear({1, 1, 1, 1});
//   canvas.circle({960, 540}, 100, {0, 0, 1, 1});
//   render::Image img = canvas.read();    // = gl.read_pixels() after a flush
//   fmt::print("{}\n", gl.renderer());    // "llvmpipe (LLVM 15.0.6, 256 bits)"
//
// One context per thread; a context is current on the thread that made it
// (make_current() to move it). Not copyable.
#include <memory>
#include <string>

#include "render/image.h"

namespace hopperflow::render {

enum class GlBackend {
  Auto,    // HOPPER_GL_BACKEND=osmesa|egl if set, else OSMesa
  OSMesa,  // OSMesaCreateContextAttribs, core profile 3.3
  EGL,     // EGL_PLATFORM_SURFACELESS_MESA (no window system), core profile 3.3
};

struct GlOptions {
  int samples = 1;                      // MSAA samples (1 = none; shapes are antialiased in the shader anyway)
  GlBackend backend = GlBackend::Auto;
};

class GlContext {
 public:
  // Throws hopperflow::Error if no context can be made, the size is not
  // positive, or the renderer is not llvmpipe.
  GlContext(int width, int height, GlOptions options = {});
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  int width() const;
  int height() const;
  int samples() const;
  const std::string& renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& version() const;   // GL_VERSION
  GlBackend backend() const;            // OSMesa or EGL (never Auto)

  void make_current();
  // Binds the framebuffer to draw into (the multisampled one if samples > 1).
  void bind_draw_framebuffer();
  // Finishes drawing and returns the frame as RGBA8, rows top-down.
  Image read_pixels();
  void read_pixels(Image& into);  // reuses `into`'s storage

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hopperflow::render
