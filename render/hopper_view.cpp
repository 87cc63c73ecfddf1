#include "render/hopper_view.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "core/error.h"
#include "core/funnel.h"
#include "render/colormap.h"
#include "render/contour.h"

namespace hopperflow::render {

namespace {
Color to_color(Rgb c, float a = 1) { return {c.r, c.g, c.b, a}; }
}  // namespace

ScalarGrid corner_grid(const FieldGrid& g, std::span<const double> box) {
  ScalarGrid s{.nx = g.nx + 1, .ny = g.ny + 1, .x0 = 0, .y0 = 0, .dx = g.box, .dy = g.box, .values = {}};
  s.values.assign(static_cast<std::size_t>(s.nx) * s.ny, std::nan(""));
  for (int iy = 0; iy <= g.ny; ++iy)
    for (int ix = 0; ix <= g.nx; ++ix) {
      double sum = 0;
      int n = 0;
      for (int by = iy - 1; by <= iy; ++by)
        for (int bx = ix - 1; bx <= ix; ++bx) {
          if (bx < 0 || by < 0 || bx >= g.nx || by >= g.ny) continue;
          const double v = box[g.index(bx, by)];
          if (std::isfinite(v)) {
            sum += v;
            ++n;
          }
        }
      if (n) s.values[static_cast<std::size_t>(iy) * s.nx + ix] = sum / n;
    }
  return s;
}

HopperView::HopperView(const SceneDesc& scene, HopperViewStyle style)
    : scene_(scene), style_(std::move(style)), disk_map_(&colormap(style_.disks.colormap)) {
  style_.disks.check("disk colours");
  if (style_.field != FieldDraw::None) {
    style_.field_scale.check("field colours");
    levels_ = style_.field_levels.empty() ? style_.field_scale.band_edges(12) : style_.field_levels;
    for (std::size_t k = 1; k < levels_.size(); ++k)
      if (!(levels_[k] > levels_[k - 1])) throw Error("field levels must increase");
    // Band b holds [levels[b-1], levels[b]); the outermost bands take the end colours.
    const ColorScale& fs = style_.field_scale;
    band_color_.resize(levels_.size() + 1);
    for (std::size_t b = 0; b <= levels_.size(); ++b) {
      const double t = b == 0 ? 0.0
                       : b == levels_.size()
                           ? 1.0
                           : 0.5 * (fs.position(levels_[b - 1]) + fs.position(levels_[b]));
      band_color_[b] = to_color(colormap(fs.colormap)(t));
    }
  }
  place({0, 0}, {100, 100});
}

void HopperView::place(Vec2 top_left, Vec2 size) {
  s_ = std::min(size.x / scene_.width, size.y / scene_.height);
  const double w = s_ * scene_.width, h = s_ * scene_.height;
  ox_ = std::round(top_left.x + (size.x - w) / 2);
  oy_ = std::round(top_left.y + (size.y - h) / 2 + h);
}

Vec2 HopperView::to_screen(Vec2 w) const { return {ox_ + s_ * w.x, oy_ - s_ * std::min(w.y, scene_.height)}; }
double HopperView::scale() const { return s_; }
Vec2 HopperView::top_left() const { return {ox_, oy_ - s_ * scene_.height}; }
Vec2 HopperView::size() const { return {s_ * scene_.width, s_ * scene_.height}; }

void HopperView::draw_container(Canvas& c) const {
  const Color wall{0.15f, 0.15f, 0.15f, 1};
  const double lw = std::max(2.0, 0.12 * s_);
  const double w = scene_.width, h = scene_.height;
  if (!scene_.periodic_x) {
    c.line(to_screen({0, 0}), to_screen({0, h}), lw, wall);
    c.line(to_screen({w, 0}), to_screen({w, h}), lw, wall);
  }
  if (!scene_.periodic_y) {
    if (has_funnel(scene_)) {
      // The solid triangles under the inclined walls, then the walls.
      const Color solid{0.78f, 0.78f, 0.78f, 1};
      for (const FunnelWall& fw : funnel_walls(scene_)) {
        const Vec2 top = fw.top();
        c.triangle(to_screen(fw.corner), to_screen(top), to_screen({top.x, 0}), solid);
        c.line(to_screen(fw.corner), to_screen(top), lw, wall);
      }
    } else if (scene_.base == BaseKind::Hopper) {
      const double a = (w - scene_.opening) / 2, b = (w + scene_.opening) / 2;
      if (a > 0) c.line(to_screen({0, 0}), to_screen({a, 0}), lw, wall);
      if (b < w) c.line(to_screen({b, 0}), to_screen({w, 0}), lw, wall);
    } else {
      c.line(to_screen({0, 0}), to_screen({w, 0}), lw, wall);
    }
    if (scene_.lid) c.line(to_screen({0, h}), to_screen({w, h}), 0.5 * lw, {0.5f, 0.5f, 0.5f, 1});
  }
}

void HopperView::draw_field_map(Canvas& c, const HopperFrame& f) const {
  if (!f.grid || f.field.size() != f.grid->size()) return;
  const ScalarGrid g = corner_grid(*f.grid, f.field);
  const Bands bands = filled_bands(g, levels_);
  for (std::size_t t = 0; t < bands.band.size(); ++t) {
    const Vec2* v = &bands.vertices[3 * t];
    c.triangle(to_screen(v[0]), to_screen(v[1]), to_screen(v[2]), band_color_[bands.band[t]]);
  }
  draw_isolines(c, f);
}

// Opaque greys: the square-capped segments of an isoline overlap at their
// joints, and translucent ink would darken every joint into a dash.
void HopperView::draw_isolines(Canvas& c, const HopperFrame& f) const {
  if (!f.grid || f.field.size() != f.grid->size()) return;
  const ScalarGrid g = corner_grid(*f.grid, f.field);
  const double span = style_.field_scale.hi - style_.field_scale.lo;
  const bool on_disks = style_.field == FieldDraw::Isolines;
  const double w = std::max(1.0, (on_disks ? 0.12 : 0.06) * s_);
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    if (!on_disks && (k == 0 || k + 1 == levels_.size())) continue;  // the range ends bound the data
    const bool zero = std::abs(levels_[k]) < 1e-12 * span;
    const Color col = on_disks ? (zero ? Color{0, 0, 0, 1} : Color{0.98f, 0.98f, 0.98f, 1})
                               : (zero ? Color{0.15f, 0.15f, 0.15f, 1} : Color{0.35f, 0.35f, 0.35f, 1});
    for (const auto& seg : isoline_segments(g, levels_[k])) {
      if (on_disks) c.line(to_screen(seg.a), to_screen(seg.b), w + 2, {0.1f, 0.1f, 0.1f, 1});  // dark casing
      c.line(to_screen(seg.a), to_screen(seg.b), zero ? 1.6 * w : w, col);
    }
  }
}

