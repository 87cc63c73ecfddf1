// Undo journal: a POSIX HDF5 file driver that saves what it overwrites (see undo_journal.h).
//
// Journal layout (native byte order, the machine that wrote the file reads it):
//   "HFUNDO01"  u64 committed size of the file
//   entries:    u64 address, u64 length, length bytes as they were before the write
// An entry is complete before the write it protects starts, so a cut-off last
// entry protects a write that never happened and is ignored.
#include "io/undo_journal.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"

namespace hopperflow::io::undo_journal {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'H', 'F', 'U', 'N', 'D', 'O', '0', '1'};
constexpr std::uint64_t kTag = 0x68666a6f75726e6cULL;  // marks a JournalFile behind a VFD handle

struct JournalFile {
  H5FD_t pub;  // first member: HDF5 sees a JournalFile as its H5FD_t
  std::uint64_t tag = kTag;
  int fd = -1, jfd = -1;
  haddr_t eoa = 0, eof = 0;
  haddr_t committed = 0;  // size of the file when the last flush completed
  off_t jsize = 0;        // bytes of complete entries in the journal
  bool failed = false;    // after a failed write nothing more is written
  std::string name, journal;
};

JournalFile* as_journal(H5FD_t* f) { return reinterpret_cast<JournalFile*>(f); }
const JournalFile* as_journal(const H5FD_t* f) { return reinterpret_cast<const JournalFile*>(f); }

// Pushes a system error on HDF5's error stack in the form of its own driver
// ("...: errno = N, error message = '...'"), so h5::last_error() reports it.
herr_t fail(const char* what, int err) {
  H5Epush2(H5E_DEFAULT, __FILE__, "undo_journal", __LINE__, H5E_ERR_CLS, H5E_VFL, H5E_WRITEERROR,
           "%s: errno = %d, error message = '%s'", what, err, std::strerror(err));
  return -1;
}

