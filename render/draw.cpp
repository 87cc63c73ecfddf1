#include "render/draw.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "render/gl.h"

namespace hopperflow::render {

namespace {

// One vertex format for every shape; `kind` selects the coverage rule in the
// fragment shader, `aux` carries its parameters (see kFragmentBody).
struct Vertex {
  float x, y;
  float r, g, b, a;
  float aux[4];
  float kind;
};

enum Kind : int { kSolid = 0, kLine = 1, kDisk = 2, kGlyph = 3, kImage = 4, kRing = 5, kEdgedDisk = 6 };

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec2 pos;
layout(location = 1) in vec4 color;
layout(location = 2) in vec4 aux;
layout(location = 3) in float kind;
uniform vec2 viewport;
out vec4 v_color;
out vec4 v_aux;
flat out int v_kind;
void main() {
  // y down from the top, which is framebuffer row 0: read-back needs no flip.
  gl_Position = vec4(pos.x / viewport.x * 2.0 - 1.0, pos.y / viewport.y * 2.0 - 1.0, 0.0, 1.0);
  v_color = color;
  v_aux = aux;
  v_kind = int(kind + 0.5);
}
)";

// Fragment shaders, one per class of shape so that llvmpipe (which runs every
// branch of a shader for every pixel) never pays for texture fetches or
// distance maths a shape does not need. Coverage rules (distances in pixels,
// +0.5 centres the 1-px ramp on the edge):
//   line:  aux = (along, across, half_length, half_width)
//   disk:  aux = (dx, dy, radius, -)
//   ring:  aux = (dx, dy, outer, inner)
//   edged disk: aux = (dx, dy, radius, edge width); the edge is the fill darkened to 60 %
//   glyph: aux = (u, v) in the R8 atlas; image: aux = (u, v) in an RGBA texture
constexpr const char* kFragmentHead = R"(#version 330 core
in vec4 v_color;
in vec4 v_aux;
flat in int v_kind;
uniform sampler2D tex;
out vec4 frag;
)";
enum Program : int { kSolidProgram = 0, kShapeProgram = 1, kGlyphProgram = 2, kImageProgram = 3, kPrograms = 4 };
constexpr const char* kFragmentBody[kPrograms] = {
    // solid triangles
    R"(void main() { frag = v_color; })",
    // antialiased lines, disks, rings, edged disks
    R"(void main() {
  vec4 c = v_color;
  float cov = 1.0;
  if (v_kind == 1) {
    cov = clamp(v_aux.w - abs(v_aux.y) + 0.5, 0.0, 1.0) * clamp(v_aux.z - abs(v_aux.x) + 0.5, 0.0, 1.0);
  } else {
    float d = length(v_aux.xy);
    cov = clamp(v_aux.z - d + 0.5, 0.0, 1.0);
    if (v_kind == 5) cov *= clamp(d - v_aux.w + 0.5, 0.0, 1.0);
    if (v_kind == 6) c.rgb *= mix(1.0, 0.6, clamp(d - (v_aux.z - v_aux.w) + 0.5, 0.0, 1.0));
  }
  if (cov <= 0.0) discard;
  frag = vec4(c.rgb, c.a * cov);
})",
    // glyphs: coverage from the atlas
    R"(void main() {
  float cov = texture(tex, v_aux.xy).r;
  if (cov <= 0.0) discard;
  frag = vec4(v_color.rgb, v_color.a * cov);
})",
    // images
    R"(void main() { frag = v_color * texture(tex, v_aux.xy); })",
};

GLuint compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw Error(fmt::format("canvas: shader compile failed: {}", log));
  }
  return s;
}

struct Batch {
  int program = kSolidProgram;
  GLuint texture = 0;
  std::size_t first = 0, count = 0;
};

}  // namespace

struct Canvas::Impl {
  GlContext* gl = nullptr;
  GLuint programs[kPrograms] = {}, vao = 0, vbo = 0;
  GLint viewport_loc[kPrograms] = {};
  std::vector<Vertex> vertices;
  std::vector<Batch> batches;
  GLuint current_texture = 0;
  std::size_t vbo_capacity = 0;
  struct FontTexture {
    GLuint id = 0;
    std::uint64_t version = 0;
    int height = 0;
  };
  std::unordered_map<const Font*, FontTexture> font_textures;
  std::vector<GLuint> image_textures;  // freed after each flush

