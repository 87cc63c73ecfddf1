#include "sweep/run_state.h"

#include <fmt/core.h>

#include <filesystem>

#include "core/error.h"
#include "scene/scene_values.h"

namespace hopperflow::sweep {
namespace fs = std::filesystem;

const char* state_name(RunState s) {
  switch (s) {
    case RunState::missing: return "missing";
    case RunState::partial: return "partial";
    case RunState::complete: return "complete";
    case RunState::clogged: return "clogged";
    case RunState::foreign: return "foreign";
  }
  return "?";
}

ItemStatus inspect(const Plan& plan, const PlanItem& item) {
  ItemStatus st;
  std::error_code ec;
  if (fs::exists(item.output, ec)) {
    try {
      io::RunReader run(item.output);
      // Every parsed value alike (base scene, opening, seed, duration, ...): a
      // sweep redone with another base scene or funnel does not reuse the file.
      if (!run.status().complete) {
        st.state = RunState::foreign;
        st.detail = "marked incomplete";
      } else if (scene::scene_to_toml(run.scene()) != scene::scene_to_toml(item_scene(plan, item))) {
        st.state = RunState::foreign;
        st.detail = "a run of another scene";
      } else {
        st.state = run.status().clogged() ? RunState::clogged : RunState::complete;
        st.detail = run.status().stop_reason;
        st.creator = run.creator();
      }
    } catch (const Error& e) {
      st.state = RunState::foreign;
      st.detail = e.what();
    }
    return st;
  }
  const fs::path part = item.output.string() + ".part";
  if (fs::exists(part, ec)) {
    st.state = RunState::partial;
    try {
      io::RunReader run(part);
      st.detail = fmt::format("{} frames, t = {:g}", run.frame_count(), run.status().sim_time);
    } catch (const Error& e) {
      st.detail = e.what();
    }
  }
  return st;
}

}  // namespace hopperflow::sweep
