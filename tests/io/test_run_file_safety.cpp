// Run files under hostile conditions: a second writer of the same path,
// files that must not be replaced, a full file system, SIGKILL at random
// moments, damaged contents and a FIFO in place of a file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/error.h"
#include "io/hdf5_crash_guard.h"
#include "io/run_reader.h"
#include "io/run_writer.h"
#include "tests/support/synthetic_frames.h"
#include "tests/support/temp_dir_test.h"

namespace fs = std::filesystem;
using namespace hopperflow;
using hopperflow::testdata::small_scene;
using hopperflow::testdata::synthetic_frame;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Reads everything a command could read; throws on the first damaged value.
void read_everything(const io::RunReader& r) {
  for (std::int64_t k = 0; k < r.frame_count(); ++k) {
    r.read_frame(k);
  }
  for (const char* s : {"kinetic_energy", "exits", "events"}) r.read_series(s);
  r.read_system_stress();
}

// How a child process running `body` ends: its wait status and its stderr.
struct ChildEnding {
  int status = 0;
  std::string stderr_text;
};
ChildEnding ending_of(const std::function<void()>& body) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    dup2(fds[1], STDERR_FILENO);
    try {
      body();
    } catch (const std::exception& x) {  // an uncaught exception ends the child as it would a program
      std::fprintf(stderr, "uncaught exception: %s\n", x.what());
      std::abort();
    }
    _exit(0);
  }
  close(fds[1]);
  ChildEnding e;
  char buffer[4096];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) e.stderr_text.append(buffer, static_cast<std::size_t>(n));
  close(fds[0]);
  waitpid(pid, &e.status, 0);
  return e;
}

class RunFileSafety : public test::TempDirTest {
 protected:
  fs::path write_run(const std::string& name, std::int64_t frames, const SceneDesc& s, bool force = false) {
    fs::path p = dir_ / name;
    testdata::write_synthetic_run(p, frames, s, true, force);
    return p;
  }
};

TEST_F(RunFileSafety, SecondWriterOfTheSamePathIsRefusedAndChangesNothing) {
  SceneDesc s = small_scene();
  fs::path p = dir_ / "run.h5", part = p.string() + ".part";
  io::RunWriter first(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
  for (int k = 0; k < 60; ++k) first.append(synthetic_frame(s, k));  // flushed at 50
  const std::string before = slurp(part);
  // A second writer in another process (as a second `hopper run` would be).
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::string err = error_of([&] { io::RunWriter second(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s), true); });
    _exit(err.find("is being written by another process") != std::string::npos ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(slurp(part), before);  // not a byte changed
  for (int k = 60; k < 70; ++k) first.append(synthetic_frame(s, k));
  io::RunStatus st;
  st.frames = 70;
  first.finish(st);
  io::RunReader r(p);
  EXPECT_TRUE(r.status().complete);
  EXPECT_EQ(r.frame_count(), 70);
  EXPECT_EQ(r.read_collisions(69), synthetic_frame(s, 69).collisions);
}

TEST_F(RunFileSafety, OnlyRunFilesAreReplacedAndOnlyWithForce) {
  SceneDesc s = small_scene();
  auto make = [&](const fs::path& p, bool force) {
    io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s), force);
  };
  // A text file (a scene, notes) is never replaced, --force or not.
  fs::path text = dir_ / "scene.toml";
  { std::ofstream(text) << "version = 1\n"; }
  for (bool force : {false, true}) {
    std::string err = error_of([&] { make(text, force); });
    EXPECT_NE(err.find("is not a hopperflow run file: refusing to replace it"), std::string::npos) << err;
  }
  EXPECT_EQ(slurp(text), "version = 1\n");
  EXPECT_FALSE(fs::exists(text.string() + ".part"));

  // A complete run is replaced only with force.
  fs::path run = write_run("run.h5", 5, s);
  const std::string done = slurp(run);
  std::string err = error_of([&] { make(run, false); });
  EXPECT_NE(err.find("already holds a run: pass --force"), std::string::npos) << err;
  EXPECT_EQ(slurp(run), done);
  write_run("run.h5", 7, s, /*force=*/true);
  EXPECT_EQ(io::RunReader(run).frame_count(), 7);

  // An interrupted run's .part is kept unless forced.
  fs::path cut = dir_ / "cut.h5";
  {
    io::RunWriter w(cut, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
    for (int k = 0; k < 3; ++k) w.append(synthetic_frame(s, k));
  }
  const std::string partial = slurp(cut.string() + ".part");
  err = error_of([&] { make(cut, false); });
  EXPECT_NE(err.find("holds the frames of an interrupted run"), std::string::npos) << err;
  EXPECT_EQ(slurp(cut.string() + ".part"), partial);
}

