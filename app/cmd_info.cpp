// `hopper info RUN.h5 [--json]`: what a run file holds — scene, progress,
// event counts and the mean flow velocity in the analysis region.
#include <fmt/core.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/commands.h"
#include "core/build_info.h"
#include "core/error.h"
#include "io/run_reader.h"
#include "scene/scene_values.h"

namespace hopperflow::app {

std::string version_text() {
  const BuildInfo& b = build_info();
  return fmt::format("hopperflow {}\ncommit {}{}\nbuild {}", b.version, b.commit, b.dirty ? " (dirty: uncommitted changes)" : "",
                     b.flags);
}

nlohmann::json build_info_json() {
  const BuildInfo& b = build_info();
  return {{"version", version_with_commit(b)}, {"commit", b.commit}, {"dirty", b.dirty}, {"build_flags", b.flags}};
}


namespace {

// Mean v_y over the analysis region (boxes whose centres have y in
// region_y and x in [wall_margin, W - wall_margin]), weighted by the number
// of disks in each box, over the frames from `first` on. Streams the fields.
struct FlowVelocity {
  std::optional<double> mean_vy;  // none when no disk ever was in the region
  std::int64_t first_frame = 0, frames = 0;
  bool after_discard = true;
};

FlowVelocity mean_flow_velocity(const io::RunReader& run) {
  const SceneDesc& s = run.scene();
  const FieldGrid& g = run.grid();
  FlowVelocity out;
  const auto& times = run.frame_times();
  while (out.first_frame < run.frame_count() && times[out.first_frame] < s.discard) ++out.first_frame;
  if (out.first_frame >= run.frame_count()) out.first_frame = 0, out.after_discard = false;
  out.frames = run.frame_count() - out.first_frame;

  std::vector<std::size_t> boxes;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      double x = g.x_center(ix), y = g.y_center(iy);
      if (y >= s.region_y0 && y <= s.region_y1 && x >= s.wall_margin && x <= s.width - s.wall_margin)
        boxes.push_back(g.index(ix, iy));
    }
  double sum = 0, weight = 0;
  const std::int64_t block = 512;
  for (std::int64_t f0 = out.first_frame; f0 < run.frame_count(); f0 += block) {
    std::int64_t n = std::min(block, run.frame_count() - f0);
    auto vy = run.read_field("vy", f0, n), count = run.read_field("count", f0, n);
    for (std::int64_t k = 0; k < n; ++k)
      for (std::size_t b : boxes) {
        std::size_t i = static_cast<std::size_t>(k) * g.size() + b;
        sum += static_cast<double>(vy[i]) * count[i];
        weight += count[i];
      }
  }
  if (weight > 0) out.mean_vy = sum / weight;
  return out;
}

nlohmann::json info_json(const io::RunReader& run) {
  const SceneDesc& s = run.scene();
  const io::RunStatus& st = run.status();
  std::int64_t frames = run.frame_count();
  auto last = [&](std::string_view series) -> std::uint64_t {
    if (frames == 0) return 0;
    auto v = run.read_series(series);
    return static_cast<std::uint64_t>(v.back());
  };
  double time = frames > 0 ? run.frame_times().back() + run.tau() : 0.0;
  std::uint64_t events = frames > 0 ? last("events") : st.events;
  std::uint64_t collisions = frames > 0 ? last("collisions") : st.collisions;
  FlowVelocity flow = mean_flow_velocity(run);
  std::error_code ec;
  auto bytes = std::filesystem::file_size(run.path(), ec);

  nlohmann::json j;
  j["file"] = run.path().string();
  j["file_bytes"] = ec ? 0 : bytes;
  j["complete"] = st.complete;
  j["stop_reason"] = st.stop_reason;
  // Every parsed scene value under its dotted TOML key ("hopper.opening", ...).
  nlohmann::json& scene = j["scene"];
  for (const auto& [key, value] : scene::scene_values(s))
    std::visit([&, k = key](const auto& v) { scene[k] = v; }, value);
  scene["source"] = s.source_path;
  j["particles"] = run.particle_count();
  j["frames"] = frames;
  j["trajectory_frames"] = run.trajectory_frames().size();
  j["time"] = time;
  j["duration"] = s.duration;
  j["events"] = events;
  j["collisions"] = collisions;
  j["wall_collisions"] = last("wall_collisions");
  j["exits"] = last("exits");
  j["reflections"] = last("reflections");
  j["reinsertions"] = last("reinsertions");
  j["wall_seconds"] = st.wall_seconds;
  j["events_per_second"] = st.wall_seconds > 0 ? static_cast<double>(st.events) / st.wall_seconds : 0.0;
  j["collisions_per_second"] = st.wall_seconds > 0 ? static_cast<double>(st.collisions) / st.wall_seconds : 0.0;
  // null when no disk ever was in the region (e.g. a pile below it): "no flow data", not v_y = 0.
  j["mean_vy"] = flow.mean_vy ? nlohmann::json(*flow.mean_vy) : nlohmann::json(nullptr);
  j["mean_vy_frames"] = flow.frames;
  j["mean_vy_over"] = flow.after_discard ? "frames after discard" : "all frames (run shorter than discard)";
  // Who wrote the file, and which hopper reads it: runs compare bit for bit
  // only between the same commit and flags.
  const io::Creator& c = run.creator();
  j["creator"] = {{"version", c.version}, {"commit", c.commit}, {"dirty", c.dirty}, {"build_flags", c.build_flags}};
  j["reader"] = build_info_json();
  return j;
}

void print_text(const nlohmann::json& j) {
  const auto& s = j["scene"];
  auto num = [&](const char* key) { return s[key].get<double>(); };
  bool complete = j["complete"].get<bool>();
  std::string reason = j["stop_reason"].get<std::string>();
  fmt::print("{}: {} run of scene '{}'{}\n", j["file"].get<std::string>(), complete ? "complete" : "INCOMPLETE",
             s["name"].get<std::string>(),
             complete ? (reason.empty() ? "" : fmt::format(" (ended early: {})", reason))
                      : fmt::format(" (stopped: {})", reason.empty() ? "no reason recorded" : reason));
  const std::string base = s["hopper.base"].get<std::string>();
  fmt::print("  scene      {} disks, box {:g} x {:g}, {} base{}, mu = {:g}, mu_wall = {:g}, p = {:g}, "
             "seed {}\n",
             j["particles"].get<std::int64_t>(), num("box.width"), num("box.height"), base,
             base == "hopper" ? fmt::format(", opening {:g}{}", num("hopper.opening"),
                                            s.contains("hopper.funnel_angle") && num("hopper.funnel_angle") > 0
                                                ? fmt::format(", funnel walls at {:g} deg", num("hopper.funnel_angle"))
                                                : std::string())
                              : std::string(),
             num("collisions.restitution"),
             num("collisions.wall_tangential"), num("hopper.reflect_probability"), s["run.seed"].get<std::int64_t>());
  fmt::print("  frames     {} (tau = {:g}; {} with positions), simulated time {:g} of {:g}\n",
             j["frames"].get<std::int64_t>(), num("run.tau"), j["trajectory_frames"].get<std::size_t>(),
             j["time"].get<double>(), j["duration"].get<double>());
  fmt::print("  events     {} ({} disk-disk collisions, {} wall collisions)\n", j["events"].get<std::uint64_t>(),
             j["collisions"].get<std::uint64_t>(), j["wall_collisions"].get<std::uint64_t>());
  fmt::print("  outlet     {} exits, {} reflections, {} re-insertions\n", j["exits"].get<std::uint64_t>(),
             j["reflections"].get<std::uint64_t>(), j["reinsertions"].get<std::uint64_t>());
  auto region = s["analysis.region_y"];
  fmt::print("  flow       {} in y in [{:g}, {:g}], {:g} from the walls, over {} {}\n",
             j["mean_vy"].is_null() ? std::string("no disk in the region: no mean v_y")
                                    : fmt::format("mean v_y = {:.4f}", j["mean_vy"].get<double>()),
             region[0].get<double>(), region[1].get<double>(),
             num("analysis.wall_margin"), j["mean_vy_frames"].get<std::int64_t>(), j["mean_vy_over"].get<std::string>());
  const auto& c = j["creator"];
  fmt::print("  written by hopperflow {}{}\n", c["version"].get<std::string>(),
             c["commit"].get<std::string>().empty() ? " (no commit recorded)" : "");
  fmt::print("  speed      {:.2f} M events/s ({:.2f} M collisions/s) over {:.1f} s wall time\n",
             j["events_per_second"].get<double>() / 1e6, j["collisions_per_second"].get<double>() / 1e6,
             j["wall_seconds"].get<double>());
  fmt::print("  file       {:.2f} MB\n", static_cast<double>(j["file_bytes"].get<std::uintmax_t>()) / 1e6);
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("info", "Summarise a run file (scene, frames, events, flow velocity)");
  cmd->add_option("run", *path, "Run file (.h5, or an unfinished .h5.part)")->required();
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  cmd->callback([path, json] {
    io::RunReader run(*path);
    nlohmann::json j = info_json(run);
    if (*json) fmt::print("{}\n", j.dump(2));
    else print_text(j);
  });
}

}  // namespace hopperflow::app
