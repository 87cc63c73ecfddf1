#pragma once
// io::Checkpoint — the sidecar `OUT.h5.part.ckpt` that `hopper run --resume`
// continues a run from: the engine's state at a frame boundary, what the
// writer needs to go on appending to the .part after that frame, the run's
// own watch state, and what the state belongs to (scene text, seed, the
// version of the program that wrote it). Format: io/RUNFILE.md, "Checkpoints".
//
// write_checkpoint is atomic: the bytes go to `<ckpt>.tmp`, are fsync'ed and
// renamed over the old checkpoint (then the directory is fsync'ed), so a kill
// at any moment leaves either the old or the new checkpoint whole.
// read_checkpoint throws Error naming the file and what is wrong (not a
// checkpoint, another format version, truncated, damaged).
//
//   io::write_checkpoint(io::checkpoint_path(part), c);
//   io::Checkpoint c = io::read_checkpoint(io::checkpoint_path(part));
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/checkpoint.h"
#include "core/vec2.h"

namespace hopperflow::io {

// What io::RunWriter needs to append frames after frame `frames - 1` of a .part.
struct WriterState {
  std::int64_t frames = 0;      // frames in the file at the checkpoint
  std::int64_t pair_total = 0;  // pair rows (i, j, count) in those frames
  double last_time = 0.0;       // end of the last window
  std::uint64_t last_events = 0, last_collisions = 0;
  std::vector<std::int32_t> image_count;  // periodic images crossed [disk][axis]
  std::vector<Vec2> last_position;        // the last frame's positions (periodic runs)
};

// The run's own watch (app/cmd_run.cpp's clogging watch) at the checkpoint.
struct WatchState {
  double quiet_since = 0.0;   // end of the last window in which a disk reached the outlet
  std::uint64_t at_outlet = 0;  // exits + reflections then
  bool warned = false;
};

struct Checkpoint {
  std::string version;     // the writing program's creator version (0.1.0+g<commit>[.dirty])
  std::string scene_toml;  // the run's scene text, overrides applied (= /parameters/scene_toml)
  std::uint64_t seed = 0;
  double wall_seconds = 0.0;  // wall time spent on the run up to the checkpoint
  EngineState engine;
  WriterState writer;
  WatchState watch;
};

inline constexpr std::uint32_t kCheckpointFormatVersion = 1;

std::filesystem::path checkpoint_path(const std::filesystem::path& part);  // <part>.ckpt
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace hopperflow::io