// What a .part left by a failed write must hold: not complete, exactly the
// frames of its last flush, all readable. Returns "" or what is wrong.
std::string check_left_part(const fs::path& part, const SceneDesc& s) {
  std::string wrong;
  std::string err = error_of([&] {
    io::RunReader r(part);
    if (r.status().complete || r.frame_count() != r.status().frames || r.frame_count() % 50 != 0)
      wrong = fmt::format("complete = {}, {} frames, status says {}", r.status().complete, r.frame_count(),
                          r.status().frames);
    read_everything(r);
    for (std::int64_t k = 0; k < r.frame_count(); ++k)
      if (r.read_collisions(k) != synthetic_frame(s, k).collisions) wrong = fmt::format("frame {} differs", k);
  });
  return err != "(no error)" ? err : wrong;
}

// Writes frames to `p` until a write fails; exit status 0 if the failure names
// the .part and contains `cause`, 1 if it does not, 2 if nothing failed.
[[noreturn]] void write_until_full(const fs::path& p, const SceneDesc& s, const char* cause) {
  try {
    io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
    for (int k = 0; k < 100000; ++k) w.append(synthetic_frame(s, k));
    io::RunStatus st;
    st.frames = 100000;
    w.finish(st);
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.find(cause) == std::string::npos || what.find(p.string() + ".part") == std::string::npos) {
      std::fprintf(stderr, "%s\n", what.c_str());
      _exit(1);
    }
    _exit(0);
  }
  _exit(2);
}

// A full file system, made by a file-size limit (RLIMIT_FSIZE) in a child, at
// many sizes so that the failing write falls inside flushes too: the failing
// write throws, the .part is never renamed, and it reopens with the frames of
// its last flush.
TEST_F(RunFileSafety, FullFileSystemStopsTheWriterAndNeverCompletes) {
  SceneDesc s = small_scene();
  int with_frames = 0;
  for (rlim_t limit = 16 * 1024; limit <= 1024 * 1024; limit += 21 * 1024) {
    fs::path p = dir_ / fmt::format("full{}.h5", limit), part = p.string() + ".part";
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      signal(SIGXFSZ, SIG_IGN);
      rlimit lim{limit, limit};
      setrlimit(RLIMIT_FSIZE, &lim);
      write_until_full(p, s, "File too large");
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "limit " << limit << ": 1: the message lacks the file or the cause, 2: no failure";
    EXPECT_FALSE(fs::exists(p));
    ASSERT_TRUE(fs::exists(part));
    const std::string wrong = check_left_part(part, s);
    if (wrong.find("killed before its first flush") == std::string::npos) {
      EXPECT_EQ(wrong, "") << "limit " << limit;
      with_frames += wrong.empty() && io::RunReader(part).frame_count() > 0;
    }
  }
  EXPECT_GT(with_frames, 10);
}

// A really full file system: small tmpfs file systems, mounted in a private
// mount namespace of a child (skipped where mounting is not allowed). The
// writer fails with the system's message; the .part left on the full file
// system reopens with exactly the frames of its last flush.
TEST_F(RunFileSafety, FullTmpfsLeavesAPartThatReopens) {
  SceneDesc s = small_scene();
  const fs::path mnt = dir_ / "small";
  fs::create_directories(mnt);
  constexpr int kNoMount = 77;
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    if (unshare(CLONE_NEWNS) != 0 || mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) _exit(kNoMount);
    std::string report;
    for (int kib = 64; kib <= 1024; kib += 32) {
      if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, fmt::format("size={}k", kib).c_str()) != 0) _exit(kNoMount);
      const fs::path p = mnt / "full.h5";
      pid_t writer = fork();
      if (writer == 0) write_until_full(p, s, "No space left on device");
      int ws = 0;
      waitpid(writer, &ws, 0);
      std::string wrong = !WIFEXITED(ws) || WEXITSTATUS(ws) != 0 ? "the writer did not fail with its cause"
                                                                  : check_left_part(p.string() + ".part", s);
      if (wrong.find("killed before its first flush") != std::string::npos) wrong.clear();
      if (!wrong.empty()) report += fmt::format("{} KiB: {}\n", kib, wrong);
      umount(mnt.c_str());
    }
    if (write(fds[1], report.data(), report.size()) != static_cast<ssize_t>(report.size())) _exit(3);
    _exit(0);
  }
  close(fds[1]);
  std::string report;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) report.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == kNoMount) GTEST_SKIP() << "mounting a tmpfs is not allowed here";
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(report, "");
}

