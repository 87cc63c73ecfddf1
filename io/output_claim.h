#pragma once
// OutputClaim — one writer per run file. Before anything is written it checks
// that `path` is free or holds a run file that may be replaced, then creates
// or opens `<path>.part` without truncating it and takes an exclusive lock on
// it: a second writer of the same path is refused with nothing on disk
// changed. The lock is held until the claim is destroyed. Private to io/.
//
//   OutputClaim claim("runs/a.h5", /*force=*/false);  // throws Error if taken
//   ... write claim.part() ...
//   claim.commit();  // rename .part -> path (checked once more)
#include <filesystem>

namespace hopperflow::io {

class OutputClaim {
 public:
  // force: replace an existing run file (complete or an interrupted .part);
  // a file that is not a run file of this program is never replaced.
  OutputClaim(std::filesystem::path path, bool force);
  // Resuming: the .part must exist and be a run file, `path` must not exist;
  // the .part is locked and kept as it is.
  struct Resume {};
  OutputClaim(std::filesystem::path path, Resume);
  ~OutputClaim();
  OutputClaim(const OutputClaim&) = delete;
  OutputClaim& operator=(const OutputClaim&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& part() const { return part_; }
  // Renames the .part to the path; throws Error (leaving the .part) if the
  // path has meanwhile become something that may not be replaced.
  void commit();

 private:
  void check_target() const;
  std::filesystem::path path_, part_;
  bool force_;
  int fd_ = -1;
};

// True if `path` is an HDF5 file with this program's /parameters/status.
bool is_run_file(const std::filesystem::path& path);

}  // namespace hopperflow::io
