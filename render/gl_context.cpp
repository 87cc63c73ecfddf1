#include "render/gl_context.h"

// render/gl.h first: it asks for the GL prototypes before osmesa.h pulls in gl.h.
#include "render/gl.h"
#include <GL/osmesa.h>
#ifdef HOPPER_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#else
using EGLDisplay = void*;
using EGLContext = void*;
#define EGL_NO_DISPLAY nullptr
#define EGL_NO_CONTEXT nullptr
#endif

#include <cstdlib>
#include <cstring>
#include <fmt/core.h>
#include <vector>

#include "core/error.h"

namespace hopperflow::render {

struct GlContext::Impl {
  int width = 0, height = 0, samples = 1;
  GlBackend backend = GlBackend::OSMesa;
  OSMesaContext ctx = nullptr;
  EGLDisplay egl_display = EGL_NO_DISPLAY;
  EGLContext egl_context = EGL_NO_CONTEXT;
  std::vector<std::uint8_t> buffer;  // OSMesa's window colour buffer (drawing goes to the FBOs)
  GLuint msaa_fbo = 0, msaa_color = 0;  // multisampled target (samples > 1)
  GLuint fbo = 0, color = 0;            // single-sample target, read back by read_pixels
  std::string renderer, version;
};

namespace {

bool env_is_set(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

std::string gl_string(GLenum what) {
  const auto* s = reinterpret_cast<const char*>(glGetString(what));
  return s ? s : "";
}

GlBackend choose_backend(GlBackend asked) {
  if (asked != GlBackend::Auto) return asked;
  const char* env = std::getenv("HOPPER_GL_BACKEND");
  if (!env || !*env || std::strcmp(env, "osmesa") == 0) return GlBackend::OSMesa;
  if (std::strcmp(env, "egl") == 0) return GlBackend::EGL;
  throw Error(fmt::format("HOPPER_GL_BACKEND='{}' is not 'osmesa' or 'egl'", env));
}

// GL entry points are the ones libOSMesa exports; they dispatch through Mesa's
// shared libglapi, which eglMakeCurrent also sets, so they serve EGL contexts too.
void create_egl(EGLDisplay& display, EGLContext& context);

}  // namespace

GlContext::GlContext(int width, int height, GlOptions options) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw Error(fmt::format("GL context: size {}x{} is not in 1..16384", width, height));
  // Mesa may pick softpipe where llvmpipe is available; ask for llvmpipe unless
  // the user chose a driver.
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  auto& m = *impl_;
  m.width = width;
  m.height = height;
  m.backend = choose_backend(options.backend);
  m.buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (m.backend == GlBackend::EGL) {
    create_egl(m.egl_display, m.egl_context);
  } else {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!m.ctx) throw Error("GL context: OSMesaCreateContextAttribs failed (no OpenGL 3.3 core profile from OSMesa)");
    if (!OSMesaMakeCurrent(m.ctx, m.buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(m.ctx);
      throw Error(fmt::format("GL context: OSMesaMakeCurrent failed for {}x{}", width, height));
    }
  }
  m.renderer = gl_string(GL_RENDERER);
  m.version = gl_string(GL_VERSION);
  if (m.renderer.find("llvmpipe") == std::string::npos && !env_is_set("HOPPER_ALLOW_SOFTPIPE")) {
    const std::string r = m.renderer;
    if (m.ctx) OSMesaDestroyContext(m.ctx);
#ifdef HOPPER_HAVE_EGL
    if (m.egl_context != EGL_NO_CONTEXT) eglDestroyContext(m.egl_display, m.egl_context);
#endif
    m.ctx = nullptr;
    m.egl_context = EGL_NO_CONTEXT;
    throw Error(fmt::format(
        "GL context: renderer is '{}', not llvmpipe; rendering would be very slow. Install Mesa's llvmpipe "
        "(libosmesa6 built with LLVM), set GALLIUM_DRIVER=llvmpipe, or set HOPPER_ALLOW_SOFTPIPE=1 to accept it",
        r));
  }
  m.samples = 1;
  if (options.samples > 1) {
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    m.samples = std::min(options.samples, static_cast<int>(max_samples));
  }
  // Draw into our own framebuffer objects: reading them back is a plain copy,
  // while OSMesa's window framebuffer is copied out on every glFinish.
  glGenFramebuffers(1, &m.fbo);
  glGenRenderbuffers(1, &m.color);
  glBindRenderbuffer(GL_RENDERBUFFER, m.color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.color);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error("GL context: framebuffer is incomplete");
  if (m.samples > 1) {
    glGenFramebuffers(1, &m.msaa_fbo);
    glGenRenderbuffers(1, &m.msaa_color);
    glBindRenderbuffer(GL_RENDERBUFFER, m.msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, m.samples, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.msaa_color);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error(fmt::format("GL context: {}x MSAA framebuffer is incomplete", m.samples));
  }
  bind_draw_framebuffer();
  glViewport(0, 0, width, height);
}

GlContext::~GlContext() {
  if (!impl_ || (!impl_->ctx && impl_->egl_context == EGL_NO_CONTEXT)) return;
  make_current();
  if (impl_->msaa_fbo) glDeleteFramebuffers(1, &impl_->msaa_fbo);
  if (impl_->msaa_color) glDeleteRenderbuffers(1, &impl_->msaa_color);
  glDeleteFramebuffers(1, &impl_->fbo);
  glDeleteRenderbuffers(1, &impl_->color);
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
#ifdef HOPPER_HAVE_EGL
  if (impl_->egl_context != EGL_NO_CONTEXT) {
    eglMakeCurrent(impl_->egl_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(impl_->egl_display, impl_->egl_context);  // the display stays initialised for other contexts
  }
#endif
}

#ifdef HOPPER_HAVE_EGL
namespace {
void create_egl(EGLDisplay& display, EGLContext& context) {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) throw Error("GL context: EGL has no eglGetPlatformDisplayEXT");
  display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
    throw Error(fmt::format("GL context: EGL surfaceless display unavailable (EGL error 0x{:x})", eglGetError()));
  if (!eglBindAPI(EGL_OPENGL_API)) throw Error("GL context: EGL cannot bind the OpenGL API");
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (context == EGL_NO_CONTEXT)
    throw Error(fmt::format("GL context: EGL has no OpenGL 3.3 core context (EGL error 0x{:x})", eglGetError()));
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    context = EGL_NO_CONTEXT;
    throw Error(fmt::format("GL context: eglMakeCurrent failed (EGL error 0x{:x})", eglGetError()));
  }
}
}  // namespace
#else
namespace {
void create_egl(EGLDisplay&, EGLContext&) { throw Error("GL context: this build has no EGL (libegl-dev was not found)"); }
}  // namespace
#endif

