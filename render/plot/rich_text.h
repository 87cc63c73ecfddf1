#pragma once
// Rich text for plot labels: a tiny TeX-like markup for sub- and superscripts.
// "σ_{yy}" and "v_y" subscript, "10^{-3}" and "y^2" superscript; "\_" and "\^"
// are literal characters. Greek letters, ⟨⟩, − and ₀ are plain UTF-8.
#include <string>
#include <string_view>
#include <vector>

namespace hopperflow::render::plot {

struct TextRun {
  std::string text;  // UTF-8
  int level = 0;     // 0 baseline, +1 superscript, -1 subscript
  friend bool operator==(const TextRun&, const TextRun&) = default;
};

// Splits markup into runs of constant level; a bare _ or ^ applies to the
// next code point only.
//
//   parse_rich_text("σ_{yy}") == {{"σ", 0}, {"yy", -1}}
std::vector<TextRun> parse_rich_text(std::string_view markup);

// The markup with the markers removed ("σ_{yy}" -> "σyy"), for CSV headers and logs.
std::string plain_text(std::string_view markup);

// Plain text as markup that shows it literally ("A4.5_seed1" -> "A4.5\_seed1"), for file names in labels.
std::string escape_rich_text(std::string_view plain);

// Size and vertical offset of a run relative to the base font size, in ems.
inline double run_scale(int level) { return level == 0 ? 1.0 : 0.7; }
// Upward baseline shift of a run, in ems of the base font.
inline double run_rise(int level) { return level > 0 ? 0.38 : level < 0 ? -0.18 : 0.0; }

// Number of bytes of the UTF-8 code point starting at s[i] (1 for invalid bytes).
std::size_t utf8_length(std::string_view s, std::size_t i);

}  // namespace hopperflow::render::plot
