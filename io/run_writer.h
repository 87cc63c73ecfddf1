#pragma once
// io::RunWriter — writes one run as an H5MD 1.1 file (layout: io/RUNFILE.md).
// The file is written under `<path>.part` and renamed to `path` by finish();
// if the run stops early (signal, error) close_incomplete() flushes it,
// marks it incomplete and leaves it readable as `<path>.part` — an earlier
// file at `path` is never touched before a run completes. One writer per
// path: the .part is locked before anything is written, and a file at `path`
// (or a leftover .part) is replaced only with `force` and only if it is a
// run file. Every HDF5 write is checked: a failed write throws Error, and the
// .part then keeps what its last flush stored and is never renamed.
//
//   io::RunWriter w("runs/a.h5", scene, sim.radius(), sim.species());
//   sim.run([&](const Frame& f) { w.append(f); });
//   w.finish(stats);
//
// CONTRACT (shared with engine/, app/, analysis/, render/).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/frame.h"
#include "core/scene.h"
#include "io/checkpoint_file.h"

namespace hopperflow::io {

// Whole-run facts stored in /parameters/status (see RUNFILE.md).
struct RunStatus {
  bool complete = false;
  std::int64_t frames = 0;
  double sim_time = 0.0;
  std::uint64_t events = 0, collisions = 0;
  double wall_seconds = 0.0;
  std::string stop_reason;
  // A run ended by run.stop_when_clogged is complete, its reason starting with
  // kClogged ("clogged: no disk left ..."); readers test for it with clogged().
  static constexpr std::string_view kClogged = "clogged";
  bool clogged() const { return std::string_view(stop_reason).substr(0, kClogged.size()) == kClogged; }
};

// The person responsible for a run (/h5md/author).
struct Author {
  std::string name, email;
  // "Name" or "Name <email@domain>"; throws Error on an empty name or a bad address.
  static Author parse(std::string_view text);
  // HOPPERFLOW_AUTHOR ("Name <email>") if set, else a name that says it is
  // unknown and gives the login name.
  static Author from_environment();
};

class RunWriterImpl;

class RunWriter {
 public:
  // Throws hopperflow::Error naming the path if it cannot be created or
  // claimed (another writer, a file that may not be replaced).
  RunWriter(const std::filesystem::path& path, const SceneDesc& scene,
            const std::vector<double>& radius, const std::vector<int>& species, bool force = false,
            const Author& author = Author::from_environment());
  // Continues the interrupted run in `<path>.part` after a checkpoint: claims
  // the .part (it must exist; `path` must not), checks that it holds the
  // checkpoint's frames (the frame times and event counts agree), cuts every
  // dataset back to them and appends from there. Throws Error naming the file
  // and what is wrong, leaving the .part untouched, if it does not fit.
  RunWriter(const std::filesystem::path& path, const SceneDesc& scene, std::size_t disks, const WriterState& resume);
  ~RunWriter();  // without finish(): behaves like close_incomplete()

  // Writes every frame appended so far to disk (flush and fsync) and returns
  // what continuing after them needs (io/checkpoint_file.h).
  WriterState checkpoint();
  // The scene text stored in /parameters/scene_toml.
  static std::string stored_scene_text(const SceneDesc& scene);

  void append(const Frame& frame);           // frames must come in order
  void finish(const RunStatus& status);      // complete: rename .part -> path
  void close_incomplete(const RunStatus& status);  // leave readable .part, marked incomplete
  std::filesystem::path temp_path() const;

 private:
  std::unique_ptr<RunWriterImpl> impl_;
};

}  // namespace hopperflow::io