// SIGKILL at random moments of a writer that flushes every 50 frames: every
// .part opens and every frame up to the last flush reads back exactly.
TEST_F(RunFileSafety, KillAtRandomMomentsKeepsEveryFlushedFrame) {
  SceneDesc s = small_scene("[fields]\nbox = 0.5\n");
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_us(2'000, 1'000'000);
  int with_frames = 0;
  for (int trial = 0; trial < 16; ++trial) {
    fs::path p = dir_ / fmt::format("k{}.h5", trial), part = p.string() + ".part";
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
      for (int k = 0;; ++k) w.append(synthetic_frame(s, k));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    if (!fs::exists(part) || fs::file_size(part) == 0) continue;  // killed before the file was created
    std::string err = error_of([&] {
      io::RunReader r(part);
      EXPECT_FALSE(r.status().complete);
      EXPECT_EQ(r.frame_count(), r.status().frames) << part;
      EXPECT_EQ(r.status().frames % 50, 0);
      read_everything(r);
      for (std::int64_t k = 0; k < r.frame_count(); ++k)
        ASSERT_EQ(r.read_collisions(k), synthetic_frame(s, k).collisions) << part << " frame " << k;
      if (r.frame_count() > 0) {
        ++with_frames;
        const std::int64_t last = r.frame_count() - 1;
        EXPECT_EQ(r.read_field("vy", last, 1).size(), r.grid().size());
      }
    });
    // Killed inside the writer's first moments: the reader says exactly that.
    if (err != "(no error)") {
      EXPECT_NE(err.find("killed before its first flush"), std::string::npos) << err;
    }
  }
  EXPECT_GT(with_frames, 3);
}

// Every write system call of this process, counted, so that a child can be
// killed right after any chosen one of them: inside a flush as well as between
// flushes, and in the middle of one write (Linux may cut a write short when a
// fatal signal arrives). HDF5's file driver writes with pwrite.
std::atomic<long> g_writes{0};
long g_kill_after = 0;          // SIGKILL after this many writes; 0: never
bool g_cut_last = false;        // of that last write, only the first half

}  // namespace

extern "C" ssize_t pwrite(int fd, const void* buf, std::size_t n, off_t offset) {
  const long k = ++g_writes;
  if (g_kill_after > 0 && k == g_kill_after) {
    if (syscall(SYS_pwrite64, fd, buf, g_cut_last ? n / 2 : n, offset) < 0) _exit(2);
    raise(SIGKILL);
  }
  return syscall(SYS_pwrite64, fd, buf, n, offset);
}

