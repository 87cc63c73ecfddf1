#pragma once
// The last step of a sweep: analyse the finished runs of a plan (`hopper
// analyze` -> DIR/tables, `hopper figures` -> DIR/figures) and write
// DIR/report.md, which says for every item whether it is complete, clogged,
// partial or missing and which commit wrote it (also DIR/tables/provenance.csv).
#include <string>
#include <vector>

#include "sweep/executor.h"
#include "sweep/plan.h"
#include "sweep/run_state.h"

namespace hopperflow::sweep {

struct MergeReport {
  std::vector<ItemStatus> items;  // by plan index
  std::size_t finished = 0;       // complete or clogged
  int analyze_status = -1, figures_status = -1;  // exit statuses; -1 = not run (no finished run)
  bool ok() const { return analyze_status == 0 && figures_status == 0 && finished == items.size(); }
};

MergeReport merge(const Plan& plan, const ExecOptions& opt);

// DIR/report.md's text.
std::string report_text(const Plan& plan, const MergeReport& m);

}  // namespace hopperflow::sweep