  void push(const Vertex& v) { vertices.push_back(v); }
  void use(int program, GLuint tex = 0) {
    if (batches.empty() || batches.back().texture != tex || batches.back().program != program) {
      close_batch();
      batches.push_back({program, tex, vertices.size(), 0});
    }
  }
  void close_batch() {
    if (!batches.empty()) batches.back().count = vertices.size() - batches.back().first;
  }
  // Appends the two triangles of quad p0 p1 p2 p3 (in order around it).
  void quad(const Vertex (&q)[4]) {
    for (int i : {0, 1, 2, 0, 2, 3}) push(q[i]);
  }
  // Square of half-size e around centre c whose aux.xy is the offset from c
  // (disk-like kinds); aux.zw = (p2, p3).
  void round_quad(Vec2 c, double e, Color color, float p2, float p3, int kind) {
    use(kShapeProgram);
    const float fe = static_cast<float>(e);
    quad({vert({c.x - e, c.y - e}, color, -fe, -fe, p2, p3, kind), vert({c.x + e, c.y - e}, color, fe, -fe, p2, p3, kind),
          vert({c.x + e, c.y + e}, color, fe, fe, p2, p3, kind), vert({c.x - e, c.y + e}, color, -fe, fe, p2, p3, kind)});
  }
  static Vertex vert(Vec2 p, Color c, float a0, float a1, float a2, float a3, int kind) {
    return Vertex{static_cast<float>(p.x), static_cast<float>(p.y), c.r, c.g, c.b, c.a, {a0, a1, a2, a3},
                  static_cast<float>(kind)};
  }
  GLuint font_texture(Font& font) {
    auto& ft = font_textures[&font];
    if (ft.id == 0) glGenTextures(1, &ft.id);
    if (ft.version != font.atlas_version()) {
      close_batch();
      flush_draws();  // glyphs drawn so far used the old upload; keep them
      glBindTexture(GL_TEXTURE_2D, ft.id);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      if (ft.height == font.atlas_height())  // new glyphs in the same atlas: no reallocation
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, font.atlas_width(), font.atlas_height(), GL_RED, GL_UNSIGNED_BYTE,
                        font.atlas().data());
      else
        glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, font.atlas_width(), font.atlas_height(), 0, GL_RED, GL_UNSIGNED_BYTE,
                     font.atlas().data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      ft.version = font.atlas_version();
      ft.height = font.atlas_height();
    }
    return ft.id;
  }
  void flush_draws() {
    close_batch();
    if (vertices.empty()) {
      batches.clear();
      return;
    }
    gl->bind_draw_framebuffer();
    glViewport(0, 0, gl->width(), gl->height());
    for (int p = 0; p < kPrograms; ++p) {
      glUseProgram(programs[p]);
      glUniform2f(viewport_loc[p], static_cast<float>(gl->width()), static_cast<float>(gl->height()));
    }
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    const std::size_t bytes = vertices.size() * sizeof(Vertex);
    if (bytes > vbo_capacity) {
      vbo_capacity = bytes * 2;
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vbo_capacity), nullptr, GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), vertices.data());
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glActiveTexture(GL_TEXTURE0);
    for (const Batch& b : batches) {
      if (b.count == 0) continue;
      glUseProgram(programs[b.program]);
      glBindTexture(GL_TEXTURE_2D, b.texture);
      glDrawArrays(GL_TRIANGLES, static_cast<GLint>(b.first), static_cast<GLsizei>(b.count));
    }
    vertices.clear();
    batches.clear();
    if (!image_textures.empty()) {
      glDeleteTextures(static_cast<GLsizei>(image_textures.size()), image_textures.data());
      image_textures.clear();
    }
  }
};

