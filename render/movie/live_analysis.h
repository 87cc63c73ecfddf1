#pragma once
// LiveAnalysis — the analysis of `hopper analyze` accumulated up to a time:
// at time t, the spatial correlations of v_y and σ_yy along y with their
// stretched-exponential fits, the σ_xy autocorrelation with τ_0.1, v_flow and
// the outlet flux, all over the frames from the transient's end (analysis
// discard) up to t — computed with the same functions, region, blocks and
// bootstrap as analysis::analyze_run, so at the end of the run they are the
// analysis of the run. Plus time series of outflow and flow speed for plots.
//
//   LiveAnalysis live(run, {});                 // analysis options as for `hopper analyze`
//   const LiveState& s = live.at(42.0);         // state of the windows ending by t = 42
//   if (s.ready) fmt::print("λ(v_y) = {}\n", s.vy.fixed_beta.lambda.value);
#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

#include "analysis/results.h"
#include "io/run_reader.h"

namespace hopperflow::render {

struct LiveState {
  bool ready = false;          // enough frames after the discard for the analysis
  std::int64_t frames = 0;     // analysed frames
  double t_begin = 0, t_end = 0;
  analysis::SpatialCorrelation vy, syy;  // along y
  analysis::Autocorrelation sxy;
  analysis::Value v_flow, flux;
};

struct TimeSeries {
  std::vector<double> t;          // window ends
  std::vector<double> outflow;    // disks leaving per unit time, trailing mean over `smooth`
  std::vector<double> v_flow;     // -(region box mean of v_y), trailing mean over `smooth`
  double smooth = 5.0;
};

class LiveAnalysis {
 public:
  // Reads the region series of v_y, σ_yy, σ_xy of the whole run. Throws
  // hopperflow::Error (from analysis::make_region) for a bad region.
  LiveAnalysis(const io::RunReader& run, const analysis::AnalysisOptions& opt);

  // The analysis of all frames after the discard whose windows end by t.
  // The last result is cached: a movie asks for the same state many times.
  const LiveState& at(double t);
  // The analysis of the first `used` frames after the discard.
  LiveState compute(std::int64_t used) const;
  std::int64_t used_at(double t) const;

  // v_flow over the frames after the discard whose windows end by t (cheap:
  // no correlations); NaN before the first such frame.
  double v_flow_mean(double t) const;

  const TimeSeries& series() const { return series_; }
  double discard_time() const { return t_discard_; }
  double max_lag_time() const;    // largest lag of the autocorrelation panel at the end of the run
  double max_separation() const;  // largest separation along y
  const analysis::Region& region() const { return region_; }
  const analysis::AnalysisOptions& options() const { return opt_; }

 private:
  const io::RunReader& run_;
  analysis::AnalysisOptions opt_;
  analysis::Region region_;
  double tau_ = 0, t_discard_ = 0;
  std::int64_t f0_ = 0, total_ = 0;
  std::array<Eigen::MatrixXd, 3> series_q_;  // vy, syy, sxy: frames after discard x region boxes
  std::vector<double> exits_;                // cumulative exits at the end of each window
  std::vector<double> vflow_cum_;            // prefix sums of -(region mean of v_y) over frames after discard
  TimeSeries series_;
  LiveState cached_;
  std::int64_t cached_used_ = -1;
};

}  // namespace hopperflow::render
