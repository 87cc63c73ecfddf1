#include "engine/boundary.h"

namespace hopperflow::engine {

Boundary::Boundary(const SceneDesc& s)
    : width_(s.width),
      height_(s.height),
      insert_height_(s.insert_height > 0 ? s.insert_height : s.height),
      px_(s.periodic_x),
      py_(s.periodic_y),
      lid_(s.lid && !s.periodic_y),
      hopper_(s.has_outlet()),
      funnel_(has_funnel(s)) {
  // A funnel needs side walls; scene::validate, which the engine applies first, refuses one without.
  // Floor contact under gravity: keep a minimal bounce (0.1 u_cut) so resting
  // disks cost a bounded number of events (see collision_rules.h).
  const double min_speed = s.u_cut > 0 ? 0.1 * s.u_cut : 1e-6;
  wall_law_ = {s.wall_normal_given ? s.wall_normal : s.restitution, s.u_cut, s.wall_tangential, min_speed};
  lid_law_ = {1.0, 0.0, 1.0, min_speed};
  if (hopper_) {
    open_lo_ = 0.5 * (width_ - s.opening);
    open_hi_ = 0.5 * (width_ + s.opening);
    corner_[0] = {open_lo_, 0.0};
    corner_[1] = {open_hi_, 0.0};
  }
  if (funnel_) {
    const auto walls = funnel_walls(s);
    funnel_wall_[0] = walls[0];
    funnel_wall_[1] = walls[1];
  }
}

std::uint8_t Boundary::near(Vec2 p, double h, double reach) const {
  std::uint8_t bits = 0;
  if (!px_) {
    if (p.x - h <= reach) bits |= kNearLeft;
    if (p.x + h >= width_ - reach) bits |= kNearRight;
  }
  if (!py_) {
    if (p.y - h <= reach) bits |= kNearFloor;
    if (lid_ && p.y + h >= height_ - reach) bits |= kNearLid;
  }
  if (funnel_)
    for (int c = 0; c < 2; ++c) {
      // The lowest point of the box relative to the wall's line.
      const FunnelWall& w = funnel_wall_[c];
      if (dot(w.normal, p - w.corner) - h * (std::abs(w.normal.x) + std::abs(w.normal.y)) <= reach)
        bits |= c == 0 ? kNearFunnel0 : kNearFunnel1;
    }
  if (hopper_)
    for (int c = 0; c < 2; ++c) {
      const Vec2 rel = min_image(p - corner_[c]);
      const double gx = positive_part(std::abs(rel.x) - h), gy = positive_part(std::abs(rel.y) - h);
      if (gx * gx + gy * gy <= reach * reach) bits |= c == 0 ? kNearCorner0 : kNearCorner1;
    }
  return bits;
}

double Boundary::overlap(Vec2 p, double r) const {
  double worst = -kNever;
  if (!px_) worst = std::max({worst, r - p.x, p.x - (width_ - r)});
  if (lid_) worst = std::max(worst, p.y - (height_ - r));
  if (!py_ && (!hopper_ || !in_opening(p.x))) worst = std::max(worst, r - p.y);
  if (hopper_)
    for (const Vec2& c : corner_) worst = std::max(worst, r - norm(min_image(p - c)));
  return worst;
}

}  // namespace hopperflow::engine