void HopperView::draw_chains(Canvas& c, const HopperFrame& f) const {
  const Color ink{0.05f, 0.05f, 0.05f, 0.85f};
  for (const ChainLink& l : f.chains) {
    if (l.i >= f.position.size() || l.j >= f.position.size()) continue;
    // Width grows with the pair's collision count, up to a third of a small-disk diameter.
    const double w = s_ * (0.06 + 0.27 * std::min(1.0, l.weight / style_.chain_max_weight));
    // Across a periodic edge the pair touches through the edge: draw the
    // short link from each disk towards the other's near image (clipped).
    const Vec2 a = f.position[l.i], b = f.position[l.j], d = min_image(scene_, b - a);
    if (!periodic() || norm2(d - (b - a)) == 0) {
      c.line(to_screen(a), to_screen(b), std::max(1.0, w), ink);
    } else {
      c.line(to_screen(a), screen_image(a + d), std::max(1.0, w), ink);
      c.line(to_screen(b), screen_image(b - d), std::max(1.0, w), ink);
    }
  }
}

void HopperView::draw(Canvas& c, const HopperFrame& f) const {
  c.rect(to_screen({0, scene_.height}), to_screen({scene_.width, 0}), {0.93f, 0.93f, 0.93f, 1});
  // A periodic box shows each disk whole: the part past an edge comes back at
  // the other side, and nothing is drawn outside the box.
  if (periodic()) c.clip(to_screen({0, scene_.height}), to_screen({scene_.width, 0}));
  if (style_.field == FieldDraw::Map) {
    draw_field_map(c, f);
  } else {
    const std::size_t n = std::min({f.position.size(), f.radius.size(), f.disk_value.size()});
    const double edge = std::max(0.8, 0.07 * s_);
    const double w = scene_.width, h = scene_.height;
    for (std::size_t i = 0; i < n; ++i) {
      const Color col = to_color((*disk_map_)(style_.disks.position(f.disk_value[i])));
      const Vec2 p = f.position[i];
      const double r = f.radius[i];
      c.circle_with_edge(to_screen(p), s_ * r, edge, col);
      if (!periodic()) continue;
      // The periodic images (shifts by ±W, ±H) a disk reaching past an edge also needs.
      double sx = 0, sy = 0;
      if (scene_.periodic_x) sx = p.x < r ? w : (p.x > w - r ? -w : 0);
      if (scene_.periodic_y) sy = p.y < r ? h : (p.y > h - r ? -h : 0);
      if (sx != 0) c.circle_with_edge(screen_image(p + Vec2{sx, 0}), s_ * r, edge, col);
      if (sy != 0) c.circle_with_edge(screen_image(p + Vec2{0, sy}), s_ * r, edge, col);
      if (sx != 0 && sy != 0) c.circle_with_edge(screen_image(p + Vec2{sx, sy}), s_ * r, edge, col);
    }
    if (style_.field == FieldDraw::Isolines) draw_isolines(c, f);
    if (style_.chains) draw_chains(c, f);
  }
  if (periodic()) c.unclip();
  draw_container(c);
}

}  // namespace hopperflow::render
