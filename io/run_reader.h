#pragma once
// io::RunReader — reads a run file written by RunWriter, streaming: nothing
// large is loaded until asked for. Refuses a foreign, truncated or
// wrong-version file with a hopperflow::Error naming the file and what is
// missing.
//
//   io::RunReader run("runs/a.h5");
//   auto vy = run.read_field("vy", first, count);  // count*ny*nx floats
//
// CONTRACT (shared with analysis/, render/, app/).
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/frame.h"
#include "core/scene.h"
#include "io/run_writer.h"

namespace hopperflow::io {

class RunReaderImpl;

// The program that wrote the file (/h5md/creator): version "0.1.0+g<commit>",
// commit and build flags (empty in files written before they were recorded).
struct Creator {
  std::string version, commit, build_flags;
  bool dirty = false;
};

class RunReader {
 public:
  explicit RunReader(const std::filesystem::path& path);
  ~RunReader();
  RunReader(RunReader&&) noexcept;

  const std::filesystem::path& path() const;
  const SceneDesc& scene() const;      // re-parsed from the stored TOML text
  const RunStatus& status() const;     // complete flag, frames, events, ...
  const Creator& creator() const;      // which hopper (commit, flags) wrote it
  const FieldGrid& grid() const;
  int format_version() const;          // layout version (io/RUNFILE.md); older ones are read too
  // HDF5 path of box field `name`'s value dataset [frames][ny][nx] in this file.
  std::string field_dataset(std::string_view name) const;
  std::int64_t frame_count() const;    // frames stored (complete windows)
  std::int64_t particle_count() const;
  const std::vector<double>& frame_times() const;  // window start of each frame
  double tau() const;

  const std::vector<double>& radius() const;
  const std::vector<int>& species() const;

  // Box field `name` (one of kFieldNames) for frames [first, first+count):
  // count*ny*nx values, [frame][iy][ix].
  std::vector<float> read_field(std::string_view name, std::int64_t first, std::int64_t count) const;

  // Frames that have stored positions/velocities (every trajectory_every-th).
  const std::vector<std::int64_t>& trajectory_frames() const;
  // Positions and velocities at trajectory frame `frame` (must be in trajectory_frames()).
  std::vector<Vec2> read_positions(std::int64_t frame) const;
  std::vector<Vec2> read_velocities(std::int64_t frame) const;
  // Periodic runs (layout 3 on): the periodic images each disk has crossed
  // since t = 0 at trajectory frame `frame`, [disk] = {x, y}: its unwrapped
  // position is position + image * (width, height); 0 along an axis that is
  // not periodic. False for runs without periodic axes and older layouts.
  bool has_images() const;
  std::vector<std::array<std::int32_t, 2>> read_images(std::int64_t frame) const;
  // Per-disk collision counts of window `frame` (every frame is stored).
  std::vector<std::uint32_t> read_collisions(std::int64_t frame) const;
  // Pair counts of window `frame`; empty vector if pairs were not stored for it.
  bool has_pairs(std::int64_t frame) const;
  std::vector<PairCount> read_pairs(std::int64_t frame) const;

  // Global series from /observables (one value per frame): "kinetic_energy",
  // "potential_energy", "events", "collisions", "wall_collisions", "exits",
  // "reflections", "reinsertions", "window_collisions".
  std::vector<double> read_series(std::string_view name) const;
  // Whole-box stress per frame: [frame][4] = xx, xy, yx, yy.
  std::vector<double> read_system_stress() const;

  // Assembles a full Frame (positions only if it is a trajectory frame).
  Frame read_frame(std::int64_t frame) const;

 private:
  std::unique_ptr<RunReaderImpl> impl_;
};

}  // namespace hopperflow::io
