#include "render/plot/plot_render.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/error.h"
#include "render/colormap.h"
#include "render/contour.h"
#include "render/draw.h"
#include "render/gl_context.h"
#include "render/plot/rich_text.h"
#include "render/plot/surface.h"

namespace hopperflow::render::plot {

struct FontMeasure::Impl {
  std::map<long, std::unique_ptr<render::Font>> fonts;  // by size in 1/64 px
};

FontMeasure::FontMeasure() : impl_(std::make_unique<Impl>()) {}
FontMeasure::~FontMeasure() = default;

render::Font& FontMeasure::font(double px) const {
  long key = std::lround(px * 64);
  auto& f = impl_->fonts[key];
  if (!f) f = std::make_unique<render::Font>(key / 64.0);
  return *f;
}
TextExtent FontMeasure::extent(std::string_view utf8, double px) const {
  render::TextExtent e = font(px).measure(utf8);
  return {e.width, e.ascent, e.descent};
}

namespace {

const Color kBlack{0, 0, 0, 1};
const Color kFrame{0.1f, 0.1f, 0.1f, 1};

// Liang–Barsky clip of segment a–b to rectangle r; false if nothing is left.
bool clip_segment(Vec2& a, Vec2& b, const Rect& r) {
  double t0 = 0, t1 = 1;
  double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x, r.right() - a.x, a.y - r.y, r.bottom() - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  Vec2 a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

// Value at (tx, ty) in the unit cell with corners v00 (bottom-left), v10, v01,
// v11, on the four triangles around the centre (centre = mean of the corners):
// the interpolant of render/contour.h.
double split_cell_value(double v00, double v10, double v01, double v11, double tx, double ty) {
  double vc = (v00 + v10 + v01 + v11) / 4;
  // Barycentric weights inside the triangle (centre, corner a, corner b).
  auto tri = [&](double ax, double ay, double va, double bx, double by, double vb) {
    double det = (ax - 0.5) * (by - 0.5) - (bx - 0.5) * (ay - 0.5);
    double wa = ((tx - 0.5) * (by - 0.5) - (bx - 0.5) * (ty - 0.5)) / det;
    double wb = ((ax - 0.5) * (ty - 0.5) - (tx - 0.5) * (ay - 0.5)) / det;
    return vc + wa * (va - vc) + wb * (vb - vc);
  };
  bool above_main = ty >= tx, above_anti = ty >= 1 - tx;
  if (!above_main && !above_anti) return tri(0, 0, v00, 1, 0, v10);  // bottom
  if (!above_main && above_anti) return tri(1, 0, v10, 1, 1, v11);   // right
  if (above_main && above_anti) return tri(1, 1, v11, 0, 1, v01);    // top
  return tri(0, 1, v01, 0, 0, v00);                                  // left
}

// Surface on a GL canvas (the PNG path).
class GlSurface : public Surface {
 public:
  GlSurface(Canvas& c, const FontMeasure& m) : c_(c), m_(m) {}
  void line(Vec2 a, Vec2 b, double width, Color color) override { c_.line(a, b, width, color); }
  void polyline(std::span<const Vec2> pts, double width, Color color, bool closed) override {
    c_.polyline(pts, width, color, closed);
  }
  void polygon(std::span<const Vec2> v, Color color) override {  // convex: a fan
    for (std::size_t i = 1; i + 1 < v.size(); ++i) c_.triangle(v[0], v[i], v[i + 1], color);
  }
  void circle(Vec2 centre, double r, Color color) override { c_.circle(centre, r, color); }
  void ring(Vec2 centre, double r, double width, Color color) override { c_.circle_outline(centre, r, width, color); }
  void rect(Vec2 p0, Vec2 p1, Color color) override { c_.rect(p0, p1, color); }
  void rect_outline(Vec2 p0, Vec2 p1, double width, Color color) override { c_.rect_outline(p0, p1, width, color); }
  void image(const Image& img, Vec2 p0, Vec2 p1) override { c_.image(img, p0, p1); }
  void text(std::string_view utf8, double px, Vec2 origin, Color color, bool vertical,
            std::span<const double>) override {
    c_.text(m_.font(px), utf8, origin, color,
            {.h = render::HAlign::Left, .v = render::VAlign::Baseline, .rotated = vertical});
  }

 private:
  Canvas& c_;
  const FontMeasure& m_;
};

class Painter {
 public:
  Painter(Surface& c, const FontMeasure& m, const RenderOptions& opt) : c_(c), m_(m), opt_(opt) {
    unit_ = opt.font_px / 28.0;
  }

  double u(double px) const { return px * unit_; }


  void text(const TextItem& t) {
    double pen = 0;
    for (const auto& run : parse_rich_text(t.markup)) {
      double rpx = t.px * run_scale(run.level), rise = run_rise(run.level) * t.px;
      Vec2 at = t.vertical ? Vec2{t.baseline_x - rise, t.baseline_y - pen} : Vec2{t.baseline_x + pen, t.baseline_y - rise};
      std::vector<double> advances;
      for (std::size_t i = 0; i < run.text.size(); i += utf8_length(run.text, i))
        advances.push_back(m_.extent(run.text.substr(i, utf8_length(run.text, i)), rpx).width);
      c_.text(run.text, rpx, at, t.color, t.vertical, advances);
      for (double a : advances) pen += a;
    }
  }

  // A polyline through `pts`, clipped to `clip`, solid or dashed.
  void path(const std::vector<Vec2>& pts, double width, Color color, Line style, const Rect& clip) {
    if (style == Line::None) return;
    double dash = u(16), gap = u(10);
    bool on = true;          // dash pattern state, carried across the segments
    double remaining = dash;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      Vec2 a = pts[i - 1], b = pts[i];
      if (!clip_segment(a, b, clip)) continue;
      if (style == Line::Solid) {
        c_.line(a, b, width, color);
        continue;
      }
      double len = norm(b - a);
      if (!(len > 0)) continue;
      Vec2 dir = (1.0 / len) * (b - a);
      double pos = 0;
      while (pos < len) {
        double step = std::min(remaining, len - pos);
        if (on) c_.line(a + pos * dir, a + (pos + step) * dir, width, color);
        pos += step;
        remaining -= step;
        if (remaining <= 1e-9) {
          on = !on;
          remaining = on ? dash : gap;
        } else {
          break;  // segment used up inside the current dash or gap
        }
      }
    }
  }

  void marker(Vec2 p, Marker kind, double size, Color color, bool filled) {
    double r = size / 2, w = u(2.5);
    auto poly = [&](std::vector<Vec2> v) {
      if (filled) c_.polygon(v, color);
      else c_.polyline(v, w, color, true);
    };
    switch (kind) {
      case Marker::None: return;
      case Marker::Circle:
        if (filled) c_.circle(p, r, color);
        else c_.ring(p, r - w / 2, w, color);
        return;
      case Marker::Square: {
        double h = r * 0.86;
        poly({{p.x - h, p.y - h}, {p.x + h, p.y - h}, {p.x + h, p.y + h}, {p.x - h, p.y + h}});
        return;
      }
      case Marker::TriangleUp:
        poly({{p.x, p.y - 1.1 * r}, {p.x + r, p.y + 0.65 * r}, {p.x - r, p.y + 0.65 * r}});
        return;
      case Marker::TriangleDown:
        poly({{p.x, p.y + 1.1 * r}, {p.x - r, p.y - 0.65 * r}, {p.x + r, p.y - 0.65 * r}});
        return;
      case Marker::Diamond:
        poly({{p.x, p.y - 1.15 * r}, {p.x + 0.85 * r, p.y}, {p.x, p.y + 1.15 * r}, {p.x - 0.85 * r, p.y}});
        return;
    }
  }

  void series(const Series& s, const PanelLayout& p) {
    std::size_t n = std::min(s.x.size(), s.y.size());
    double lw = s.kind == SeriesKind::Fit ? opt_.line_px * 0.8 : opt_.line_px;
    // Error bands or bars first, under the lines and markers.
    if (s.error_band) band(s, p);
    for (std::size_t i = 0; i < n && i < s.yerr.size() && !s.error_band; ++i) {
      double e = s.yerr[i];
      if (!(e > 0) || !p.x.in_range(s.x[i]) || !p.y.in_range(s.y[i])) continue;
      double px = p.x.to_px(s.x[i]);
      double lo = s.y[i] - e, hi = s.y[i] + e;
      double ptop = p.y.to_px(hi);
      double pbot = p.y.scale == Scale::Log && lo <= 0 ? p.plot.bottom() : p.y.to_px(lo);
      Vec2 a{px, ptop}, b{px, pbot};
      if (!clip_segment(a, b, p.plot)) continue;
      double cap = u(7);
      c_.line(a, b, u(2), s.style.color);
      if (ptop >= p.plot.y) c_.line({px - cap, ptop}, {px + cap, ptop}, u(2), s.style.color);
      if (pbot <= p.plot.bottom()) c_.line({px - cap, pbot}, {px + cap, pbot}, u(2), s.style.color);
    }
    // Lines: broken where a point cannot be shown.
    std::vector<Vec2> run;
    auto flush = [&] {
      path(run, lw, s.style.color, s.style.line, p.plot);
      run.clear();
    };
    for (std::size_t i = 0; i < n; ++i) {
      bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (p.x.scale == Scale::Linear || s.x[i] > 0) &&
                (p.y.scale == Scale::Linear || s.y[i] > 0);
      if (!ok) {
        flush();
        continue;
      }
      run.push_back({p.x.to_px(s.x[i]), p.y.to_px(s.y[i])});
    }
    flush();
    if (s.style.marker == Marker::None) return;
    for (std::size_t i = 0; i < n; ++i)
      if (p.x.in_range(s.x[i]) && p.y.in_range(s.y[i]))
        marker({p.x.to_px(s.x[i]), p.y.to_px(s.y[i])}, s.style.marker, opt_.marker_px, s.style.color,
               s.style.filled);
  }

  void ticks(const PanelLayout& p, bool mirror) {
    const Rect& b = p.plot;
    double major = p.tick_px, minor = p.tick_px * 0.55, w = u(2);
    auto xtick = [&](double v, double len) {
      if (!p.x.in_range(v)) return;
      double x = p.x.to_px(v);
      c_.line({x, b.bottom()}, {x, b.bottom() - len}, w, kFrame);
      if (mirror) c_.line({x, b.y}, {x, b.y + len}, w, kFrame);
    };
    auto ytick = [&](double v, double len) {
      if (!p.y.in_range(v)) return;
      double y = p.y.to_px(v);
      c_.line({b.x, y}, {b.x + len, y}, w, kFrame);
      if (mirror) c_.line({b.right(), y}, {b.right() - len, y}, w, kFrame);
    };
    for (double v : p.xticks.major) xtick(v, major);
    for (double v : p.xticks.minor) xtick(v, minor);
    for (double v : p.yticks.major) ytick(v, major);
    for (double v : p.yticks.minor) ytick(v, minor);
  }

  void frame(const Rect& b) {
    c_.rect_outline({b.x, b.y}, {b.right(), b.bottom()}, u(2.2), kFrame);
  }

  void map(const Map& m, const PanelLayout& p) {
    const auto& edges = p.colorbar.edges;
    const render::Colormap& cmap = render::colormap(m.diverging ? "rdbu" : m.colormap);
    auto band_color = [&](double v) -> Color {
      auto it = std::upper_bound(edges.begin(), edges.end(), v);
      std::size_t band = std::clamp<std::size_t>(it - edges.begin(), 1, edges.size() - 1) - 1;
      double t = (band + 0.5) / (edges.size() - 1);
      render::Rgb c = cmap(t);
      return {c.r, c.g, c.b, 1};
    };
    // Filled contour bands: at every pixel the field interpolated like
    // render/contour.h does (each cell split into four triangles around its
    // centre, centre = mean of the corners), so the isolines drawn below are
    // exactly the band edges. Outside the box centres the edge values continue.
    const Rect& b = p.plot;
    const double k = c_.raster_scale();
    int w = std::max(1, static_cast<int>(std::lround(b.w * k))), h = std::max(1, static_cast<int>(std::lround(b.h * k)));
    Image img(w, h, {0, 0, 0, 0});
    auto value = [&](int ix, int iy) {
      return m.values[static_cast<std::size_t>(std::clamp(iy, 0, m.ny - 1)) * m.nx + std::clamp(ix, 0, m.nx - 1)];
    };
    const double sx = m.nx > 1 ? m.nx - 1 : 1e-9, sy = m.ny > 1 ? m.ny - 1 : 1e-9;
    for (int py = 0; py < h; ++py) {
      double y = p.y.from_px(b.y + (py + 0.5) / k);
      double fy = std::clamp((y - m.y0) / (m.y1 - m.y0) * m.ny - 0.5, 0.0, sy);
      int iy = std::min(static_cast<int>(fy), std::max(0, m.ny - 2));
      double ty = std::clamp(fy - iy, 0.0, 1.0);
      for (int px = 0; px < w; ++px) {
        double x = p.x.from_px(b.x + (px + 0.5) / k);
        double fx = std::clamp((x - m.x0) / (m.x1 - m.x0) * m.nx - 0.5, 0.0, sx);
        int ix = std::min(static_cast<int>(fx), std::max(0, m.nx - 2));
        double tx = std::clamp(fx - ix, 0.0, 1.0);
        Rgba8& out = img.at(px, py);
        double v00 = value(ix, iy), v10 = value(ix + 1, iy), v01 = value(ix, iy + 1), v11 = value(ix + 1, iy + 1);
        double own = value(static_cast<int>(std::lround(fx)), static_cast<int>(std::lround(fy)));
        double v;
        if (std::isfinite(v00) && std::isfinite(v10) && std::isfinite(v01) && std::isfinite(v11)) {
          v = split_cell_value(v00, v10, v01, v11, tx, ty);
        } else if (std::isfinite(own)) {
          v = own;  // next to a box without data: no interpolation
        } else {
          out = {200, 200, 200, 255};
          continue;
        }
        Color c = band_color(v);
        out = {static_cast<std::uint8_t>(std::lround(c.r * 255)), static_cast<std::uint8_t>(std::lround(c.g * 255)),
               static_cast<std::uint8_t>(std::lround(c.b * 255)), 255};
      }
    }
    c_.image(img, {b.x, b.y}, {b.x + w / k, b.y + h / k});
    // Isolines on the band edges (not the outermost ones, which bound the data).
    render::ScalarGrid grid;
    grid.nx = m.nx, grid.ny = m.ny;
    grid.dx = (m.x1 - m.x0) / m.nx, grid.dy = (m.y1 - m.y0) / m.ny;
    grid.x0 = m.x0 + grid.dx / 2, grid.y0 = m.y0 + grid.dy / 2;
    grid.values = m.values;
    for (std::size_t e = 1; e + 1 < edges.size(); ++e) {
      bool zero = m.diverging && std::abs(edges[e]) < 1e-12 * (edges.back() - edges.front());
      for (const auto& line : render::isolines(grid, edges[e])) {
        std::vector<Vec2> pts;
        for (Vec2 q : line) pts.push_back({p.x.to_px(q.x), p.y.to_px(q.y)});
        path(pts, u(zero ? 2.0 : 1.2), {0.1f, 0.1f, 0.1f, zero ? 0.6f : 0.35f}, Line::Solid, b);
      }
    }
    for (const auto& o : m.outlines) {
      std::vector<Vec2> r = {{p.x.to_px(o.x0), p.y.to_px(o.y0)}, {p.x.to_px(o.x1), p.y.to_px(o.y0)},
                             {p.x.to_px(o.x1), p.y.to_px(o.y1)}, {p.x.to_px(o.x0), p.y.to_px(o.y1)},
                             {p.x.to_px(o.x0), p.y.to_px(o.y0)}};
      Rect inside{b.x - 1, b.y - 1, b.w + 2, b.h + 2};
      path(r, u(5), {1, 1, 1, 1}, Line::Solid, inside);
      path(r, u(3), kBlack, Line::Dashed, inside);
    }
    for (const auto& [a, z] : m.walls)
      path({{p.x.to_px(a.x), p.y.to_px(a.y)}, {p.x.to_px(z.x), p.y.to_px(z.y)}}, u(4), kBlack, Line::Solid,
           {b.x - 1, b.y - 1, b.w + 2, b.h + 2});
  }

  void colorbar(const Map& m, const ColorbarLayout& cb) {
    const render::Colormap& cmap = render::colormap(m.diverging ? "rdbu" : m.colormap);
    std::size_t bands = cb.edges.size() - 1;
    for (std::size_t k = 0; k < bands; ++k) {
      render::Rgb c = cmap((k + 0.5) / bands);
      double y0 = cb.axis.to_px(cb.edges[k]), y1 = cb.axis.to_px(cb.edges[k + 1]);
      c_.rect({cb.bar.x, y1}, {cb.bar.right(), y0}, {c.r, c.g, c.b, 1});
    }
    c_.rect_outline({cb.bar.x, cb.bar.y}, {cb.bar.right(), cb.bar.bottom()}, u(2), kFrame);
    for (double v : cb.ticks.major) {
      double y = cb.axis.to_px(v);
      c_.line({cb.bar.right() - u(8), y}, {cb.bar.right(), y}, u(2), kFrame);
    }
  }

  void legend(const Axes& ax, const PanelLayout& p) {
    const Rect& r = p.legend;
    c_.rect({r.x, r.y}, {r.right(), r.bottom()}, {1, 1, 1, 0.88f});
    c_.rect_outline({r.x, r.y}, {r.right(), r.bottom()}, u(1.5), {0.6f, 0.6f, 0.6f, 1});
    for (const auto& e : p.legend_entries) {
      const Series& s = ax.series[e.series];
      double y = e.sample.y + e.sample.h / 2;
      if (s.style.line != Line::None)
        path({{e.sample.x, y}, {e.sample.right(), y}}, opt_.line_px, s.style.color, s.style.line,
             {e.sample.x - 1, e.sample.y, e.sample.w + 2, e.sample.h});
      if (s.style.marker != Marker::None)
        marker({e.sample.x + e.sample.w / 2, y}, s.style.marker, opt_.marker_px, s.style.color, s.style.filled);
      text(e.label);
    }
  }

 private:
  // The one-sigma band y ± yerr of a line, translucent, cut to the plot box.
  void band(const Series& s, const PanelLayout& p) {
    std::size_t n = std::min({s.x.size(), s.y.size(), s.yerr.size()});
    Color fill = s.style.color;
    fill.a *= 0.22f;
    const Rect& b = p.plot;
    auto corner = [&](std::size_t i, double v) {
      double y = p.y.scale == Scale::Log && v <= 0 ? b.bottom() : p.y.to_px(v);
      return Vec2{p.x.to_px(s.x[i]), std::clamp(y, b.y, b.bottom())};
    };
    for (std::size_t i = 0; i + 1 < n; ++i) {
      std::size_t j = i + 1;
      if (!(s.yerr[i] > 0) || !(s.yerr[j] > 0) || !p.x.in_range(s.x[i]) || !p.x.in_range(s.x[j]) ||
          !std::isfinite(s.y[i]) || !std::isfinite(s.y[j]))
        continue;
      Vec2 q[4] = {corner(i, s.y[i] + s.yerr[i]), corner(j, s.y[j] + s.yerr[j]), corner(j, s.y[j] - s.yerr[j]),
                   corner(i, s.y[i] - s.yerr[i])};
      c_.polygon(q, fill);
    }
  }

  Surface& c_;
  const FontMeasure& m_;
  RenderOptions opt_;
  double unit_ = 1;
};

}  // namespace

void paint_figure(const Figure& fig, const FigureLayout& lay, const RenderOptions& options, const FontMeasure& measure,
                  Surface& surface) {
  Painter paint(surface, measure, options);
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    const Axes& ax = fig.panels[i];
    const PanelLayout& p = lay.panels[i];
    if (ax.map) {
      paint.map(*ax.map, p);
      paint.colorbar(*ax.map, p.colorbar);
    }
    for (const auto& s : ax.series) paint.series(s, p);
    paint.ticks(p, !ax.map);
    paint.frame(p.plot);
    if (p.has_legend) paint.legend(ax, p);
    for (const auto& t : p.texts) paint.text(t);
  }
  for (const auto& t : lay.texts) paint.text(t);
}

void draw_figure(Canvas& canvas, const Figure& fig, const FigureLayout& lay, const RenderOptions& options,
                 const FontMeasure& measure) {
  GlSurface surface(canvas, measure);
  paint_figure(fig, lay, options, measure, surface);
}

void draw_text(Canvas& canvas, const FontMeasure& measure, const TextItem& text) {
  GlSurface surface(canvas, measure);
  Painter(surface, measure, RenderOptions{}).text(text);
}

Image render_figure(const Figure& fig, const RenderOptions& options) {
  FontMeasure measure;
  FigureLayout lay = layout_figure(fig, options, measure);
  GlContext gl(lay.width, lay.height, {.samples = 4});
  Canvas canvas(gl);
  canvas.clear({1, 1, 1, 1});
  GlSurface surface(canvas, measure);
  paint_figure(fig, lay, options, measure, surface);
  return canvas.read();
}

}  // namespace hopperflow::render::plot
