#pragma once
// Where a planned run stands, read from the files themselves (no bookkeeping
// of our own to go stale): the complete run file, its .part, or nothing.
#include <string>

#include "io/run_reader.h"
#include "sweep/plan.h"

namespace hopperflow::sweep {

enum class RunState {
  missing,   // no file yet
  partial,   // only OUT.part (stopped or still running): to be resumed or rerun
  complete,  // OUT is a complete run of exactly this item's scene
  clogged,   // complete, ended by run.stop_when_clogged (left out of the ensembles)
  foreign,   // OUT exists but is damaged or of another scene: rerun (the run writer keeps it until done)
};

const char* state_name(RunState s);

struct ItemStatus {
  RunState state = RunState::missing;
  std::string detail;  // why foreign, how far a .part got
  io::Creator creator; // of a complete run
};

ItemStatus inspect(const Plan& plan, const PlanItem& item);

inline bool finished(RunState s) { return s == RunState::complete || s == RunState::clogged; }

}  // namespace hopperflow::sweep