namespace {

// SIGKILL after each write of a writer's first flushes (every one of them,
// inside flushes and between; every other one cut in half): every .part
// either says nothing was flushed yet (killed inside the first flush) or reads
// back exactly the frames of the last completed flush.
TEST_F(RunFileSafety, KillAfterAnyWriteKeepsEveryFlushedFrame) {
  SceneDesc s = small_scene("[fields]\nbox = 2\n");
  constexpr int kFrames = 110, kEvery = 50;  // flushes at frames 50 and 100
  const auto write_frames = [&](const fs::path& p) {
    io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
    for (int k = 0; k < kFrames; ++k) w.append(synthetic_frame(s, k));
  };
  // A complete pass, counting writes: where each flush ends.
  std::vector<long> flushed_at;  // write count when flush m (m = 0: the constructor's) returned
  {
    fs::path p = dir_ / "count.h5";
    const long w0 = g_writes;
    io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
    flushed_at.push_back(g_writes - w0);
    for (int k = 0; k < kFrames; ++k) {
      w.append(synthetic_frame(s, k));
      if ((k + 1) % kEvery == 0) flushed_at.push_back(g_writes - w0);
    }
  }
  const long last = flushed_at.back();
  ASSERT_GT(last, 10);
  int trials = 0, none_flushed = 0;
  for (long kill_after = 1; kill_after <= last; ++kill_after) {
    const bool half = kill_after % 2 == 0;
    fs::path p = dir_ / fmt::format("w{}{}.h5", kill_after, half ? "h" : ""), part = p.string() + ".part";
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      g_writes = 0;
      g_kill_after = kill_after;
      g_cut_last = half;
      write_frames(p);
      _exit(3);  // not reached: the kill comes first
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "write " << kill_after;
    ++trials;
    // Flushes committed before the kill (a flush commits after its last write).
    const auto done = std::lower_bound(flushed_at.begin(), flushed_at.end(), kill_after) - flushed_at.begin();
    std::string err = error_of([&] {
      io::RunReader r(part);
      EXPECT_FALSE(r.status().complete);
      EXPECT_EQ(r.frame_count(), r.status().frames) << part;
      // Exactly the frames of the last committed flush.
      EXPECT_EQ(r.frame_count(), std::max<std::int64_t>(done - 1, 0) * kEvery) << part;
      read_everything(r);
      for (std::int64_t k = 0; k < r.frame_count(); ++k) {
        ASSERT_EQ(r.read_collisions(k), synthetic_frame(s, k).collisions) << part << " frame " << k;
        ASSERT_EQ(r.read_field("phi", k, 1).front(), static_cast<float>(synthetic_frame(s, k).fields.phi.front()));
        ASSERT_EQ(r.has_pairs(k), k % 2 == 0) << part << " frame " << k;
        if (k % 2 == 0) {
          ASSERT_EQ(r.read_pairs(k), synthetic_frame(s, k).pairs) << part << " frame " << k;
        }
      }
    });
    if (err != "(no error)") {
      EXPECT_EQ(done, 0) << "killed after write " << kill_after << (half ? " (half written)" : "")
                         << ", after flush " << done - 1 << ": " << err;
      EXPECT_NE(err.find("killed before its first flush"), std::string::npos) << err;
      ++none_flushed;
    }
    fs::remove(part);
  }
  RecordProperty("kills", trials);
  EXPECT_LT(none_flushed, trials / 4);
}

// Reading a .part while its writer runs and flushes: every read either
// succeeds with the right values or says that a running writer changed the
// file (never "damaged" alone, never a wrong value).
TEST_F(RunFileSafety, ReadingAPartWhileItIsWrittenSucceedsOrSaysWhy) {
  SceneDesc s = small_scene("[fields]\nbox = 0.5\n");
  fs::path p = dir_ / "live.h5", part = p.string() + ".part";
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
    for (int k = 0;; ++k) w.append(synthetic_frame(s, k));
  }
  int read_ok = 0, said_live = 0;
  // At least 3 s, and until a flushed frame was read (a sanitizer build writes slowly).
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < start + std::chrono::seconds(3) ||
         (read_ok == 0 && std::chrono::steady_clock::now() < start + std::chrono::seconds(120))) {
    std::string err = error_of([&] {
      io::RunReader r(part);
      read_everything(r);
      for (std::int64_t k = std::max<std::int64_t>(r.frame_count() - 3, 0); k < r.frame_count(); ++k)
        ASSERT_EQ(r.read_collisions(k), synthetic_frame(s, k).collisions) << "frame " << k;
      read_ok += r.frame_count() > 0;
    });
    if (err == "(no error)") continue;
    if (err.find("no such file") != std::string::npos || err.find("empty file") != std::string::npos) continue;
    EXPECT_NE(err.find("is being written by a running hopper run"), std::string::npos) << err;
    ++said_live;
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  RecordProperty("reads_ok", read_ok);
  RecordProperty("reads_refused", said_live);
  EXPECT_GT(read_ok, 0);
}

