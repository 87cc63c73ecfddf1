#pragma once
// Event-time predictors: free functions that say when a moving disk first
// touches something. All times are relative ("from now"), +infinity means
// "never" (within the window asked about). Rules shared by all of them:
//   - a contact is predicted only while approaching (never for a receding pair);
//   - a pair already touching or overlapping by round-off and approaching
//     collides now (t = 0), so round-off can never let disks pass through.
#include <emmintrin.h>

#include <limits>

#include "core/vec2.h"

namespace hopperflow::engine {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

// Earliest t >= 0 at which h(t) = h0 + v t + a t^2 / 2 reaches 0 while
// decreasing (h is a gap: distance to a wall plane, to a cell boundary, ...).
// If h0 <= 0 (touching/overlapping by round-off) it returns 0 when h is
// already decreasing, else the time at which it starts decreasing again.
//
//   first_downward_crossing(1.0, 0.0, -2.0)   // -> 1.0 (free fall from height 1, g = 2)
[[gnu::always_inline]] inline double first_downward_crossing(double h0, double v, double a);

// The same without acceleration (a == 0): a straight line, no sqrt.
//
//   linear_crossing(2.0, -0.5)   // -> 4.0
inline double linear_crossing(double h0, double v) {
  if (v >= 0.0) return kNever;
  return h0 <= 0.0 ? 0.0 : h0 / -v;
}

// When a point moving at speed v leaves an interval, given its gaps to the
// two ends (lo_gap = x - lo, hi_gap = hi - x): linear_crossing(lo_gap, v)
// or linear_crossing(hi_gap, -v), whichever end v points to, the very same
// double, but without a branch (the sign of v is data-random, and a sign
// branch mispredicts half the time).
//
//   interval_exit_time(1.0, 3.0, 0.5)   // -> 6.0 (leaves at the upper end)
inline double interval_exit_time(double lo_gap, double hi_gap, double v) {
  const __m128d vv = _mm_set_sd(v), zero = _mm_setzero_pd();
  const __m128d down = _mm_cmplt_sd(vv, zero);  // all ones if v < 0
  const __m128d gap = _mm_or_pd(_mm_and_pd(down, _mm_set_sd(lo_gap)), _mm_andnot_pd(down, _mm_set_sd(hi_gap)));
  const __m128d speed = _mm_andnot_pd(_mm_set_sd(-0.0), vv);  // |v|
  const __m128d t = _mm_div_sd(_mm_max_sd(gap, zero), speed);   // a gap <= 0 (round-off) gives 0
  const __m128d moving = _mm_cmpneq_sd(vv, zero);
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(moving, t), _mm_andnot_pd(moving, _mm_set_sd(kNever))));
}

// always_inline: with the wall predictions in engine/boundary.h as more callers
// GCC stopped inlining it into the prediction loop (+6 % instructions per collision).
[[gnu::always_inline]] inline double first_downward_crossing(double h0, double v, double a) {
  if (a == 0.0) return linear_crossing(h0, v);
  if (h0 <= 0.0) {
    // Touching or overlapping by round-off.
    if (v < 0.0) return 0.0;                 // moving in: contact now
    if (v == 0.0) return a < 0.0 ? 0.0 : kNever;
    if (a >= 0.0) return kNever;             // moving away for good
    const double disc = v * v - 2.0 * a * h0;  // <= v^2 since a < 0, h0 <= 0
    if (disc < 0.0) return -v / a;           // apex inside the overlap: turns back there
    return (v + __builtin_sqrt(disc)) / (-a);     // rises, comes back: the larger root
  }
  const double disc = v * v - 2.0 * a * h0;
  if (disc < 0.0) return kNever;  // only for a > 0: turns around before reaching 0
  if (v < 0.0) return 2.0 * h0 / (-v + __builtin_sqrt(disc));  // smaller root, no cancellation
  if (a >= 0.0) return kNever;                            // moving away, pushed away
  return (v + __builtin_sqrt(disc)) / (-a);                    // goes up, falls back
}

// Time until two disks at relative position dr = r_j - r_i, relative velocity
// dv = v_j - v_i (equal accelerations cancel) reach centre distance sigma.
//
//   disk_disk_time({2, 0}, {-1, 0}, 1.0)   // -> 1.0 (head-on)
inline double disk_disk_time(Vec2 dr, Vec2 dv, double sigma) {
  const double b = dot(dr, dv);
  if (b >= 0.0) return kNever;  // receding or sliding past: never a collision
  const double v2 = norm2(dv);
  const double c = norm2(dr) - sigma * sigma;
  const double disc = b * b - v2 * c;
  if (disc < 0.0) return kNever;  // misses
  if (c <= 0.0) return 0.0;       // touching/overlapping by round-off and approaching
  return c / (-b + __builtin_sqrt(disc));  // smaller root, cancellation-free form
}

// Roots of a polynomial sum_k c[k] t^k (degree <= 4): the first t in [0, t_max]
// at which f reaches <= 0 while decreasing (f is a squared-distance gap).
// Robust against near-tangent contacts: the interval is split at the real
// roots of f' (found recursively the same way), so every local minimum is
// evaluated and a dip below zero between two samples cannot be missed.
//
//   double c[3] = {1, 0, -1};             // f = 1 - t^2
//   first_contact_polynomial(c, 2, 10.0)  // -> 1.0
double first_contact_polynomial(const double* c, int degree, double t_max);

// Time until a disk of radius r at relative position d = centre - point,
// velocity v and acceleration g first touches a fixed point (the hopper's
// opening corners): |d + v t + g t^2/2|^2 = r^2, a quartic, solved on [0, t_max].
//
//   corner_time({0, 2}, {0, -1}, {0, 0}, 1.0, 10.0)   // -> 1.0
double corner_time(Vec2 d, Vec2 v, Vec2 g, double r, double t_max);

}  // namespace hopperflow::engine