bool write_all(int fd, const void* buf, std::size_t size, off_t offset) {
  const char* p = static_cast<const char*>(buf);
  while (size > 0) {
    const ssize_t n = pwrite(fd, p, size, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    p += n, size -= static_cast<std::size_t>(n), offset += n;
  }
  return true;
}

// Reads [offset, offset + size); bytes past the end of the file read as zero.
bool read_all(int fd, void* buf, std::size_t size, off_t offset) {
  char* p = static_cast<char*>(buf);
  while (size > 0) {
    const ssize_t n = pread(fd, p, size, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) {
      std::memset(p, 0, size);
      return true;
    }
    p += n, size -= static_cast<std::size_t>(n), offset += n;
  }
  return true;
}

// Saves the committed bytes [addr, addr + size) before they are overwritten.
bool save(JournalFile* j, haddr_t addr, std::size_t size) {
  if (j->jfd < 0) {
    j->jfd = ::open(j->journal.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (j->jfd < 0) return false;
    j->jsize = 0;
  }
  const bool header = j->jsize == 0;
  std::vector<char> entry((header ? 16 : 0) + 16 + size);
  char* p = entry.data();
  if (header) {
    const std::uint64_t committed = j->committed;
    std::memcpy(p, kMagic, 8), std::memcpy(p + 8, &committed, 8);
    p += 16;
  }
  const std::uint64_t head[2] = {addr, size};
  std::memcpy(p, head, 16);
  if (!read_all(j->fd, p + 16, size, static_cast<off_t>(addr))) return false;
  if (!write_all(j->jfd, entry.data(), entry.size(), j->jsize)) {
    const int err = errno;
    if (ftruncate(j->jfd, j->jsize) != 0) {}  // drop the cut-off entry; it protected nothing
    errno = err;
    return false;
  }
  j->jsize += static_cast<off_t>(entry.size());
  return true;
}

H5FD_t* open_file(const char* name, unsigned flags, hid_t, haddr_t maxaddr);

herr_t close_file(H5FD_t* f) {
  JournalFile* j = as_journal(f);
  int rc = 0;
  if (j->jfd >= 0) rc |= ::close(j->jfd);
  if (j->fd >= 0) rc |= ::close(j->fd);
  delete j;
  return rc == 0 ? 0 : fail("file close failed", errno);
}

herr_t query(const H5FD_t*, unsigned long* flags) {
  *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
           H5FD_FEAT_AGGREGATE_SMALLDATA;
  return 0;
}

haddr_t get_eoa(const H5FD_t* f, H5FD_mem_t) { return as_journal(f)->eoa; }
herr_t set_eoa(H5FD_t* f, H5FD_mem_t, haddr_t addr) {
  as_journal(f)->eoa = addr;
  return 0;
}
haddr_t get_eof(const H5FD_t* f, H5FD_mem_t) { return as_journal(f)->eof; }
herr_t get_handle(H5FD_t* f, hid_t, void** handle) {
  *handle = f;
  return 0;
}

herr_t read_file(H5FD_t* f, H5FD_mem_t, hid_t, haddr_t addr, std::size_t size, void* buf) {
  JournalFile* j = as_journal(f);
  if (addr + size > j->eoa) return fail("addr overflow", EINVAL);
  return read_all(j->fd, buf, size, static_cast<off_t>(addr)) ? 0 : fail("file read failed", errno);
}

herr_t write_file(H5FD_t* f, H5FD_mem_t, hid_t, haddr_t addr, std::size_t size, const void* buf) {
  JournalFile* j = as_journal(f);
  if (j->failed) return fail("file write refused after an earlier failed write", EIO);
  if (addr + size > j->eoa) return fail("addr overflow", EINVAL);
  if (addr < j->committed && !save(j, addr, std::min<haddr_t>(size, j->committed - addr))) {
    j->failed = true;
    return fail("undo journal write failed", errno);
  }
  if (!write_all(j->fd, buf, size, static_cast<off_t>(addr))) {
    j->failed = true;
    return fail("file write failed", errno);
  }
  j->eof = std::max<haddr_t>(j->eof, addr + size);
  return 0;
}

herr_t truncate_file(H5FD_t* f, hid_t, hbool_t) {
  JournalFile* j = as_journal(f);
  if (j->eoa == j->eof) return 0;
  if (j->failed) return fail("file truncate refused after an earlier failed write", EIO);
  if (j->eoa < j->committed && !save(j, j->eoa, j->committed - j->eoa)) {
    j->failed = true;
    return fail("undo journal write failed", errno);
  }
  if (ftruncate(j->fd, static_cast<off_t>(j->eoa)) != 0) {
    j->failed = true;
    return fail("file truncate failed", errno);
  }
  j->eof = j->eoa;
  return 0;
}

herr_t no_lock(H5FD_t*, hbool_t) { return 0; }  // OutputClaim holds the writer's lock
herr_t no_unlock(H5FD_t*) { return 0; }

H5FD_class_t make_class() {
  H5FD_class_t c{};
  c.name = "hopperflow_undo_journal";
  c.maxaddr = (static_cast<haddr_t>(1) << 62) - 1;
  c.fc_degree = H5F_CLOSE_WEAK;
  c.open = open_file;
  c.close = close_file;
  c.query = query;
  c.get_eoa = get_eoa;
  c.set_eoa = set_eoa;
  c.get_eof = get_eof;
  c.get_handle = get_handle;
  c.read = read_file;
  c.write = write_file;
  c.truncate = truncate_file;
  c.lock = no_lock;
  c.unlock = no_unlock;
  const H5FD_mem_t map[H5FD_MEM_NTYPES] = H5FD_FLMAP_DICHOTOMY;
  std::copy(std::begin(map), std::end(map), std::begin(c.fl_map));
  return c;
}
const H5FD_class_t kClass = make_class();

H5FD_t* open_file(const char* name, unsigned flags, hid_t, haddr_t maxaddr) {
  if (!name || !*name || maxaddr == 0 || maxaddr == HADDR_UNDEF) return nullptr;
  int o = O_CLOEXEC | ((flags & H5F_ACC_RDWR) ? O_RDWR : O_RDONLY);
  if (flags & H5F_ACC_TRUNC) o |= O_TRUNC;
  if (flags & H5F_ACC_CREAT) o |= O_CREAT;
  if (flags & H5F_ACC_EXCL) o |= O_EXCL;
  auto* j = new JournalFile{};
  j->name = name;
  j->journal = journal_path(name).string();
  // A journal left by an earlier writer of this path belongs to contents that are gone.
  if ((flags & H5F_ACC_TRUNC) && ::unlink(j->journal.c_str()) != 0 && errno != ENOENT) {
    fail("cannot remove an old undo journal", errno);
    delete j;
    return nullptr;
  }
  j->fd = ::open(name, o, 0644);
  struct stat st {};
  if (j->fd < 0 || fstat(j->fd, &st) != 0) {
    fail("unable to open file", errno);
    if (j->fd >= 0) ::close(j->fd);
    delete j;
    return nullptr;
  }
  j->eof = j->committed = static_cast<haddr_t>(st.st_size);
  return &j->pub;
}

hid_t driver_id() {
  static const hid_t id = H5FDregister(&kClass);
  return id;
}

}  // namespace

fs::path journal_path(const fs::path& file) { return file.string() + ".undo"; }

h5::Handle file_access() {
  const hid_t id = driver_id();
  if (id < 0) throw Error("cannot register the undo-journal file driver with HDF5");
  h5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  if (H5Pset_driver(fapl.get(), id, nullptr) < 0) throw Error("cannot select the undo-journal file driver");
  return fapl;
}

void commit(hid_t file, const std::string& ctx) {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || !handle)
    throw Error(fmt::format("{}: cannot reach the file driver to commit a flush", ctx));
  auto* j = static_cast<JournalFile*>(handle);
  if (j->tag != kTag) throw Error(fmt::format("{}: not written through the undo-journal driver", ctx));
  if (j->failed) throw Error(fmt::format("{}: cannot commit a flush after a failed write", ctx));
  j->committed = j->eof;
  if (j->jfd < 0) return;
  // Removing the journal is the commit: atomic for a process that is killed.
  ::close(j->jfd);
  j->jfd = -1;
  j->jsize = 0;
  if (::unlink(j->journal.c_str()) != 0 && errno != ENOENT)
    throw Error(fmt::format("{}: cannot remove {}: {}", ctx, j->journal, std::strerror(errno)));
}

