// io::Checkpoint: the binary sidecar of an interrupted run (format: io/RUNFILE.md).
#include "io/checkpoint_file.h"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <type_traits>

#include "core/error.h"

namespace hopperflow::io {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'H', 'O', 'P', 'C', 'K', 'P', 'T', '\n'};

std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(p[k])) * 0x100000001b3ull;
  return h;
}

// Little-endian fixed-size values (the formats of x86-64 and aarch64), strings
// and vectors as a uint64 length then their elements. Bytes in a vector:
// GCC 12 misreads std::string's growth as an overlapping memcpy (-Wrestrict).
class Out {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    const char* p = reinterpret_cast<const char*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
  }
  template <class T>
  void operator()(const T& v) { put(v); }
  void operator()(bool v) { put<std::uint8_t>(v ? 1 : 0); }
  void append(const char* p, std::size_t n) { bytes.insert(bytes.end(), p, p + n); }
  std::vector<char> bytes;
};

class In {
 public:
  In(const char* p, std::size_t n, std::string ctx) : p_(p), end_(p + n), ctx_(std::move(ctx)) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
  }
  void get(std::string& s) {
    const std::size_t n = length(1);
    s.assign(p_, n);
    p_ += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    const std::size_t n = length(sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
  }
  template <class T>
  void operator()(T& v) { get(v); }
  void operator()(bool& v) {
    std::uint8_t b = 0;
    get(b);
    v = b != 0;
  }
  bool done() const { return p_ == end_; }

 private:
  std::size_t length(std::size_t elem) {
    std::uint64_t n = 0;
    get(n);
    if (n > static_cast<std::uint64_t>(end_ - p_) / elem) throw Error(fmt::format("{}: damaged (a length runs past the end)", ctx_));
    return static_cast<std::size_t>(n);
  }
  void need(std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) throw Error(fmt::format("{}: damaged (ends inside a record)", ctx_));
  }
  const char* p_;
  const char* end_;
  std::string ctx_;
};

// The payload's records in their order, for writing (Out, const Checkpoint)
// and reading (In, Checkpoint) alike.
template <class Archive, class C>
void records(Archive& a, C& c) {
  a(c.version);
  a(c.scene_toml);
  a(c.seed);
  a(c.wall_seconds);
  auto& e = c.engine;
  a(e.time);
  a(e.frame);
  a(e.natural_rate);
  a(e.rng);
  for (auto* v : {&e.events, &e.collisions, &e.wall_collisions, &e.exits, &e.reflections, &e.reinsertions, &e.stale,
                  &e.box_exits, &e.predictions})
    a(*v);
  a(e.species);
  a(e.position);
  a(e.velocity);
  a(e.counter);
  a(e.reinsert_at);
  auto& w = c.writer;
  a(w.frames);
  a(w.pair_total);
  a(w.last_time);
  a(w.last_events);
  a(w.last_collisions);
  a(w.image_count);
  a(w.last_position);
  a(c.watch.quiet_since);
  a(c.watch.at_outlet);
  a(c.watch.warned);
}

void write_all(int fd, const char* p, std::size_t n, const fs::path& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw Error(fmt::format("{}: cannot write checkpoint: {}", path.string(), std::strerror(errno)));
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Test hook: HOPPERFLOW_TEST_KILL_IN_CHECKPOINT=K kills the process with
// SIGKILL in the middle of its K-th checkpoint write (half the bytes written,
// nothing renamed), as a node loss at the worst moment would.
bool kill_now() {
  static int writes = 0;
  const char* k = std::getenv("HOPPERFLOW_TEST_KILL_IN_CHECKPOINT");
  return k && ++writes == std::atoi(k);
}

}  // namespace

fs::path checkpoint_path(const fs::path& part) { return part.string() + ".ckpt"; }

void write_checkpoint(const fs::path& path, const Checkpoint& c) {
  Out payload;
  records(payload, c);
  Out file;
  file.append(kMagic, sizeof kMagic);
  file.put(kCheckpointFormatVersion);
  file.put<std::uint64_t>(payload.bytes.size());
  file.append(payload.bytes.data(), payload.bytes.size());
  file.put(fnv1a(payload.bytes.data(), payload.bytes.size()));

  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw Error(fmt::format("{}: cannot create: {}", tmp.string(), std::strerror(errno)));
  try {
    if (kill_now()) {
      write_all(fd, file.bytes.data(), file.bytes.size() / 2, tmp);
      ::fsync(fd);
      std::raise(SIGKILL);
    }
    write_all(fd, file.bytes.data(), file.bytes.size(), tmp);
    if (::fsync(fd) != 0) throw Error(fmt::format("{}: cannot sync: {}", tmp.string(), std::strerror(errno)));
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw Error(fmt::format("{}: cannot close: {}", tmp.string(), std::strerror(errno)));
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw Error(fmt::format("{}: cannot rename to {}: {}", tmp.string(), path.string(), std::strerror(errno)));
  // The rename itself survives a node loss once the directory is synced.
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) ::fsync(dfd), ::close(dfd);
}

Checkpoint read_checkpoint(const fs::path& path) {
  const std::string ctx = path.string();
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(fmt::format("{}: cannot open checkpoint: {}", ctx, std::strerror(errno)));
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  constexpr std::size_t kHead = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw Error(fmt::format("{}: not a hopperflow checkpoint", ctx));
  if (bytes.size() < kHead) throw Error(fmt::format("{}: truncated ({} bytes)", ctx, bytes.size()));
  std::uint32_t version = 0;
  std::uint64_t size = 0;
  std::memcpy(&version, bytes.data() + sizeof kMagic, sizeof version);
  std::memcpy(&size, bytes.data() + sizeof kMagic + sizeof version, sizeof size);
  if (version != kCheckpointFormatVersion)
    throw Error(fmt::format("{}: checkpoint format version {}, this program reads version {}", ctx, version,
                            kCheckpointFormatVersion));
  if (bytes.size() - kHead < sizeof(std::uint64_t) || size != bytes.size() - kHead - sizeof(std::uint64_t))
    throw Error(fmt::format("{}: truncated or padded: {} bytes, the header announces {}", ctx, bytes.size(),
                            kHead + size + sizeof(std::uint64_t)));
  const char* payload = bytes.data() + kHead;
  std::uint64_t stored = 0;
  std::memcpy(&stored, payload + size, sizeof stored);
  if (fnv1a(payload, size) != stored) throw Error(fmt::format("{}: damaged (checksum mismatch)", ctx));
  Checkpoint c;
  In in(payload, size, ctx);
  records(in, c);
  if (!in.done()) throw Error(fmt::format("{}: damaged (bytes left after the last record)", ctx));
  const std::size_t n = c.engine.position.size();
  for (std::size_t m : {c.engine.velocity.size(), c.engine.counter.size(), c.engine.reinsert_at.size(),
                        c.engine.species.size()})
    if (m != n) throw Error(fmt::format("{}: damaged (per-disk records of {} and {} disks)", ctx, n, m));
  if (c.writer.frames != c.engine.frame)
    throw Error(fmt::format("{}: damaged (writer at frame {}, engine at frame {})", ctx, c.writer.frames, c.engine.frame));
  return c;
}

}  // namespace hopperflow::io
