#pragma once
// engine::Boundary — the container a Simulation runs in: the side walls, the
// base (two flat floor segments around the outlet, or two funnel walls), the
// outlet with its two opening corners, the lid, and the periodic directions.
// For every wall it holds the three rules the event loop needs: which
// neighbour boxes can reach it (near), the first contact of a free-flight
// trajectory (predict_walls, predict_corners) and the collision rule
// (collide: snap to exact contact, bounce with the wall's ContactLaw).
// A new wall shape is one more WallId with a case in each of those, here,
// plus its description in core/ (as core/funnel.h describes the funnel).
//
//   Boundary b(scene);
//   box.near = b.near(p, h, r + margin);                  // at every list rebuild
//   b.predict_walls(p, v, g, r, box.near, best, consider);  // in every prediction
//   b.collide(kLeft, r, p, v);                             // at the wall event
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <emmintrin.h>

#include "core/funnel.h"
#include "core/scene.h"
#include "core/vec2.h"
#include "engine/collision_rules.h"
#include "engine/event.h"
#include "engine/predictors.h"
#include "engine/rng.h"

namespace hopperflow::engine {

enum WallId : std::uint8_t { kLeft, kRight, kFloor, kLid, kFunnel0, kFunnel1 };
// Which walls and opening corners a disk anywhere in its neighbour box can reach.
enum NearBits : std::uint8_t {
  kNearLeft = 1, kNearRight = 2, kNearFloor = 4, kNearLid = 8, kNearCorner0 = 16, kNearCorner1 = 32,
  kNearFunnel0 = 64, kNearFunnel1 = 128
};

// max(x, 0) as one maxsd: std::max compiled to a data-dependent branch here.
inline double positive_part(double x) { return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd())); }

class Boundary {
 public:
  Boundary() = default;
  // For a scene that passed scene::validate (e.g. a funnel has side walls).
  explicit Boundary(const SceneDesc& s);

  bool periodic_x() const { return px_; }
  bool periodic_y() const { return py_; }

  // Into [0, L) along a periodic direction; positions are never more than
  // one period outside, so one conditional shift suffices.
  double wrap_x(double x) const {
    if (!px_) return x;
    return x >= width_ ? x - width_ : (x < 0 ? x + width_ : x);
  }
  double wrap_y(double y) const {
    if (!py_) return y;
    return y >= height_ ? y - height_ : (y < 0 ? y + height_ : y);
  }
  Vec2 min_image(Vec2 d) const {
    if (px_) {
      if (d.x > 0.5 * width_) d.x -= width_;
      else if (d.x < -0.5 * width_) d.x += width_;
    }
    if (py_) {
      if (d.y > 0.5 * height_) d.y -= height_;
      else if (d.y < -0.5 * height_) d.y += height_;
    }
    return d;
  }
  bool in_opening(double x) const {
    x = wrap_x(x);
    return x > open_lo_ && x < open_hi_;
  }

  // NearBits of the walls and corners that a disk whose centre is anywhere
  // in the square of half-width h around p can reach (reach: radius + slack).
  std::uint8_t near(Vec2 p, double h, double reach) const;

  // The walls, floor, outlet and lid in `near`, for a disk of radius r at p
  // with velocity v and acceleration g: calls consider(t, kind, wall) for
  // each contact that can beat `best` (which consider lowers). always_inline:
  // it runs in every prediction, and GCC stopped inlining it (docs/performance.md).
  template <class Consider>
  [[gnu::always_inline]] void predict_walls(Vec2 p, Vec2 v, Vec2 g, double r, std::uint8_t near, const double& best,
                     Consider&& consider) const {
    if (near & kNearLeft) consider(first_downward_crossing(p.x - r, v.x, g.x), Kind::Wall, kLeft);
    if (near & kNearRight) consider(first_downward_crossing(width_ - r - p.x, -v.x, -g.x), Kind::Wall, kRight);
    if (near & kNearFloor) {
      const double t_floor = first_downward_crossing(p.y - r, v.y, g.y);
      if (!hopper_) {
        consider(t_floor, Kind::Wall, kFloor);
      } else {
        if (t_floor < best && !funnel_ && !in_opening(p.x + (v.x + 0.5 * g.x * t_floor) * t_floor))
          consider(t_floor, Kind::Wall, kFloor);
        const double t_out = first_downward_crossing(p.y, v.y, g.y);
        if (t_out < best && in_opening(p.x + (v.x + 0.5 * g.x * t_out) * t_out)) consider(t_out, Kind::Outlet, 0);
      }
    }
    if (near & kNearLid) consider(first_downward_crossing(height_ - r - p.y, -v.y, -g.y), Kind::Wall, kLid);
    // Funnel walls: the gap to the wall's line is a quadratic in time; a
    // contact counts only on the segment's side of the opening corner (past
    // it, the corner point is what the disk can hit).
    if (near & (kNearFunnel0 | kNearFunnel1)) {  // one test on a flat base's path
      for (int c = 0; c < 2; ++c) {
        if (!(near & (c == 0 ? kNearFunnel0 : kNearFunnel1))) continue;
        const FunnelWall& w = funnel_wall_[c];
        const double t = first_downward_crossing(dot(w.normal, p - w.corner) - r, dot(w.normal, v),
                                                 w.normal.x * g.x + w.normal.y * g.y);
        if (t < best && dot(w.along, p + t * v + (0.5 * t * t) * g - w.corner) >= 0.0)
          consider(t, Kind::Wall, static_cast<std::uint8_t>(kFunnel0 + c));
      }
    }
  }