void remove(const fs::path& file) {
  std::error_code ec;
  fs::remove(journal_path(file), ec);
}

bool writer_running(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

Recovery recover(const fs::path& file) {
  const fs::path jpath = journal_path(file);
  std::error_code ec;
  if (!fs::is_regular_file(jpath, ec)) return Recovery::nothing_to_do;
  const int fd = ::open(file.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) {
    if (writer_running(file)) return Recovery::writer_running;
    throw Error(fmt::format("{}: its writer was killed in the middle of a flush, and {} holds what restores the last "
                            "flushed frames, but the file cannot be opened for writing ({}): restore it as a user who "
                            "may write it (any hopper command that reads it does)",
                            file.string(), jpath.string(), std::strerror(errno)));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) return Recovery::writer_running;
  // Read the journal only now: a writer that held the lock until a moment ago may have committed.
  std::vector<char> journal;
  {
    const int jfd = ::open(jpath.c_str(), O_RDONLY | O_CLOEXEC);
    if (jfd < 0) return Recovery::nothing_to_do;
    struct stat st {};
    if (fstat(jfd, &st) == 0 && st.st_size > 0) {
      journal.resize(static_cast<std::size_t>(st.st_size));
      if (!read_all(jfd, journal.data(), journal.size(), 0)) journal.clear();
    }
    ::close(jfd);
  }
  struct Entry {
    std::uint64_t addr, size;
    std::size_t at;
  };
  std::vector<Entry> entries;
  if (journal.size() >= 16 && std::memcmp(journal.data(), kMagic, 8) == 0) {
    std::uint64_t committed = 0;
    std::memcpy(&committed, journal.data() + 8, 8);
    struct stat st {};
    if (fstat(fd, &st) != 0 || static_cast<std::uint64_t>(st.st_size) < committed)
      throw Error(fmt::format("{}: is shorter than its undo journal {} says it was at its last flush: the journal "
                              "belongs to other contents (remove it)",
                              file.string(), jpath.string()));
    for (std::size_t at = 16; at + 16 <= journal.size();) {
      Entry e{};
      std::memcpy(&e.addr, journal.data() + at, 8);
      std::memcpy(&e.size, journal.data() + at + 8, 8);
      if (e.size > journal.size() - at - 16 || e.addr + e.size > committed) break;  // cut off: never applied
      e.at = at + 16;
      entries.push_back(e);
      at = e.at + e.size;
    }
  }
  // Newest first, so every byte ends as the oldest saved copy: the committed state.
  for (auto it = entries.rbegin(); it != entries.rend(); ++it)
    if (!write_all(fd, journal.data() + it->at, it->size, static_cast<off_t>(it->addr)))
      throw Error(fmt::format("{}: cannot restore its last flushed state from {}: {}", file.string(), jpath.string(),
                              std::strerror(errno)));
  if (!entries.empty() && fsync(fd) != 0)
    throw Error(fmt::format("{}: cannot restore its last flushed state: {}", file.string(), std::strerror(errno)));
  if (::unlink(jpath.c_str()) != 0 && errno != ENOENT)
    throw Error(fmt::format("{}: restored, but cannot remove {}: {}", file.string(), jpath.string(), std::strerror(errno)));
  return entries.empty() ? Recovery::nothing_to_do : Recovery::restored;
}

}  // namespace hopperflow::io::undo_journal
