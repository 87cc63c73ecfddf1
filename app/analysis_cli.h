#pragma once
// The analysis options that `hopper analyze` and `hopper figures` share, so
// both commands spell, document and apply them the same way.
//
//   AnalysisCli cli;
//   cli.add_to(cmd);                       // --region-y, --wall-margin, --discard, --max-lag, ...
//   auto options = cli.resolved();         // after parsing
#include <CLI/CLI.hpp>

#include <cmath>
#include <map>
#include <string>

#include <optional>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::app {

struct AnalysisCli {
  std::vector<double> region_y, region_from_top, fit_window;
  std::optional<double> wall_margin, discard, until;
  analysis::AnalysisOptions options;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--region-y", region_y, "Analysis region y0,y1 [d] (default: the run's analysis.region_y)")
        ->delimiter(',')
        ->expected(2);
    cmd->add_option("--region-from-top", region_from_top,
                    "Analysis region as depths d0,d1 [d] below the insertion line y = H (box.height): "
                    "y in [H - d1, H - d0]; the paper's 35,70 is 6.5..41.5 above the base of the paper hopper")
        ->delimiter(',')
        ->expected(2)
        ->excludes("--region-y");
    cmd->add_option("--wall-margin", wall_margin, "Width excluded at each side wall [d] (default: the run's)");
    cmd->add_option("--discard", discard, "Transient dropped before analysis [time] (default: the run's)");
    cmd->add_option("--until", until,
                    "End of the analysed span [time] (default: the run's end): e.g. the first 350 time units "
                    "of a longer run, to compare with shorter runs");
    auto& o = options;
    cmd->add_option("--max-lag", o.max_lag,
                    "Largest autocorrelation lag [time] (default 10, lowered to half a block for short runs)")
        ->each([&o](const std::string&) { o.max_lag_auto = false; });
    cmd->add_option("--beta", o.beta, "Fixed stretched-exponential exponent")->capture_default_str();
    cmd->add_option("--spatial-norm", o.spatial_norm,
                    "Spatial-correlation normalisation: paper (Eq. space: each pair over its starting, lower box's "
                    "variance), paper-downward (starting from the upper box), geometric (sqrt of both boxes' "
                    "variances: symmetric, bounded by 1)")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, analysis::SpatialNorm>{{"paper", analysis::SpatialNorm::start_box},
                                                         {"paper-downward", analysis::SpatialNorm::start_box_downward},
                                                         {"geometric", analysis::SpatialNorm::geometric}},
            CLI::ignore_case))
        ->default_str("paper");
    cmd->add_option("--fixed-a0", o.fixed_a0,
                    "A0 [d] of the fixed-A0 power laws (reported beside those with A0 fitted; the paper's 2.2)")
        ->capture_default_str();
    cmd->add_option("--fit-window", fit_window,
                    "The paper's window for the power laws: v_min,count = the count slowest flows from v_min up "
                    "(default 0.6,5)")
        ->delimiter(',')
        ->expected(2);
    cmd->add_option("--blocks", o.blocks, "Contiguous time blocks for error bars and bootstrap")->capture_default_str();
    cmd->add_option("--bootstrap", o.bootstrap, "Bootstrap resamples of the blocks")->capture_default_str();
    cmd->add_option("--clog-time", o.clog_time,
                    "A run with no exit for this long before its end clogged [time]; it is left out of its ensemble")
        ->capture_default_str();
    cmd->add_flag("--keep-clogged", o.keep_clogged, "Average clogged runs into their ensembles anyway");
  }

  // The options with the region, wall margin and discard overrides applied.
  analysis::AnalysisOptions resolved() const {
    analysis::AnalysisOptions o = options;
    if (region_y.size() == 2) o.region_y0 = region_y[0], o.region_y1 = region_y[1];
    if (region_from_top.size() == 2) o.region_from_top0 = region_from_top[0], o.region_from_top1 = region_from_top[1];
    if (fit_window.size() == 2) o.window_v_min = fit_window[0], o.window_count = static_cast<int>(std::lround(fit_window[1]));
    o.wall_margin = wall_margin;
    o.discard = discard;
    o.until = until;
    return o;
  }
};

}  // namespace hopperflow::app