  // The opening corners in `near`: a quartic, solved only on the window up
  // to `best` (the earliest event found so far).
  template <class Consider>
  void predict_corners(Vec2 p, Vec2 v, Vec2 g, double r, std::uint8_t near, const double& best,
                       Consider&& consider) const {
    for (int c = 0; c < 2; ++c) {
      if (!(near & (c == 0 ? kNearCorner0 : kNearCorner1))) continue;
      const Vec2 rel = min_image(p - corner_[c]);
      const double window = std::min(best, 1e6);
      consider(corner_time(rel, v, g, r, window), Kind::Corner, static_cast<std::uint8_t>(c));
    }
  }

  // A disk of radius r touching wall `wall` at p with velocity v: p snapped
  // to exact contact (removes round-off overlap), v bounced.
  void collide(std::uint8_t wall, double r, Vec2& p, Vec2& v) const {
    switch (wall) {
      case kLeft:
        p.x = r;
        collide_wall(v, {1, 0}, wall_law_);
        break;
      case kRight:
        p.x = width_ - r;
        collide_wall(v, {-1, 0}, wall_law_);
        break;
      case kFloor:
        p.y = r;
        collide_wall(v, {0, 1}, wall_law_);
        break;
      case kFunnel0:
      case kFunnel1: {
        const FunnelWall& w = funnel_wall_[wall - kFunnel0];
        p += (r - dot(w.normal, p - w.corner)) * w.normal;
        collide_wall(v, w.normal, wall_law_);
        break;
      }
      default:
        p.y = height_ - r;
        collide_wall(v, {0, -1}, lid_law_);
        break;
    }
  }
  // The same for opening corner c: moved from where it is, not wrapped, so
  // that a periodic trajectory keeps its period.
  void collide_corner(int c, double r, Vec2& p, Vec2& v) const {
    const Vec2 rel = min_image(p - corner_[c]);
    const double dist = norm(rel);
    const Vec2 n = dist > 0 ? (1.0 / dist) * rel : Vec2{0, 1};
    p = p + (r * n - rel);
    collide_wall(v, n, wall_law_);
  }
  // An outlet crossing that is reflected (hopper.reflect_probability): back
  // from y = 0 under the wall's rule.
  void reflect_at_outlet(Vec2& p, Vec2& v) const {
    p.y = 0.0;
    collide_wall(v, {0, 1}, wall_law_);
  }
  // Where a disk of radius r that left through the outlet tries to re-enter:
  // just under the insertion line (hopper.insert_height, default the top), at
  // a random x across the box.
  Vec2 reinsertion_point(Rng& rng, double r) const {
    const double y = insert_height_ - r;
    const double x = px_ ? rng.uniform(0.0, width_) : rng.uniform(r, width_ - r);
    return {x, y};
  }

  // Largest overlap of a disk of radius r at p with the walls and corners
  // (<= 0: none).
  double overlap(Vec2 p, double r) const;

 private:
  // The walls' positions: x = 0 and width_ (side walls), y = 0 (base) and
  // height_ (lid); read by every wall prediction.
  double width_ = 0, height_ = 0;
  double insert_height_ = 0;  // the line under which re-inserted disks enter
  bool px_ = false, py_ = false, lid_ = false, hopper_ = false;
  double open_lo_ = 0, open_hi_ = 0;  // centre x range of the outlet
  Vec2 corner_[2];
  bool funnel_ = false;  // inclined base walls instead of the flat floor segments
  FunnelWall funnel_wall_[2];
  ContactLaw wall_law_, lid_law_;
};

}  // namespace hopperflow::engine
