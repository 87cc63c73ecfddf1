#pragma once
// The colour ranges of a run: one per colour scale, computed by one rule from
// the whole run (not from the rendered time range), so every movie and every
// snapshot of a run with the same options shows the same colours.
//
// Rule (docs/movies-and-figures.md):
//  * Samples: 200 times evenly spaced over all stored positions of the run.
//  * Disks: collision frequency over the collision window, bulk disks only
//    (centres more than the scene's wall_margin from a side wall: rattlers in
//    the stagnant corners collide ~10x more often than the flowing bulk).
//    Range = 2nd..98th percentile. Scale "auto" is logarithmic when the 98th
//    percentile is more than ten times the 2nd percentile of the nonzero
//    frequencies (then the range starts there); otherwise linear.
//  * Fields: running mean over the field window, boxes of the packed pile
//    (at least half the median disk count of occupied boxes). A field that can
//    take both signs and does (2nd percentile < 0 < 98th, the smaller side at
//    least a fifth of the larger) gets a diverging map symmetric about 0 at
//    the 98th percentile of |value|; every other field a sequential map over
//    its 2nd..98th percentile (v_y, downward in the whole column, is one-signed).
//
//   RunColors c = run_colors(data, {.disk_scale = ColorScaleKind::Auto});
//   c.disks.lo, c.disks.hi, c.disks.log; c.fields[0].scale
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/color_scale.h"
#include "render/movie/movie_data.h"

namespace hopperflow::render {

enum class ColorScaleKind { Auto, Linear, Log };
ColorScaleKind parse_color_scale(const std::string& s);  // auto | linear | log

struct RunColorOptions {
  std::string disk_colormap = "viridis";
  ColorScaleKind disk_scale = ColorScaleKind::Auto;
  std::optional<std::pair<double, double>> disk_range{};               // fixed instead of the rule
  std::map<std::string, std::pair<double, double>> field_range{};      // per field name
  std::string sequential_colormap = "magma";
  std::string diverging_colormap = "coolwarm";
  int samples = 200;
};

struct FieldColors {
  const FieldInfo* field = nullptr;
  ColorScale scale{};
  bool diverging = false;
  bool fixed = false;  // given, not from the rule
};

struct RunColors {
  ColorScale disks{};
  bool disks_fixed = false;
  double chain_max_weight = 1;  // 95th percentile of link weights (chains drawn at full width above it)
  std::vector<FieldColors> fields{};  // one per MovieData::fields()
};

// Throws hopperflow::Error for an unknown colormap, an empty or (log) non-positive
// range, or a field without a disk in any sample.
RunColors run_colors(const MovieData& data, const RunColorOptions& opt);

// "log 3.2 .. 410" style summary for reports and metadata.
std::string describe(const ColorScale& s);

}  // namespace hopperflow::render
