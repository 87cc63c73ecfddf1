#pragma once
// HopperView — draws the hopper of one movie frame into a rectangle of a
// Canvas: the container (side walls, base with its opening or funnel, lid)
// fitted into the rectangle with its aspect ratio kept, and then either the
// disks as antialiased circles at their radii coloured by a per-disk value
// (collision frequency) with optional isolines of a box field and the network
// of frequent-collider chains on top, or the box field alone as opaque filled
// contour bands (a field map: no colour is ever blended with another).
// Colorbars, titles and time stamps are the caller's (render/movie/dashboard.h).
// It only draws what it is given; reading run files is the caller's business.
//
//   render::GlContext gl(1920, 1080);
//   render::Canvas canvas(gl);
//   render::HopperView view(scene, {.disks = {.colormap = "viridis", .lo = 1, .hi = 300, .log = true}});
//   view.place({40, 60}, {400, 1000});           // top-left and size of the box it may use, px
//   canvas.clear({1, 1, 1, 1});
//   view.draw(canvas, {.time = 612.5, .position = pos, .radius = radius, .disk_value = freq});
//   render::Image img = canvas.read();
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/field_grid.h"
#include "core/scene.h"
#include "core/vec2.h"
#include "render/color_scale.h"
#include "render/contour.h"
#include "render/draw.h"

namespace hopperflow::render {

enum class FieldDraw {
  None,      // disks only
  Isolines,  // disks, then isolines of the field on top (grey; the zero level darker)
  Map,       // the field as opaque filled bands, no disks
};

struct HopperViewStyle {
  ColorScale disks{};                // colour of HopperFrame::disk_value (fixed for a run)
  FieldDraw field = FieldDraw::None; // how HopperFrame::field is drawn
  ColorScale field_scale{.colormap = "coolwarm", .lo = -1, .hi = 1};
  std::vector<double> field_levels{};  // band edges / isoline levels; empty: field_scale.band_edges(12)
  bool chains = false;               // draw HopperFrame::chains (not on a field map)
  double chain_max_weight = 1;       // link weight drawn at full width (fixed for a run)
};

// A segment between the centres of disks i and j, weighted (collision count).
struct ChainLink {
  std::uint32_t i = 0, j = 0;
  double weight = 1;
};

struct HopperFrame {
  double time = 0;
  std::span<const Vec2> position{};   // disk centres
  std::span<const double> radius{};   // disk radii
  std::span<const double> disk_value{};  // colour value per disk
  const FieldGrid* grid = nullptr;    // boxes of `field`
  std::span<const double> field{};    // box values [iy][ix]; NaN = no data
  std::span<const ChainLink> chains{};
};

class HopperView {
 public:
  // Throws hopperflow::Error for an unknown colormap or an empty colour range.
  HopperView(const SceneDesc& scene, HopperViewStyle style);

  // The hopper is fitted into the box (top-left corner, size; px, y down),
  // centred, keeping its aspect ratio.
  void place(Vec2 top_left, Vec2 size);
  void draw(Canvas& canvas, const HopperFrame& frame) const;

  Vec2 to_screen(Vec2 world) const;   // world (y up) -> pixels (y down)
  double scale() const;               // pixels per unit length
  Vec2 top_left() const;              // of the hopper rectangle, px
  Vec2 size() const;                  // of the hopper rectangle, px
  const std::vector<double>& levels() const { return levels_; }
  const HopperViewStyle& style() const { return style_; }

 private:
  void draw_container(Canvas& c) const;
  void draw_field_map(Canvas& c, const HopperFrame& f) const;
  void draw_isolines(Canvas& c, const HopperFrame& f) const;
  void draw_chains(Canvas& c, const HopperFrame& f) const;
  Vec2 screen_image(Vec2 w) const { return {ox_ + s_ * w.x, oy_ - s_ * w.y}; }
  bool periodic() const { return scene_.periodic_x || scene_.periodic_y; }

  SceneDesc scene_;
  HopperViewStyle style_;
  const Colormap* disk_map_;
  std::vector<double> levels_;
  std::vector<Color> band_color_;
  double s_ = 1, ox_ = 0, oy_ = 0;  // world -> screen: x' = ox + s x, y' = oy - s y
};

// Node values at the corners of the boxes: the mean of the finite values of
// the (up to four) boxes sharing each corner, so contours cover the whole
// hopper, not only the span of box centres.
ScalarGrid corner_grid(const FieldGrid& g, std::span<const double> box);

}  // namespace hopperflow::render