TEST_F(RunFileSafety, AFifoIsRefusedWithoutBlocking) {
  fs::path fifo = dir_ / "pipe.h5";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  std::string err = error_of([&] { io::RunReader r(fifo); });
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  // And a FIFO as the output's .part is not written into.
  fs::path out = dir_ / "out.h5";
  ASSERT_EQ(mkfifo((out.string() + ".part").c_str(), 0600), 0);
  SceneDesc s = small_scene();
  err = error_of([&] { io::RunWriter w(out, s, testdata::synthetic_radius(s), testdata::synthetic_species(s)); });
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
}

// One damage per row: (dataset, how it is damaged). Each damaged copy of a
// good run is refused with the dataset's name, by opening or by reading.
struct Damage {
  const char* dataset;
  std::function<void(hid_t file)> apply;
};

template <class T>
void overwrite(hid_t file, const char* path, hid_t mem_type, std::vector<hsize_t> start, T value) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  ASSERT_GE(d, 0) << path;
  hid_t space = H5Dget_space(d);
  std::vector<hsize_t> count(start.size(), 1);
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  hid_t mem = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
  ASSERT_GE(H5Dwrite(d, mem_type, mem, space, H5P_DEFAULT, &value), 0) << path;
  H5Sclose(mem), H5Sclose(space), H5Dclose(d);
}

TEST_F(RunFileSafety, DamagedFilesAreRefusedNamingTheDataset) {
  SceneDesc s = small_scene();
  fs::path good = write_run("good.h5", 12, s);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const float fnan = std::numeric_limits<float>::quiet_NaN();
  const char* pos = "/particles/hopper/position/value";
  const std::vector<Damage> table = {
      {"/hopperflow/pairs/i", [](hid_t f) { overwrite<std::uint32_t>(f, "/hopperflow/pairs/i", H5T_NATIVE_UINT32, {0}, 50); }},
      {"/hopperflow/pairs/i", [](hid_t f) { overwrite<std::uint32_t>(f, "/hopperflow/pairs/j", H5T_NATIVE_UINT32, {0}, 4000); }},
      {"/hopperflow/pairs/offset", [](hid_t f) { overwrite<std::int64_t>(f, "/hopperflow/pairs/offset", H5T_NATIVE_INT64, {2}, 1); }},
      {"/hopperflow/pairs/offset", [](hid_t f) { overwrite<std::int64_t>(f, "/hopperflow/pairs/offset", H5T_NATIVE_INT64, {0}, 5); }},
      {"/particles/hopper/species", [](hid_t f) { overwrite<int>(f, "/particles/hopper/species", H5T_NATIVE_INT, {3}, 7); }},
      {"/particles/hopper/species", [](hid_t f) { overwrite<int>(f, "/particles/hopper/species", H5T_NATIVE_INT, {3}, -1); }},
      {"/particles/hopper/radius", [](hid_t f) { overwrite<double>(f, "/particles/hopper/radius", H5T_NATIVE_DOUBLE, {1}, -0.5); }},
      {"/particles/hopper/radius", [=](hid_t f) { overwrite<double>(f, "/particles/hopper/radius", H5T_NATIVE_DOUBLE, {1}, nan); }},
      {"/particles/hopper/radius", [](hid_t f) { overwrite<double>(f, "/particles/hopper/radius", H5T_NATIVE_DOUBLE, {1}, 1e30); }},
      {pos, [=](hid_t f) { overwrite<float>(f, pos, H5T_NATIVE_FLOAT, {1, 4, 0}, fnan); }},
      {pos, [=](hid_t f) { overwrite<double>(f, pos, H5T_NATIVE_DOUBLE, {0, 2, 1}, inf); }},
      {"/particles/hopper/box/edges", [](hid_t f) { overwrite<double>(f, "/particles/hopper/box/edges", H5T_NATIVE_DOUBLE, {0}, 0.0); }},
      {"/particles/hopper/box/edges", [=](hid_t f) { overwrite<double>(f, "/particles/hopper/box/edges", H5T_NATIVE_DOUBLE, {1}, nan); }},
      {"/particles/hopper/collisions/time", [=](hid_t f) { overwrite<double>(f, "/particles/hopper/collisions/time", H5T_NATIVE_DOUBLE, {5}, nan); }},
      {"/particles/hopper/collisions/time", [](hid_t f) { overwrite<double>(f, "/particles/hopper/collisions/time", H5T_NATIVE_DOUBLE, {5}, 0.0); }},
      {"/particles/hopper/collisions/step", [](hid_t f) { overwrite<std::int64_t>(f, "/particles/hopper/collisions/step", H5T_NATIVE_INT64, {4}, 9); }},
      {"/particles/hopper/position/step", [](hid_t f) { overwrite<std::int64_t>(f, "/particles/hopper/position/step", H5T_NATIVE_INT64, {1}, 0); }},
      {"/observables/field_vy/value", [=](hid_t f) { overwrite<float>(f, "/observables/field_vy/value", H5T_NATIVE_FLOAT, {3, 2, 1}, fnan); }},
      {"/observables/exits/value", [=](hid_t f) { overwrite<double>(f, "/observables/exits/value", H5T_NATIVE_DOUBLE, {2}, nan); }},
      {"/observables/exits/value", [](hid_t f) {
         hid_t d = H5Dopen2(f, "/observables/exits/value", H5P_DEFAULT);
         const hsize_t rows = hsize_t{1} << 40;  // an extent no file of this size can hold
         ASSERT_GE(H5Dset_extent(d, &rows), 0);
         H5Dclose(d);
       }},
      {"/observables/system_stress/value", [=](hid_t f) { overwrite<double>(f, "/observables/system_stress/value", H5T_NATIVE_DOUBLE, {2, 1, 0}, inf); }},
  };
  for (std::size_t row = 0; row < table.size(); ++row) {
    fs::path p = dir_ / fmt::format("damaged{}.h5", row);
    fs::copy_file(good, p);
    hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    table[row].apply(f);
    H5Fclose(f);
    std::string err = error_of([&] { read_everything(io::RunReader(p)); });
    EXPECT_NE(err.find(p.string()), std::string::npos) << "row " << row << ": " << err;
    EXPECT_NE(err.find(table[row].dataset), std::string::npos) << "row " << row << ": " << err;
  }
  EXPECT_EQ(error_of([&] { read_everything(io::RunReader(good)); }), "(no error)");
}

