// Run files: write synthetic frames with RunWriter, read them back with
// RunReader, and check refusal of damaged, foreign and truncated files.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/core.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/run_reader.h"
#include "io/run_writer.h"
#include "scene/scene_values.h"
#include "tests/support/synthetic_frames.h"
#include "tests/support/temp_dir_test.h"

namespace fs = std::filesystem;
using namespace hopperflow;
using hopperflow::testdata::small_scene;
using hopperflow::testdata::synthetic_frame;

namespace {

class RunFileTest : public test::TempDirTest {
 protected:
  // Writes frames [0, frames) of the synthetic run; finishes if `complete`.
  fs::path write_run(const std::string& name, std::int64_t frames, bool complete, const SceneDesc& s,
                     bool force = false) {
    fs::path p = dir_ / name;
    testdata::write_synthetic_run(p, frames, s, complete, force);
    return p;
  }

  template <class F>
  static std::string error_of(F&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }

};

void expect_same_scene(const SceneDesc& a, const SceneDesc& b) {
  auto va = scene::scene_values(a), vb = scene::scene_values(b);
  ASSERT_EQ(va.size(), vb.size());
  for (std::size_t k = 0; k < va.size(); ++k) {
    EXPECT_EQ(va[k].key, vb[k].key);
    EXPECT_TRUE(va[k].value == vb[k].value) << va[k].key << ": " << scene::to_toml_value(va[k].value) << " vs "
                                            << scene::to_toml_value(vb[k].value);
  }
}

TEST_F(RunFileTest, RoundTripEveryMember) {
  SceneDesc s = small_scene();
  const std::int64_t frames = 30;
  fs::path p = write_run("run.h5", frames, true, s);
  EXPECT_TRUE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p.string() + ".part"));

  io::RunReader r(p);
  EXPECT_TRUE(r.status().complete);
  EXPECT_EQ(r.status().frames, frames);
  EXPECT_EQ(r.status().events, 30000u);
  EXPECT_DOUBLE_EQ(r.status().wall_seconds, 1.5);
  EXPECT_EQ(r.frame_count(), frames);
  EXPECT_EQ(r.particle_count(), s.n);
  EXPECT_DOUBLE_EQ(r.tau(), s.tau);
  EXPECT_EQ(r.radius(), testdata::synthetic_radius(s));
  EXPECT_EQ(r.species(), testdata::synthetic_species(s));
  expect_same_scene(r.scene(), s);
  EXPECT_EQ(r.grid().nx, 5);
  EXPECT_EQ(r.grid().ny, 10);

  std::vector<std::int64_t> want_traj;
  for (std::int64_t k = 0; k < frames; k += s.trajectory_every) want_traj.push_back(k);
  EXPECT_EQ(r.trajectory_frames(), want_traj);

  auto vy_all = r.read_field("vy", 0, frames);
  ASSERT_EQ(vy_all.size(), static_cast<std::size_t>(frames) * r.grid().size());
  auto ke = r.read_series("kinetic_energy");
  auto exits = r.read_series("exits");
  auto stress = r.read_system_stress();
  for (std::int64_t k = 0; k < frames; ++k) {
    Frame f = synthetic_frame(s, k);
    EXPECT_DOUBLE_EQ(r.frame_times()[k], f.time);
    EXPECT_EQ(r.read_collisions(k), f.collisions);
    EXPECT_EQ(r.has_pairs(k), k % s.pairs_every == 0);
    if (k % s.pairs_every == 0) EXPECT_EQ(r.read_pairs(k), f.pairs) << "frame " << k;
    else EXPECT_TRUE(r.read_pairs(k).empty());
    for (std::size_t b = 0; b < f.fields.vy.size(); ++b)
      ASSERT_EQ(vy_all[k * r.grid().size() + b], static_cast<float>(f.fields.vy[b]));
    EXPECT_EQ(ke[k], f.diag.kinetic_energy);
    EXPECT_EQ(exits[k], static_cast<double>(f.diag.exits));
    for (int c = 0; c < 4; ++c) EXPECT_EQ(stress[4 * k + c], f.diag.stress[c]);

    Frame g = r.read_frame(k);
    EXPECT_EQ(g.index, k);
    EXPECT_EQ(g.diag.collisions, f.diag.collisions);
    EXPECT_EQ(g.diag.reinsertions, f.diag.reinsertions);
    EXPECT_EQ(g.diag.window_collisions, f.diag.window_collisions);
    const std::vector<double>* want[] = {&f.fields.count, &f.fields.vx,  &f.fields.vy,  &f.fields.phi, &f.fields.sxx,
                                         &f.fields.sxy,   &f.fields.syx, &f.fields.syy, &f.fields.ncoll};
    const std::vector<double>* got[] = {&g.fields.count, &g.fields.vx,  &g.fields.vy,  &g.fields.phi, &g.fields.sxx,
                                        &g.fields.sxy,   &g.fields.syx, &g.fields.syy, &g.fields.ncoll};
    for (int m = 0; m < 9; ++m) {
      ASSERT_EQ(got[m]->size(), want[m]->size());
      for (std::size_t b = 0; b < want[m]->size(); ++b)
        ASSERT_EQ((*got[m])[b], static_cast<double>(static_cast<float>((*want[m])[b]))) << kFieldNames[m];
    }
    if (k % s.trajectory_every == 0) {
      auto pos = r.read_positions(k), vel = r.read_velocities(k);
      ASSERT_EQ(pos.size(), f.position.size());
      for (std::size_t i = 0; i < pos.size(); ++i) {
        EXPECT_EQ(pos[i].x, static_cast<double>(static_cast<float>(f.position[i].x)));
        EXPECT_EQ(vel[i].y, static_cast<double>(static_cast<float>(f.velocity[i].y)));
      }
      EXPECT_EQ(g.position.size(), f.position.size());
    } else {
      EXPECT_TRUE(g.position.empty());
      EXPECT_THROW(r.read_positions(k), Error);
    }
  }
  // Streaming a sub-range gives the same values as the whole.
  auto vy_part = r.read_field("vy", 10, 5);
  EXPECT_TRUE(std::equal(vy_part.begin(), vy_part.end(), vy_all.begin() + 10 * r.grid().size()));
  EXPECT_THROW(r.read_field("vy", 28, 5), Error);
  EXPECT_NE(error_of([&] { r.read_field("vz", 0, 1); }).find("'vz' is not a field"), std::string::npos);
  EXPECT_THROW(r.read_series("nonsense"), Error);
}

