#include "render/colormap.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fmt/core.h>
#include <initializer_list>
#include <numbers>
#include <fmt/ranges.h>

#include "core/error.h"
#include "render/colormap_tables.h"

namespace hopperflow::render {

namespace {

// Anchors of the sequential tables sit at entries 0, 8, ..., 248, 255 of the
// published 256-entry table (plus `extra` entries where a table has a kink
// that 8-entry steps would cut); rebuild all 256 entries by linear
// interpolation between anchors.
struct Extra {
  int index;
  Rgb c;
};
std::vector<Rgb> from_table(const Rgb (&t)[33], std::initializer_list<Extra> extra = {}) {
  std::vector<std::pair<int, Rgb>> anchors;
  for (int k = 0; k < 33; ++k) anchors.push_back({std::min(8 * k, 255), t[k]});
  for (const Extra& e : extra) anchors.push_back({e.index, e.c});
  std::sort(anchors.begin(), anchors.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Rgb> out(256);
  std::size_t k = 0;
  for (int i = 0; i < 256; ++i) {
    while (k + 2 < anchors.size() && anchors[k + 1].first <= i) ++k;
    const auto& [i0, a] = anchors[k];
    const auto& [i1, b] = anchors[k + 1];
    const float f = static_cast<float>(i - i0) / static_cast<float>(i1 - i0);
    out[i] = {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
  }
  return out;
}

// Moreland's diverging "cool to warm" map (K. Moreland, "Diverging Color Maps
// for Scientific Visualization", 2009): interpolation in the Msh polar form of
// CIELAB between blue (59, 76, 192) and red (180, 4, 38) through a neutral
// white point, so lightness falls off equally on both sides of 0.
struct Msh {
  double m, s, h;
};
double to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}
constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;  // D65 white
double lab_f(double t) { return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116; }
double lab_finv(double t) { return t * t * t > 216.0 / 24389 ? t * t * t : (116 * t - 16) / (24389.0 / 27); }
Msh rgb_to_msh(Rgb c) {
  const double r = to_linear(c.r), g = to_linear(c.g), b = to_linear(c.b);
  const double x = 0.4124 * r + 0.3576 * g + 0.1805 * b, y = 0.2126 * r + 0.7152 * g + 0.0722 * b,
               z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
  const double fx = lab_f(x / kXn), fy = lab_f(y / kYn), fz = lab_f(z / kZn);
  const double L = 116 * fy - 16, A = 500 * (fx - fy), B = 200 * (fy - fz);
  const double m = std::sqrt(L * L + A * A + B * B);
  return {m, m > 0 ? std::acos(L / m) : 0, std::atan2(B, A)};
}
Rgb msh_to_rgb(Msh p) {
  const double L = p.m * std::cos(p.s), A = p.m * std::sin(p.s) * std::cos(p.h), B = p.m * std::sin(p.s) * std::sin(p.h);
  const double fy = (L + 16) / 116, fx = fy + A / 500, fz = fy - B / 200;
  const double x = kXn * lab_finv(fx), y = kYn * lab_finv(fy), z = kZn * lab_finv(fz);
  const double r = 3.2406 * x - 1.5372 * y - 0.4986 * z, g = -0.9689 * x + 1.8758 * y + 0.0415 * z,
               b = 0.0557 * x - 0.2040 * y + 1.0570 * z;
  return {static_cast<float>(to_srgb(r)), static_cast<float>(to_srgb(g)), static_cast<float>(to_srgb(b))};
}
double adjust_hue(Msh sat, double m_unsat) {
  if (sat.m >= m_unsat) return sat.h;
  const double spin = sat.s * std::sqrt(m_unsat * m_unsat - sat.m * sat.m) / (sat.m * std::sin(sat.s));
  return sat.h > -std::numbers::pi / 3 ? sat.h + spin : sat.h - spin;
}
Rgb moreland(Rgb c1, Rgb c2, double t) {
  Msh a = rgb_to_msh(c1), b = rgb_to_msh(c2);
  if (a.s > 0.05 && b.s > 0.05 && std::abs(a.h - b.h) > std::numbers::pi / 3) {
    const double mid = std::max({a.m, b.m, 88.0});
    if (t < 0.5) {
      b = {mid, 0, 0};
      t = 2 * t;
    } else {
      a = {mid, 0, 0};
      t = 2 * t - 1;
    }
  }
  if (a.s < 0.05 && b.s > 0.05) a.h = adjust_hue(b, a.m);
  else if (b.s < 0.05 && a.s > 0.05) b.h = adjust_hue(a, b.m);
  return msh_to_rgb({a.m + t * (b.m - a.m), a.s + t * (b.s - a.s), a.h + t * (b.h - a.h)});
}
std::vector<Rgb> coolwarm() {
  const Rgb blue{59 / 255.0f, 76 / 255.0f, 192 / 255.0f}, red{180 / 255.0f, 4 / 255.0f, 38 / 255.0f};
  std::vector<Rgb> out(257);
  for (int i = 0; i <= 256; ++i) out[i] = moreland(blue, red, i / 256.0);
  return out;
}

Rgb hex(unsigned v) { return {((v >> 16) & 0xff) / 255.0f, ((v >> 8) & 0xff) / 255.0f, (v & 0xff) / 255.0f}; }

// ColorBrewer RdBu (11 classes), reversed so that negative values are blue.
std::vector<Rgb> rdbu() {
  const unsigned cols[] = {0x053061, 0x2166ac, 0x4393c3, 0x92c5de, 0xd1e5f0, 0xf7f7f7,
                           0xfddbc7, 0xf4a582, 0xd6604d, 0xb2182b, 0x67001f};
  std::vector<Rgb> out;
  for (unsigned c : cols) out.push_back(hex(c));
  return out;
}

constexpr std::array<std::string_view, 7> kNames = {"viridis", "magma",    "inferno", "plasma",
                                                    "cividis", "coolwarm", "rdbu"};

const std::vector<Colormap>& all() {
  static const std::vector<Colormap> maps = {
      Colormap("viridis", from_table(tables::viridis), false),
      Colormap("magma", from_table(tables::magma), false),
      Colormap("inferno", from_table(tables::inferno), false),
      Colormap("plasma", from_table(tables::plasma), false),
      // cividis: red is clipped at 0 up to entry 22 and turns at 251-252.
      Colormap("cividis",
               from_table(tables::cividis, {{22, {0.0f, 0.193366f, 0.441561f}},
                                            {23, {0.003602f, 0.195911f, 0.441564f}},
                                            {251, {0.992218f, 0.888385f, 0.205468f}},
                                            {252, {0.994847f, 0.892954f, 0.203445f}}}),
               false),
      Colormap("coolwarm", coolwarm(), true),
      Colormap("rdbu", rdbu(), true),
  };
  return maps;
}

std::uint8_t to8(float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

Colormap::Colormap(std::string name, std::vector<Rgb> anchors, bool diverging)
    : name_(std::move(name)), anchors_(std::move(anchors)), diverging_(diverging) {}

Rgb Colormap::operator()(double t) const {
  if (!(t > 0)) t = 0;  // also catches NaN
  if (t > 1) t = 1;
  const double x = t * static_cast<double>(anchors_.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), anchors_.size() - 2);
  const float f = static_cast<float>(x - static_cast<double>(i));
  const Rgb& a = anchors_[i];
  const Rgb& b = anchors_[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

Rgba8 Colormap::rgba8(double v, double lo, double hi) const {
  const double t = hi > lo ? (v - lo) / (hi - lo) : 0.5;
  const Rgb c = (*this)(t);
  return {to8(c.r), to8(c.g), to8(c.b), 255};
}

const Colormap& colormap(std::string_view name) {
  std::string lower(name);
  for (auto& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (const auto& m : all())
    if (m.name() == lower) return m;
  throw Error(fmt::format("unknown colormap '{}' (known: {})", name, fmt::join(kNames, ", ")));
}

std::span<const std::string_view> colormap_names() { return kNames; }

}  // namespace hopperflow::render
