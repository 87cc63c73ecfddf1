#include "render/contour.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/error.h"

namespace hopperflow::render {

namespace {

struct Node {
  Vec2 p;
  double v;
};

// Calls fn(tri) for the four triangles (centre, corner k, corner k+1) of
// every cell whose corners are all finite.
template <class Fn>
void for_each_triangle(const ScalarGrid& g, Fn&& fn) {
  if (g.nx < 2 || g.ny < 2) return;
  if (g.values.size() != static_cast<std::size_t>(g.nx) * g.ny) throw Error("contour: grid has the wrong number of values");
  for (int iy = 0; iy + 1 < g.ny; ++iy)
    for (int ix = 0; ix + 1 < g.nx; ++ix) {
      const Node c[4] = {{g.node(ix, iy), g.at(ix, iy)},
                         {g.node(ix + 1, iy), g.at(ix + 1, iy)},
                         {g.node(ix + 1, iy + 1), g.at(ix + 1, iy + 1)},
                         {g.node(ix, iy + 1), g.at(ix, iy + 1)}};
      if (!std::isfinite(c[0].v) || !std::isfinite(c[1].v) || !std::isfinite(c[2].v) || !std::isfinite(c[3].v)) continue;
      const Node mid{0.25 * (c[0].p + c[1].p + c[2].p + c[3].p), 0.25 * (c[0].v + c[1].v + c[2].v + c[3].v)};
      for (int k = 0; k < 4; ++k) {
        const Node tri[3] = {mid, c[k], c[(k + 1) % 4]};
        fn(tri);
      }
    }
}

// Interpolates in a canonical edge direction so that the two triangles sharing
// an edge compute bit-identical crossing points (isolines() joins on them).
Vec2 crossing(const Node& a, const Node& b, double level) {
  const bool swap = b.p.x < a.p.x || (b.p.x == a.p.x && b.p.y < a.p.y);
  const Node& p = swap ? b : a;
  const Node& q = swap ? a : b;
  if (p.v == level) return p.p;  // exactly on a node: the node itself, from every side
  if (q.v == level) return q.p;
  const double t = (level - p.v) / (q.v - p.v);
  return p.p + t * (q.p - p.p);
}

// Keeps the part of polygon `in` where sign * (v - level) >= 0.
std::vector<Node> clip(const std::vector<Node>& in, double level, double sign) {
  std::vector<Node> out;
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Node& a = in[i];
    const Node& b = in[(i + 1) % n];
    const bool ina = sign * (a.v - level) >= 0, inb = sign * (b.v - level) >= 0;
    if (ina) out.push_back(a);
    if (ina != inb) out.push_back({crossing(a, b, level), level});
  }
  return out;
}

}  // namespace

std::vector<Segment> isoline_segments(const ScalarGrid& grid, double level) {
  std::vector<Segment> out;
  for_each_triangle(grid, [&](const Node (&t)[3]) {
    // A vertex exactly at the level counts as above, so each crossing is found once.
    const bool up[3] = {t[0].v >= level, t[1].v >= level, t[2].v >= level};
    Vec2 pts[2];
    int n = 0;
    for (int e = 0; e < 3; ++e) {
      const Node& a = t[e];
      const Node& b = t[(e + 1) % 3];
      if (up[e] != up[(e + 1) % 3] && n < 2) pts[n++] = crossing(a, b, level);
    }
    // A triangle touching the level only at a node yields a point, not a segment.
    if (n == 2 && !(pts[0] == pts[1])) out.push_back({pts[0], pts[1]});
  });
  return out;
}

std::vector<std::vector<Vec2>> isolines(const ScalarGrid& grid, double level) {
  const auto segs = isoline_segments(grid, level);
  // Join segments sharing end points (crossings on shared edges are bit-identical).
  auto key = [](Vec2 p) { return std::pair<double, double>(p.x, p.y); };
  std::multimap<std::pair<double, double>, std::size_t> at;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    at.insert({key(segs[i].a), i});
    at.insert({key(segs[i].b), i});
  }
  std::vector<bool> used(segs.size(), false);
  auto take_next = [&](Vec2 end) -> std::pair<bool, Vec2> {
    auto [lo, hi] = at.equal_range(key(end));
    for (auto it = lo; it != hi; ++it) {
      const std::size_t j = it->second;
      if (used[j]) continue;
      used[j] = true;
      return {true, key(segs[j].a) == key(end) ? segs[j].b : segs[j].a};
    }
    return {false, end};
  };
  std::vector<std::vector<Vec2>> lines;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    std::vector<Vec2> fwd{segs[i].a, segs[i].b};
    for (auto [ok, p] = take_next(fwd.back()); ok; std::tie(ok, p) = take_next(fwd.back())) fwd.push_back(p);
    std::vector<Vec2> back;
    for (auto [ok, p] = take_next(fwd.front()); ok; std::tie(ok, p) = take_next(back.empty() ? fwd.front() : back.back()))
      back.push_back(p);
    std::reverse(back.begin(), back.end());
    back.insert(back.end(), fwd.begin(), fwd.end());
    lines.push_back(std::move(back));
  }
  return lines;
}

Bands filled_bands(const ScalarGrid& grid, std::span<const double> levels) {
  for (std::size_t i = 1; i < levels.size(); ++i)
    if (!(levels[i] > levels[i - 1])) throw Error("contour: levels must be strictly increasing");
  Bands out;
  const int nb = static_cast<int>(levels.size()) + 1;
  for_each_triangle(grid, [&](const Node (&t)[3]) {
    const double vmin = std::min({t[0].v, t[1].v, t[2].v}), vmax = std::max({t[0].v, t[1].v, t[2].v});
    const int b0 = static_cast<int>(std::upper_bound(levels.begin(), levels.end(), vmin) - levels.begin());
    const int b1 = static_cast<int>(std::upper_bound(levels.begin(), levels.end(), vmax) - levels.begin());
    for (int b = b0; b <= std::min(b1, nb - 1); ++b) {
      std::vector<Node> poly(t, t + 3);
      if (b > 0) poly = clip(poly, levels[b - 1], +1);
      if (b < nb - 1 && poly.size() >= 3) poly = clip(poly, levels[b], -1);
      for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
        out.vertices.push_back(poly[0].p);
        out.vertices.push_back(poly[k].p);
        out.vertices.push_back(poly[k + 1].p);
        out.band.push_back(b);
      }
    }
  });
  return out;
}

std::vector<double> nice_levels(double lo, double hi, int count) {
  if (!(hi > lo) || count < 1) return {lo};
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw * (1 - 1e-9)) {
      step = m * mag;
      break;
    }
  std::vector<double> out;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return out;
}

}  // namespace hopperflow::render
