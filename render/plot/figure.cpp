#include "render/plot/figure.h"

#include <array>

namespace hopperflow::render::plot {

Color palette(int i) {
  // Okabe–Ito (colour-blind safe) without its yellow, which is too light on white.
  static constexpr std::array<std::array<float, 3>, 7> kColors = {{{0.000f, 0.447f, 0.698f},
                                                                   {0.902f, 0.624f, 0.000f},
                                                                   {0.000f, 0.620f, 0.451f},
                                                                   {0.835f, 0.369f, 0.000f},
                                                                   {0.337f, 0.706f, 0.914f},
                                                                   {0.800f, 0.475f, 0.655f},
                                                                   {0.000f, 0.000f, 0.000f}}};
  const auto& c = kColors[static_cast<std::size_t>(((i % 7) + 7) % 7)];
  return {c[0], c[1], c[2], 1.0f};
}

Style line_style(int i) { return {palette(i), Line::Solid, Marker::None, true}; }

Style marker_style(int i, bool with_line) {
  static constexpr Marker kMarkers[] = {Marker::Circle, Marker::Square, Marker::TriangleUp, Marker::Diamond,
                                        Marker::TriangleDown};
  return {palette(i), with_line ? Line::Solid : Line::None, kMarkers[((i % 5) + 5) % 5], true};
}

}  // namespace hopperflow::render::plot
