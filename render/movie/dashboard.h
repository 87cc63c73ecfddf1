#pragma once
// Dashboard — draws one movie frame from a DashboardLayout: the header, the
// hopper panels (disks coloured by collision frequency with the chains, and
// field maps, each with its own colorbar), and the live plot panels drawn
// with the project's plotting code (render/plot) in the figures' style:
// spatial correlations of v_y and σ_yy along y with their stretched-
// exponential fits and λ ± error, the σ_xy autocorrelation, and time series
// of the outflow and the flow speed with their current values.
//
//   Dashboard board(gl, scene, config);          // config: layout spec, styles, plot limits
//   board.render({.time = t, .disks = frame, .fields = {vy}, .live = &state, .series = &ts}, img);
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/gl_context.h"
#include "render/hopper_view.h"
#include "render/movie/dashboard_layout.h"
#include "render/movie/live_analysis.h"
#include "render/plot/figure.h"

namespace hopperflow::render {

struct DashboardConfig {
  DashboardSpec spec{};
  std::vector<HopperViewStyle> views{};  // one per spec.hoppers entry
  // Fixed plot limits, so that panels do not jump between frames.
  double max_separation = 10;          // spatial correlation x axis [d]
  double max_lag = 5;                  // autocorrelation x axis [time]
  double t_first = 0, t_last = 1;      // time-series x axis
  double outflow_max = 1, v_flow_max = 1;
  double discard = 0;                  // analysis starts here (marked in the time series)
  double beta = 0.55;
};

struct DashboardFrame {
  double time = 0;
  HopperFrame disks{};                      // positions, radii, disk values, chains
  std::vector<std::vector<double>> fields{};  // per hopper panel after the first: box values (field maps)
  std::vector<double> overlay{};            // isolines over the disks (first panel), if its style asks
  const LiveState* live = nullptr;
  const TimeSeries* series = nullptr;
};

class Dashboard {
 public:
  // Throws hopperflow::Error for an unknown colormap or empty range.
  Dashboard(GlContext& gl, const SceneDesc& scene, DashboardConfig config);
  ~Dashboard();
  void render(const DashboardFrame& frame, Image& into);
  // A frame whose hopper panels each show their own run (comparison movies):
  // panel k draws frame_of(k) with the caption caption_of(k).
  void render_panels(double time, const std::function<HopperFrame(std::size_t)>& frame_of,
                     const std::function<std::string(std::size_t)>& caption_of, Image& into);
  const DashboardLayout& layout() const;
  // The plot figures the frame's live panels show, and the layout of one in
  // plot cell k (nullopt: it does not fit and is left out).
  std::vector<plot::Figure> plot_figures(const DashboardFrame& frame) const;
  std::optional<plot::FigureLayout> plot_layout(const plot::Figure& fig, std::size_t k);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hopperflow::render
