#pragma once
// Collision rules (velocity updates at contact). Model choices (docs/model.md):
//   disk–disk: frictionless; the normal relative velocity is reversed and
//     scaled by the restitution mu, or by 1 if its magnitude is below u_cut;
//     the tangential relative velocity is unchanged; momentum is conserved.
//   walls (side walls, base segments or funnel walls, opening corners, outlet reflection):
//     normal part reversed and scaled by e_w (1 below u_cut), tangential part
//     scaled by mu_wall. Lid: elastic (e = 1, tangential unchanged).
//     The outgoing normal speed is at least `min_normal_speed`, so a disk
//     resting on a floor under gravity keeps a finite bounce period instead of
//     an event storm of ever smaller bounces.
#include "core/vec2.h"

namespace hopperflow::engine {

struct ContactLaw {
  double restitution = 0.8;  // normal restitution above u_cut
  double u_cut = 1e-3;       // below this normal speed the normal part is elastic
  double tangential = 1.0;   // factor on the tangential velocity (walls only)
  double min_normal_speed = 0.0;  // walls: lower bound on the outgoing normal speed
};

// Result of a disk–disk collision: the impulse on j is `along * dr` (on i,
// minus that), dr the centre line the collision was given.
struct PairImpulse {
  double along = 0.0;
  bool elastic = false;  // u_cut made it elastic
};

// Resolves a disk–disk collision in place. dr = r_j - r_i is the line of
// centres, of any length: the rule needs no unit normal, so the collision
// costs one division and no square root on the chain from the popped event to
// the next predictions. With n = dr/|dr| it is
// vn = (vj - vi).n, the elastic test -vn < u_cut, and the normal part of the
// relative velocity scaled by -e, written in dr: q = (vj - vi).dr = vn |dr|.
//
//   Vec2 vi{1, 0}, vj{-1, 0};
//   collide_disks(vi, vj, 1.0, 1.0, {2, 0}, {0.8, 1e-3});   // vi = {-0.8, 0}, vj = {0.8, 0}
inline PairImpulse collide_disks(Vec2& vi, Vec2& vj, double mi, double mj, Vec2 dr, const ContactLaw& law) {
  const double q = dot(vj - vi, dr);  // < 0 when approaching
  if (q >= 0.0) return {};
  const double d2 = norm2(dr);
  const bool elastic = q * q < law.u_cut * law.u_cut * d2;
  const double e = elastic ? 1.0 : law.restitution;
  // Mass shares, off the chain: they depend on the radii only.
  const double inv_m = 1.0 / (mi + mj), share_i = mj * inv_m, share_j = mi * inv_m;
  const double f = -(1.0 + e) * q / d2;  // change of the relative velocity per unit dr
  vi -= (f * share_i) * dr;
  vj += (f * share_j) * dr;
  return {f * share_j * mj, elastic};
}

// Resolves a collision with a wall of inward unit normal n (pointing from the
// wall into the box) in place.
//
//   Vec2 v{1, -2};
//   collide_wall(v, {0, 1}, {0.8, 1e-3, 0.5});   // v = {0.5, 1.6}
inline void collide_wall(Vec2& v, Vec2 n, const ContactLaw& law) {
  const double vn = dot(v, n);
  const Vec2 vt = v - vn * n;
  // vn >= 0 only by round-off (a contact at the apex of a bounce): keep it.
  const double e = -vn < law.u_cut ? 1.0 : law.restitution;
  double out = vn < 0.0 ? -e * vn : vn;
  if (out < law.min_normal_speed) out = law.min_normal_speed;
  v = law.tangential * vt + out * n;
}

}  // namespace hopperflow::engine
