#pragma once
// The numbers beside a movie: one row per frame of what its panels showed
// (time, outflow, flow speed, the accumulated λ(v_y), λ(σ_yy), τ_0.1(σ_xy),
// v_flow and flux with their errors), and the colour ranges of the run, as
// CSV (one header line of column names with units, '#' comment lines for
// the ranges) and JSON (the same plus the options).
//
//   PanelTable t{.scene = "demo", .run = "run.h5", .colors = colors};
//   t.rows.push_back({.time = 31.0, ...});
//   write_panel_table(t, "flow.panels.csv", "flow.panels.json");
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "analysis/results.h"
#include "render/movie/run_colors.h"

namespace hopperflow::render {

struct PanelRow {
  double time = 0;                // movie time
  double shown_time = 0;          // time of the stored positions shown
  double outflow = 0, v_flow_now = 0;  // time-series values at `time` (trailing means)
  double live_t_end = 0;          // the live panels accumulate windows up to here
  std::int64_t live_frames = 0;
  analysis::Value flux{}, v_flow{}, lambda_vy{}, lambda_syy{}, tau_sxy{};
};

struct PanelTable {
  std::string scene{}, run{};
  RunColors colors{};
  double collision_window = 0, field_window = 0, series_smooth = 1, discard = 0, beta = 0.55;
  std::vector<std::pair<std::string, std::string>> options{};  // name, value as given
  std::vector<PanelRow> rows{};
};

// Both files written atomically (temporary + rename). Throws hopperflow::Error naming the path.
void write_panel_table(const PanelTable& table, const std::filesystem::path& csv, const std::filesystem::path& json);

}  // namespace hopperflow::render
