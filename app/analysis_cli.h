#pragma once
// The analysis options that `hopper analyze` and `hopper figures` share, so
// both commands spell, document and apply them the same way.
//
//   AnalysisCli cli;
//   cli.add_to(cmd);                       // --region-y, --wall-margin, --discard, --max-lag, ...
//   auto options = cli.resolved();         // after parsing
#include <CLI/CLI.hpp>

#include <optional>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::app {

struct AnalysisCli {
  std::vector<double> region_y;
  std::optional<double> wall_margin, discard;
  analysis::AnalysisOptions options;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--region-y", region_y, "Analysis region y0,y1 [d] (default: the run's analysis.region_y)")
        ->delimiter(',')
        ->expected(2);
    cmd->add_option("--wall-margin", wall_margin, "Width excluded at each side wall [d] (default: the run's)");
    cmd->add_option("--discard", discard, "Transient dropped before analysis [time] (default: the run's)");
    auto& o = options;
    cmd->add_option("--max-lag", o.max_lag,
                    "Largest autocorrelation lag [time] (default 10, lowered to half a block for short runs)")
        ->each([&o](const std::string&) { o.max_lag_auto = false; });
    cmd->add_option("--beta", o.beta, "Fixed stretched-exponential exponent")->capture_default_str();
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
    o.wall_margin = wall_margin;
    o.discard = discard;
    return o;
  }
};

}  // namespace hopperflow::app
