#pragma once
// HopperView — draws one movie frame of a hopper run: the container (side
// walls, base with its opening, lid), the disks as antialiased circles at
// their radii coloured by a per-disk value (collision frequency) on a fixed
// range, optionally a semi-transparent filled-contour + isoline overlay of a
// box field and the network of frequent-collider chains, a labelled colorbar
// per colour scale, the scene name and the simulation time. The tall hopper
// is fitted into the frame preserving its aspect ratio. It only draws what it
// is given; reading run files is the caller's business.
//
//   render::GlContext gl(1920, 1080);
//   render::HopperView view(gl, scene, {.disk_lo = 0, .disk_hi = 40});
//   render::HopperFrame f{.time = 612.5, .position = pos, .radius = radius, .disk_value = freq};
//   render::Image img;
//   view.render(f, img);
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/field_grid.h"
#include "core/scene.h"
#include "core/vec2.h"
#include "render/draw.h"
#include "render/gl_context.h"

namespace hopperflow::render {

struct HopperViewStyle {
  std::string title;                                   // shown above the time stamp (e.g. scene name)
  std::string disk_colormap = "viridis";
  double disk_lo = 0, disk_hi = 1;                     // colour range of disk_value (fixed for a movie)
  std::string disk_label = "collisions per unit time";
  bool overlay = false;                                // draw HopperFrame::field
  std::string overlay_colormap = "coolwarm";
  double overlay_lo = -1, overlay_hi = 1;
  std::string overlay_label;
  double overlay_alpha = 0.45;                         // opacity of the filled contours
  int overlay_levels = 12;                             // about this many contour levels
  bool chains = false;                                 // draw HopperFrame::chains
  double chain_max_weight = 1;                         // link weight drawn at full width (fixed for a movie)
};

// A segment between the centres of disks i and j, weighted (collision count).
struct ChainLink {
  std::uint32_t i = 0, j = 0;
  double weight = 1;
};

struct HopperFrame {
  double time = 0;
  std::span<const Vec2> position;     // disk centres
  std::span<const double> radius;     // disk radii
  std::span<const double> disk_value; // colour value per disk
  const FieldGrid* grid = nullptr;    // overlay: boxes of `field`
  std::span<const double> field;      // overlay: box values [iy][ix]; NaN = no data
  std::span<const ChainLink> chains;
};

class HopperView {
 public:
  // Throws hopperflow::Error for an unknown colormap or an empty colour range.
  HopperView(GlContext& gl, const SceneDesc& scene, HopperViewStyle style);
  ~HopperView();

  void draw(const HopperFrame& frame);            // onto canvas()
  void render(const HopperFrame& frame, Image& into);
  Canvas& canvas();
  Vec2 to_screen(Vec2 world) const;               // world (y up) -> pixels (y down)
  double scale() const;                           // pixels per unit length

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hopperflow::render