// Inputs the run-file fuzzer found (fuzz/corpus/run/regression-*.h5): each is
// refused naming its dataset, before HDF5 allocates what the damage claims
// (a float of 2^29 bytes made it take 600 MB for a 130 KB file).
TEST_F(RunFileSafety, FuzzerFindingsAreRefusedWithoutAllocatingTheirClaims) {
  const std::vector<std::pair<const char*, const char*>> findings = {
      {"regression-huge-extent.h5", "damaged: /particles/hopper/radius"},
      {"regression-huge-header.h5", "not a hopperflow run file"},
      {"regression-huge-type.h5", "damaged: /particles/hopper/box/edges has numbers of 536870920 bytes each"},
  };
  for (const auto& [file, says] : findings) {
    const std::string err = error_of([&] { read_everything(io::RunReader(fs::path(HOPPER_FUZZ_CORPUS) / file)); });
    EXPECT_NE(err.find(says), std::string::npos) << file << ": " << err;
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  EXPECT_LT(u.ru_maxrss / 1024.0, 300.0) << "peak resident MiB";
}

// A quick, bounded mutation test: run files with random bytes overwritten are
// read completely or refused with an error, each in a child process within
// 10 s; the one other allowed ending is a fault inside libhdf5, contained by
// the crash guard (exit status 1 and its message). The fuzz targets
// (fuzz/, ctest -L validate) search far more widely.
TEST_F(RunFileSafety, ByteMutatedRunFilesAreReadOrRefused) {
  SceneDesc s = small_scene();
  const fs::path good = write_run("good.h5", 12, s);
  const std::string bytes = slurp(good);
  std::mt19937 rng(2026);
  std::uniform_int_distribution<std::size_t> where(0, bytes.size() - 1);
  std::uniform_int_distribution<int> how_many(1, 16), value(0, 255);
  int refused = 0, read = 0, contained = 0;
  for (int mutant = 0; mutant < 400; ++mutant) {
    std::string damaged = bytes;
    for (int n = how_many(rng); n > 0; --n) damaged[where(rng)] = static_cast<char>(value(rng));
    const fs::path p = dir_ / fmt::format("mutant{}.h5", mutant);
    std::ofstream(p, std::ios::binary) << damaged;
    const ChildEnding e = ending_of([&] {
      alarm(10);
      const std::string err = error_of([&] { read_everything(io::RunReader(p)); });
      _exit(err == "(no error)" ? 0 : 2);
    });
    const bool ok_exit = WIFEXITED(e.status) && (WEXITSTATUS(e.status) == 0 || WEXITSTATUS(e.status) == 2);
    const bool guard = WIFEXITED(e.status) && WEXITSTATUS(e.status) == 1 &&
                       e.stderr_text.find(p.string() + ": damaged: the HDF5 library crashed reading it") != std::string::npos;
    EXPECT_TRUE(ok_exit || guard) << "mutant " << mutant << ": wait status " << e.status << "\n" << e.stderr_text;
    if (ok_exit) (WEXITSTATUS(e.status) == 0 ? read : refused) += 1;
    if (guard) ++contained;
    fs::remove(p);
  }
  EXPECT_GT(refused, 20);  // the mutants do reach the checks
  RecordProperty("read", read), RecordProperty("refused", refused), RecordProperty("contained", contained);
}

// A damaged file on which libhdf5 1.10.8 itself crashes (a null read inside
// H5F__accum_read, found by the run-file fuzzer): the process ends with exit
// status 1 and a message naming the file, not with "Segmentation fault".
TEST(RunFileSafetyDeathTest, AFileLibhdf5CrashesOnIsRefusedNamingIt) {
  const fs::path file = fs::path(HOPPER_TEST_DATA) / "damaged-hdf5-crash.h5";
  EXPECT_EXIT(io::RunReader r(file), testing::ExitedWithCode(1),
              "damaged-hdf5-crash.h5: damaged: the HDF5 library crashed reading it");
  // A chunk dimension of 0: an integer division by zero inside H5D__chunk_set_info (SIGFPE).
  EXPECT_EXIT(io::RunReader r(fs::path(HOPPER_TEST_DATA) / "damaged-hdf5-fpe.h5"), testing::ExitedWithCode(1),
              "damaged-hdf5-fpe.h5: damaged: the HDF5 library crashed reading it");
  // Guards are per thread: another thread's guard coming and going while this
  // thread reads leaves this thread's guard in force.
  EXPECT_EXIT(
      {
        const std::string outer_message = io::Hdf5CrashGuard::message_for(file);
        io::Hdf5CrashGuard outer(outer_message);
        const std::string other_message = io::Hdf5CrashGuard::message_for("other-thread.h5");
        std::thread([&] { io::Hdf5CrashGuard other(other_message); }).join();
        io::RunReader r(file);
      },
      testing::ExitedWithCode(1), "damaged-hdf5-crash.h5: damaged: the HDF5 library crashed reading it");
  // A crash outside a guarded read, or in the project's own code while a guard
  // is alive (a null read here, a signal raised through the C library), is not
  // blamed on the file: it crashes (a signal, or a sanitizer's report).
  const std::string message = io::Hdf5CrashGuard::message_for("guarded.h5");
  const std::vector<std::pair<const char*, std::function<void()>>> crashes = {
      {"outside a guard",
       [] {
         io::RunReader good(fs::path(HOPPER_TEST_DATA) / "layout2.h5");
         raise(SIGSEGV);
       }},
      {"a null read under a guard",
       [&] {
         io::Hdf5CrashGuard guard(message);
         int* volatile null = nullptr;
         std::printf("%d\n", *null);
       }},
      {"SIGFPE raised under a guard",
       [&] {
         io::Hdf5CrashGuard guard(message);
         raise(SIGFPE);
       }},
  };
  for (const auto& [what, body] : crashes) {
    const ChildEnding e = ending_of(body);
    const bool crashed = WIFSIGNALED(e.status) || e.stderr_text.find("Sanitizer") != std::string::npos ||
                         e.stderr_text.find("runtime error") != std::string::npos;
    EXPECT_TRUE(crashed) << what << ": wait status " << e.status << "\n" << e.stderr_text;
    EXPECT_EQ(e.stderr_text.find("the HDF5 library crashed"), std::string::npos) << what << ": " << e.stderr_text;
  }
}

}  // namespace
