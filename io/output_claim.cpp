// OutputClaim: exclusive, non-destructive claim of a run file's .part (see output_claim.h).
#include "io/output_claim.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/error.h"
#include "io/h5.h"
#include "io/layout.h"
#include "io/undo_journal.h"

namespace hopperflow::io {
namespace fs = std::filesystem;
using h5::Handle;

namespace {

bool has_hdf5_signature(const fs::path& path) {
  char sig[8] = {};
  std::ifstream(path, std::ios::binary).read(sig, 8);
  return std::memcmp(sig, "\x89HDF\r\n\x1a\n", 8) == 0;
}

}  // namespace

bool is_run_file(const fs::path& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  if (!has_hdf5_signature(path)) return false;
  h5::silence_errors();
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_file_locking(fapl.get(), false, true);
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()));
  if (!f || !h5::exists(f.get(), layout::kStatus)) return false;
  Handle g(H5Gopen2(f.get(), layout::kStatus, H5P_DEFAULT));
  if (!g || !h5::has_attr(g.get(), "format")) return false;
  try {
    return h5::read_attr_string(g.get(), "format", path.string()) == layout::kFormat;
  } catch (const Error&) {
    return false;
  }
}

OutputClaim::OutputClaim(fs::path path, bool force)
    : path_(std::move(path)), part_(path_.string() + ".part"), force_(force) {
  if (path_.empty()) throw Error("run file: empty output path");
  std::error_code ec;
  if (fs::is_directory(path_, ec)) throw Error(fmt::format("{}: is a directory, not a run file path", path_.string()));
  check_target();
  const fs::path dir = path_.parent_path();
  if (!dir.empty() && !fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) throw Error(fmt::format("{}: cannot create directory {}: {}", path_.string(), dir.string(), ec.message()));
  }
  // Open without O_TRUNC, then lock: a refused writer has changed nothing.
  for (int attempt = 0; attempt < 3 && fd_ < 0; ++attempt) {
    int fd = ::open(part_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
    if (fd < 0)
      throw Error(fmt::format("{}: cannot create: {}", part_.string(), std::strerror(errno)));
    struct stat mine {}, now {};
    if (fstat(fd, &mine) != 0 || !S_ISREG(mine.st_mode)) {
      ::close(fd);
      throw Error(fmt::format("{}: exists and is not a regular file", part_.string()));
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw Error(fmt::format("{}: is being written by another process (another hopper run with the same -o?); "
                                "nothing was changed",
                                part_.string()));
      throw Error(fmt::format("{}: cannot lock: {}", part_.string(), std::strerror(err)));
    }
    // The previous holder may have renamed this inode to the path meanwhile.
    if (stat(part_.c_str(), &now) != 0 || now.st_ino != mine.st_ino || now.st_dev != mine.st_dev) {
      ::close(fd);
      continue;
    }
    auto refuse = [&](const std::string& why) {
      ::close(fd);
      throw Error(fmt::format("{}: {}", part_.string(), why));
    };
    if (mine.st_size > 0) {
      // A run killed in its first moments leaves an HDF5 file that does not open yet.
      if (!has_hdf5_signature(part_)) refuse("exists and is not a hopperflow run file: refusing to replace it");
      if (!force_) refuse("holds the frames of an interrupted run: move it away, or pass --force to replace it");
      undo_journal::remove(part_);  // it belongs to the contents being replaced
      if (ftruncate(fd, 0) != 0) refuse(fmt::format("cannot truncate: {}", std::strerror(errno)));
    }
    fd_ = fd;
  }
  if (fd_ < 0) throw Error(fmt::format("{}: another process keeps replacing it", part_.string()));
}

OutputClaim::OutputClaim(fs::path path, Resume)
    : path_(std::move(path)), part_(path_.string() + ".part"), force_(false) {
  std::error_code ec;
  if (fs::exists(path_, ec))
    throw Error(fmt::format("{}: exists: the run was completed (or -o names another file); nothing to resume",
                            path_.string()));
  struct stat st {};
  if (lstat(part_.c_str(), &st) != 0) throw Error(fmt::format("{}: no such file: nothing to resume", part_.string()));
  if (!S_ISREG(st.st_mode)) throw Error(fmt::format("{}: exists and is not a regular file", part_.string()));
  const int fd = ::open(part_.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) throw Error(fmt::format("{}: cannot open: {}", part_.string(), std::strerror(errno)));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw Error(fmt::format("{}: is being written by another process (is the run still going?); nothing was changed",
                              part_.string()));
    throw Error(fmt::format("{}: cannot lock: {}", part_.string(), std::strerror(err)));
  }
  fd_ = fd;
  if (!is_run_file(part_)) {
    ::close(fd_);
    fd_ = -1;
    throw Error(fmt::format("{}: is not a readable hopperflow run file: cannot resume it", part_.string()));
  }
}

OutputClaim::~OutputClaim() {
  if (fd_ >= 0) ::close(fd_);
}

void OutputClaim::check_target() const {
  struct stat st {};
  if (lstat(path_.c_str(), &st) != 0) return;  // free
  if (S_ISLNK(st.st_mode) && stat(path_.c_str(), &st) != 0)
    throw Error(fmt::format("{}: is a dangling symbolic link: refusing to replace it", path_.string()));
  if (!S_ISREG(st.st_mode)) throw Error(fmt::format("{}: exists and is not a regular file", path_.string()));
  if (!is_run_file(path_))
    throw Error(fmt::format("{}: exists and is not a hopperflow run file: refusing to replace it (choose another -o)",
                            path_.string()));
  if (!force_)
    throw Error(fmt::format("{}: already holds a run: pass --force to replace it", path_.string()));
}

void OutputClaim::commit() {
  check_target();
  std::error_code ec;
  fs::rename(part_, path_, ec);
  if (ec) throw Error(fmt::format("{}: cannot rename to {}: {}", part_.string(), path_.string(), ec.message()));
  ::close(fd_);
  fd_ = -1;
}

}  // namespace hopperflow::io