int GlContext::width() const { return impl_->width; }
int GlContext::height() const { return impl_->height; }
int GlContext::samples() const { return impl_->samples; }
const std::string& GlContext::renderer() const { return impl_->renderer; }
const std::string& GlContext::version() const { return impl_->version; }

GlBackend GlContext::backend() const { return impl_->backend; }

void GlContext::make_current() {
#ifdef HOPPER_HAVE_EGL
  if (impl_->backend == GlBackend::EGL) {
    if (!eglMakeCurrent(impl_->egl_display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->egl_context))
      throw Error("GL context: eglMakeCurrent failed");
    return;
  }
#endif
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, impl_->width, impl_->height))
    throw Error("GL context: OSMesaMakeCurrent failed");
}

void GlContext::bind_draw_framebuffer() {
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->msaa_fbo ? impl_->msaa_fbo : impl_->fbo);
}

Image GlContext::read_pixels() {
  Image img;
  read_pixels(img);
  return img;
}

void GlContext::read_pixels(Image& into) {
  auto& m = *impl_;
  if (m.msaa_fbo) {  // resolve
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo);
    glBlitFramebuffer(0, 0, m.width, m.height, 0, 0, m.width, m.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (into.width != m.width || into.height != m.height) into = Image(m.width, m.height);
  glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_UNSIGNED_BYTE, into.pixels.data());
  bind_draw_framebuffer();
}

}  // namespace hopperflow::render