Canvas::Canvas(GlContext& gl) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.gl = &gl;
  gl.make_current();
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertex);
  for (int p = 0; p < kPrograms; ++p) {
    const std::string src = std::string(kFragmentHead) + kFragmentBody[p];
    const GLuint fs = compile(GL_FRAGMENT_SHADER, src.c_str());
    m.programs[p] = glCreateProgram();
    glAttachShader(m.programs[p], vs);
    glAttachShader(m.programs[p], fs);
    glLinkProgram(m.programs[p]);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(m.programs[p], GL_LINK_STATUS, &ok);
    if (!ok) throw Error("canvas: shader link failed");
    m.viewport_loc[p] = glGetUniformLocation(m.programs[p], "viewport");
    glUseProgram(m.programs[p]);
    glUniform1i(glGetUniformLocation(m.programs[p], "tex"), 0);
  }
  glDeleteShader(vs);
  glGenVertexArrays(1, &m.vao);
  glGenBuffers(1, &m.vbo);
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  const auto stride = static_cast<GLsizei>(sizeof(Vertex));
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, x)));
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, r)));
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, aux)));
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, kind)));
  for (GLuint i = 0; i < 4; ++i) glEnableVertexAttribArray(i);
}

Canvas::~Canvas() {
  auto& m = *impl_;
  m.gl->make_current();
  for (auto& [font, ft] : m.font_textures) glDeleteTextures(1, &ft.id);
  if (!m.image_textures.empty()) glDeleteTextures(static_cast<GLsizei>(m.image_textures.size()), m.image_textures.data());
  glDeleteBuffers(1, &m.vbo);
  glDeleteVertexArrays(1, &m.vao);
  for (GLuint p : m.programs) glDeleteProgram(p);
}

int Canvas::width() const { return impl_->gl->width(); }
int Canvas::height() const { return impl_->gl->height(); }

void Canvas::clear(Color color) {
  impl_->vertices.clear();
  impl_->batches.clear();
  impl_->gl->bind_draw_framebuffer();
  glDisable(GL_SCISSOR_TEST);  // glClear obeys the scissor: a clip must not survive into the next frame
  glClearColor(color.r, color.g, color.b, color.a);
  glClear(GL_COLOR_BUFFER_BIT);
}

void Canvas::circle(Vec2 c, double r, Color color) {
  if (r > 0) impl_->round_quad(c, r + 1.0, color, static_cast<float>(r), 0, kDisk);
}

void Canvas::circle_with_edge(Vec2 c, double r, double edge_width, Color color) {
  if (r > 0) impl_->round_quad(c, r + 1.0, color, static_cast<float>(r), static_cast<float>(edge_width), kEdgedDisk);
}

void Canvas::circle_outline(Vec2 c, double r, double width, Color color) {
  const double outer = r + width / 2, inner = std::max(0.0, r - width / 2);
  impl_->round_quad(c, outer + 1.0, color, static_cast<float>(outer), static_cast<float>(inner), kRing);
}

void Canvas::line(Vec2 a, Vec2 b, double width, Color color) {
  const Vec2 d = b - a;
  const double len = norm(d);
  if (!(width > 0)) return;
  const Vec2 t = len > 0 ? (1.0 / len) * d : Vec2{1, 0};
  const Vec2 n{-t.y, t.x};
  const double hw = width / 2, hl = len / 2 + hw;  // square caps
  const double ex = hl + 1.0, ey = hw + 1.0;        // 1 px margin for the AA ramp
  const Vec2 mid = 0.5 * (a + b);
  auto& m = *impl_;
  m.use(kShapeProgram);
  const float fhl = static_cast<float>(hl), fhw = static_cast<float>(hw), fx = static_cast<float>(ex),
              fy = static_cast<float>(ey);
  m.quad({Impl::vert(mid - ex * t - ey * n, color, -fx, -fy, fhl, fhw, kLine),
          Impl::vert(mid + ex * t - ey * n, color, fx, -fy, fhl, fhw, kLine),
          Impl::vert(mid + ex * t + ey * n, color, fx, fy, fhl, fhw, kLine),
          Impl::vert(mid - ex * t + ey * n, color, -fx, fy, fhl, fhw, kLine)});
}

void Canvas::polyline(std::span<const Vec2> points, double width, Color color, bool closed) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) line(points[i], points[i + 1], width, color);
  if (closed && points.size() > 2) line(points.back(), points.front(), width, color);
}

void Canvas::rect(Vec2 p0, Vec2 p1, Color color) {
  auto& m = *impl_;
  m.use(kSolidProgram);
  m.quad({Impl::vert({p0.x, p0.y}, color, 0, 0, 0, 0, kSolid), Impl::vert({p1.x, p0.y}, color, 0, 0, 0, 0, kSolid),
          Impl::vert({p1.x, p1.y}, color, 0, 0, 0, 0, kSolid), Impl::vert({p0.x, p1.y}, color, 0, 0, 0, 0, kSolid)});
}