TEST_F(RunFileTest, SceneBuiltInCodeIsStoredAsCanonicalToml) {
  SceneDesc s = small_scene();
  s.toml_text.clear();  // as if built in code
  s.opening = 2.5;
  fs::path p = write_run("code.h5", 3, true, s);
  io::RunReader r(p);
  EXPECT_DOUBLE_EQ(r.scene().opening, 2.5);
  expect_same_scene(r.scene(), s);
}

TEST_F(RunFileTest, IncompleteRunKeepsEarlierFileAndIsReadable) {
  SceneDesc s = small_scene();
  fs::path p = dir_ / "run.h5";
  write_run("run.h5", 3, true, s);
  auto bytes = [&] {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string earlier = bytes();
  write_run("run.h5", 7, false, s, /*force=*/true);
  EXPECT_EQ(bytes(), earlier);  // never clobbered by an unfinished run

  io::RunReader r(p.string() + ".part");
  EXPECT_FALSE(r.status().complete);
  EXPECT_EQ(r.status().stop_reason, "test stop");
  EXPECT_EQ(r.frame_count(), 7);
  EXPECT_EQ(r.read_collisions(6), synthetic_frame(s, 6).collisions);
  EXPECT_EQ(r.trajectory_frames(), (std::vector<std::int64_t>{0, 4}));
}

TEST_F(RunFileTest, DestructorWithoutFinishLeavesIncompletePart) {
  SceneDesc s = small_scene();
  fs::path p = dir_ / "run.h5";
  {
    io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
    for (int k = 0; k < 3; ++k) w.append(synthetic_frame(s, k));
  }
  EXPECT_FALSE(fs::exists(p));
  io::RunReader r(p.string() + ".part");
  EXPECT_FALSE(r.status().complete);
  EXPECT_EQ(r.frame_count(), 3);
}

TEST_F(RunFileTest, RunningAndKilledWritersLeaveTheLastFlushReadable) {
  SceneDesc s = small_scene("");
  fs::path p = dir_ / "killed.h5";
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // child: write 75 frames, say so, and wait to be killed with the file open
    io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
    for (int k = 0; k < 75; ++k) w.append(synthetic_frame(s, k));
    char c = 1;
    if (write(ready[1], &c, 1) != 1) _exit(1);
    pause();
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  fs::path part = p.string() + ".part";
  for (bool killed : {false, true}) {
    if (killed) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
    io::RunReader r(part);  // while the writer holds the file, then after it died
    EXPECT_FALSE(r.status().complete);
    EXPECT_EQ(r.status().frames, 50);  // the writer flushes every 50 frames
    EXPECT_EQ(r.frame_count(), 50);
    EXPECT_EQ(r.read_collisions(49), synthetic_frame(s, 49).collisions);
    EXPECT_EQ(r.read_pairs(48), synthetic_frame(s, 48).pairs);
  }
  close(ready[0]), close(ready[1]);
}

TEST_F(RunFileTest, RunStoppedBeforeItsFirstFrameIsReadableAndEmpty) {
  SceneDesc s = small_scene();
  fs::path p = write_run("empty.h5", 0, false, s);
  io::RunReader r(p.string() + ".part");
  EXPECT_FALSE(r.status().complete);
  EXPECT_EQ(r.frame_count(), 0);
  EXPECT_TRUE(r.trajectory_frames().empty());
  EXPECT_TRUE(r.read_series("exits").empty());
  EXPECT_TRUE(r.read_field("vy", 0, 0).empty());
  EXPECT_THROW(r.read_collisions(0), Error);
}

TEST_F(RunFileTest, TruncatedFileIsRefused) {
  SceneDesc s = small_scene();
  fs::path p = write_run("cut.h5", 30, true, s);
  fs::resize_file(p, fs::file_size(p) / 2);
  std::string err = error_of([&] { io::RunReader r(p); });
  EXPECT_NE(err.find(p.string()), std::string::npos) << err;
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
}

TEST_F(RunFileTest, StatusClaimingMoreFramesThanStoredIsTruncated) {
  SceneDesc s = small_scene();
  fs::path p = write_run("short.h5", 12, true, s);
  {
    hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t g = H5Gopen2(f, "/parameters/status", H5P_DEFAULT);
    hid_t a = H5Aopen(g, "frames", H5P_DEFAULT);
    std::int64_t claimed = 200;
    H5Awrite(a, H5T_NATIVE_INT64, &claimed);
    H5Aclose(a), H5Gclose(g), H5Fclose(f);
  }
  std::string err = error_of([&] { io::RunReader r(p); });
  EXPECT_NE(err.find("truncated: /particles/hopper/collisions/step has 12 frames, status says 200"), std::string::npos)
      << err;
}

TEST_F(RunFileTest, ForeignFilesAreRefused) {
  fs::path text = dir_ / "notes.h5";
  { std::ofstream(text) << "just text\n"; }
  EXPECT_NE(error_of([&] { io::RunReader r(text); }).find("not an HDF5 file"), std::string::npos);

  fs::path plain = dir_ / "plain.h5";
  hid_t f = H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(H5Gcreate2(f, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Fclose(f);
  EXPECT_NE(error_of([&] { io::RunReader r(plain); }).find("not an H5MD file"), std::string::npos);

  fs::path h5md = dir_ / "other.h5";
  f = H5Fcreate(h5md.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(f, "h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t two = 2;
  int version[2] = {1, 1};
  hid_t sp = H5Screate_simple(1, &two, nullptr);
  hid_t a = H5Acreate2(g, "version", H5T_NATIVE_INT, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT, version);
  H5Aclose(a), H5Sclose(sp), H5Gclose(g), H5Fclose(f);
  EXPECT_EQ(error_of([&] { io::RunReader r(h5md); }),
            fmt::format("{}: not a hopperflow run file (no /parameters/status)", h5md.string()));

  EXPECT_NE(error_of([&] { io::RunReader r(dir_ / "missing.h5"); }).find("no such file"), std::string::npos);
}

TEST_F(RunFileTest, UnwritablePathIsAClearError) {
  SceneDesc s = small_scene();
  auto make = [&](const fs::path& p) { io::RunWriter w(p, s, testdata::synthetic_radius(s), testdata::synthetic_species(s)); };
  std::string err = error_of([&] { make("/proc/hopper-no-such-dir/run.h5"); });
  EXPECT_NE(err.find("/proc/hopper-no-such-dir"), std::string::npos) << err;
  err = error_of([&] { make(dir_); });
  EXPECT_NE(err.find("is a directory"), std::string::npos) << err;
}

TEST_F(RunFileTest, SameFramesGiveIdenticalFiles) {
  SceneDesc s = small_scene();
  fs::path a = write_run("a.h5", 20, true, s), b = write_run("b.h5", 20, true, s);
  io::RunReader ra(a), rb(b);
  EXPECT_EQ(ra.read_field("syy", 0, 20), rb.read_field("syy", 0, 20));
  EXPECT_EQ(ra.read_series("events"), rb.read_series("events"));
  // No timestamps are stored, so the files are byte-identical too.
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  std::string ba((std::istreambuf_iterator<char>(fa)), {}), bb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(ba.size(), bb.size());
  EXPECT_TRUE(ba == bb);
}

TEST_F(RunFileTest, FramesOutOfOrderAreRejected) {
  SceneDesc s = small_scene();
  io::RunWriter w(dir_ / "x.h5", s, testdata::synthetic_radius(s), testdata::synthetic_species(s));
  w.append(synthetic_frame(s, 0));
  EXPECT_THROW(w.append(synthetic_frame(s, 2)), Error);
}

}  // namespace