void Canvas::rect_outline(Vec2 p0, Vec2 p1, double width, Color color) {
  const Vec2 pts[4] = {{p0.x, p0.y}, {p1.x, p0.y}, {p1.x, p1.y}, {p0.x, p1.y}};
  polyline(pts, width, color, true);
}

void Canvas::triangle(Vec2 a, Vec2 b, Vec2 c, Color ca, Color cb, Color cc) {
  auto& m = *impl_;
  m.use(kSolidProgram);
  m.push(Impl::vert(a, ca, 0, 0, 0, 0, kSolid));
  m.push(Impl::vert(b, cb, 0, 0, 0, 0, kSolid));
  m.push(Impl::vert(c, cc, 0, 0, 0, 0, kSolid));
}

void Canvas::mesh(std::span<const Vec2> vertices, std::span<const Color> colors, std::span<const std::uint32_t> indices) {
  if (colors.size() != vertices.size()) throw Error("canvas: mesh needs one colour per vertex");
  auto& m = *impl_;
  m.use(kSolidProgram);
  for (std::uint32_t i : indices) {
    if (i >= vertices.size()) throw Error(fmt::format("canvas: mesh index {} out of range", i));
    m.push(Impl::vert(vertices[i], colors[i], 0, 0, 0, 0, kSolid));
  }
}

void Canvas::text(Font& font, std::string_view utf8, Vec2 anchor, Color color, TextPlacement placement) {
  auto& m = *impl_;
  const auto quads = font.layout(utf8, anchor, placement);  // may add glyphs to the atlas
  const GLuint tex = m.font_texture(font);
  m.use(kGlyphProgram, tex);
  const float iw = 1.0f / static_cast<float>(font.atlas_width()), ih = 1.0f / static_cast<float>(font.atlas_height());
  for (const GlyphQuad& q : quads) {
    const float u0 = q.ax * iw, v0 = q.ay * ih, u1 = (q.ax + q.aw) * iw, v1 = (q.ay + q.ah) * ih;
    m.quad({Impl::vert(q.corner[0], color, u0, v0, 0, 0, kGlyph), Impl::vert(q.corner[1], color, u1, v0, 0, 0, kGlyph),
            Impl::vert(q.corner[2], color, u1, v1, 0, 0, kGlyph), Impl::vert(q.corner[3], color, u0, v1, 0, 0, kGlyph)});
  }
}

void Canvas::image(const Image& img, Vec2 p0, Vec2 p1, Color tint) {
  if (img.empty()) return;
  auto& m = *impl_;
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, img.width, img.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  m.image_textures.push_back(tex);
  m.use(kImageProgram, tex);
  m.quad({Impl::vert({p0.x, p0.y}, tint, 0, 0, 0, 0, kImage), Impl::vert({p1.x, p0.y}, tint, 1, 0, 0, 0, kImage),
          Impl::vert({p1.x, p1.y}, tint, 1, 1, 0, 0, kImage), Impl::vert({p0.x, p1.y}, tint, 0, 1, 0, 0, kImage)});
}

void Canvas::clip(Vec2 p0, Vec2 p1) {
  impl_->flush_draws();  // shapes so far are drawn unclipped
  const int x0 = static_cast<int>(std::floor(std::min(p0.x, p1.x))), x1 = static_cast<int>(std::ceil(std::max(p0.x, p1.x)));
  const int y0 = static_cast<int>(std::floor(std::min(p0.y, p1.y))), y1 = static_cast<int>(std::ceil(std::max(p0.y, p1.y)));
  impl_->gl->bind_draw_framebuffer();
  glEnable(GL_SCISSOR_TEST);
  glScissor(x0, y0, x1 - x0, y1 - y0);  // framebuffer row 0 is the top (see kVertex)
}

void Canvas::unclip() {
  impl_->flush_draws();
  glDisable(GL_SCISSOR_TEST);
}

void Canvas::flush() { impl_->flush_draws(); }

Image Canvas::read() {
  flush();
  return impl_->gl->read_pixels();
}

void Canvas::read(Image& into) {
  flush();
  impl_->gl->read_pixels(into);
}

}  // namespace hopperflow::render
