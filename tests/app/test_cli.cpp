// End-to-end tests of `hopper run` / `hopper info` through the built binary.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "analysis/tables.h"
#include "io/run_reader.h"
#include "tests/app/cli_support.h"
#include "tests/support/temp_dir_test.h"

extern char** environ;
namespace fs = std::filesystem;
using namespace hopperflow;

namespace {

using test::Result;
Result sh(const std::string& args) { return test::hopper(args); }
using test::tiny_scene;

class Cli : public test::TempDirTest {
 protected:
  fs::path write_scene(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
};

// The run file, `info --json` and `--version` name the commit and build flags of the hopper.
TEST_F(Cli, RunFileAndVersionCarryTheCommit) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(0.5));
  fs::path out = dir_ / "run.h5";
  ASSERT_EQ(sh(fmt::format("run {} -o {} --quiet", scene.string(), out.string())).status, 0);
  Result info = sh(fmt::format("info {} --json", out.string()));
  ASSERT_EQ(info.status, 0) << info.output;
  const auto j = nlohmann::json::parse(info.output);
  const std::string commit = j["creator"]["commit"].get<std::string>();
  EXPECT_TRUE(commit == "unknown" || (commit.size() == 40 && commit.find_first_not_of("0123456789abcdef") == std::string::npos))
      << commit;
  EXPECT_EQ(j["creator"], j["reader"]);  // written and read by this very binary
  EXPECT_NE(j["creator"]["build_flags"].get<std::string>().find("-ffp-contract=off"), std::string::npos);
  EXPECT_EQ(io::RunReader(out).creator().commit, commit);
  Result version = sh("--version");
  EXPECT_EQ(version.output.rfind("hopperflow 0.1.0\ncommit " + commit, 0), 0u) << version.output;
}

TEST_F(Cli, RunThenInfoAgree) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(5.0));
  fs::path out = dir_ / "runs" / "tiny.h5";  // the directory is created
  Result run = sh(fmt::format("run {} -o {}", scene.string(), out.string()));
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("hopper run: scene 'tiny'"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".part"));

  Result info = sh(fmt::format("info {} --json", out.string()));
  ASSERT_EQ(info.status, 0) << info.output;
  auto j = nlohmann::json::parse(info.output);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["particles"].get<int>(), 80);
  EXPECT_EQ(j["frames"].get<int>(), 100);  // duration / tau
  EXPECT_NEAR(j["time"].get<double>(), 5.0, 1e-9);
  EXPECT_GT(j["collisions"].get<double>(), 0);
  EXPECT_GE(j["events"].get<double>(), j["collisions"].get<double>());
  EXPECT_EQ(j["exits"].get<std::uint64_t>(), j["reinsertions"].get<std::uint64_t>());
  EXPECT_GT(j["events_per_second"].get<double>(), 0);
  EXPECT_LT(j["mean_vy"].get<double>(), 0);  // it flows down
  EXPECT_EQ(j["mean_vy_over"].get<std::string>(), "frames after discard");

  Result text = sh(fmt::format("info {}", out.string()));
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_NE(text.output.find("complete run of scene 'tiny'"), std::string::npos) << text.output;
}

// A pile that never reaches the analysis region has no flow velocity there:
// info says so (JSON null) instead of printing v_y = 0 as if it were measured.
TEST_F(Cli, InfoSaysWhenNoDiskWasInTheRegion) {
  fs::path scene = write_scene("pile.toml", "version = 1\n[particles]\nn = 20\n[box]\nwidth = 10\nheight = 36\n"
                                            "[hopper]\nbase = \"closed\"\n[init]\nfill_height = 5\n"
                                            "[run]\nduration = 2\ntau = 0.1\n"
                                            "[analysis]\ndiscard = 0\nregion_y = [30, 35]\n");
  fs::path out = dir_ / "pile.h5";
  ASSERT_EQ(sh(fmt::format("run {} -o {}", scene.string(), out.string())).status, 0);
  Result info = sh(fmt::format("info {} --json", out.string()));
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_TRUE(nlohmann::json::parse(info.output)["mean_vy"].is_null()) << info.output;
  Result text = sh(fmt::format("info {}", out.string()));
  EXPECT_NE(text.output.find("no disk in the region"), std::string::npos) << text.output;
}

// bench --json: its documented contract (a collisions_per_second per scene) and
// work counters that obey the event loop's bookkeeping — every collision
// re-predicts both disks, so at least 2 scans and 1 event per collision.
TEST_F(Cli, BenchJsonReportsRatesAndWorkPerCollision) {
  Result bench = sh("bench --quick --scene gas_1000 --repeats 1 --neighbour-box 0.3 --json");
  ASSERT_EQ(bench.status, 0) << bench.output;
  const auto j = nlohmann::json::parse(bench.output);
  ASSERT_EQ(j["scenes"].size(), 1u);
  const auto& gas = j["scenes"][0];
  EXPECT_EQ(gas["name"], "gas_1000");
  EXPECT_EQ(gas["particles"].get<int>(), 1000);
  EXPECT_EQ(gas["neighbour_box"].get<double>(), 0.3);
  EXPECT_GT(gas["collisions_per_second"].get<double>(), 0);
  EXPECT_GE(gas["predictions_per_collision"].get<double>(), 2.0);
  EXPECT_GE(gas["events_per_collision"].get<double>(), 1.0);
  EXPECT_LT(gas["engine_bytes_per_disk"].get<double>(), 1024);  // the 1 KiB per disk memory target
  Result bad = sh("bench --quick --scene gas_1000 --neighbour-box 0.6");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--neighbour-box"), std::string::npos) << bad.output;
}

// u_cut = 0 with dissipation removes the guard against inelastic collapse:
// run says so (and still runs); an elastic scene with u_cut = 0 gets no note.
TEST_F(Cli, RunNotesInelasticCollapseRiskOfZeroUCut) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(0.5));
  auto run_without_cutoff = [&](const std::string& sets, const std::string& out) {
    return sh(fmt::format("run {} -o {} -q --set collisions.u_cut=0 {}", scene.string(), (dir_ / out).string(), sets));
  };
  Result inelastic = run_without_cutoff("", "a.h5");
  EXPECT_EQ(inelastic.status, 0) << inelastic.output;
  EXPECT_NE(inelastic.output.find("collisions.u_cut = 0 with collisions.restitution = 0.8 < 1"), std::string::npos)
      << inelastic.output;
  // Dissipation at the walls only: the note names that key.
  Result walls = run_without_cutoff("--set collisions.restitution=1 --set collisions.wall_normal=0.5", "w.h5");
  EXPECT_EQ(walls.status, 0) << walls.output;
  EXPECT_NE(walls.output.find("collisions.u_cut = 0 with collisions.wall_normal = 0.5 < 1"), std::string::npos)
      << walls.output;
  Result elastic = run_without_cutoff("--set collisions.restitution=1 --set collisions.wall_normal=1", "b.h5");
  EXPECT_EQ(elastic.status, 0) << elastic.output;
  EXPECT_EQ(elastic.output.find("u_cut = 0"), std::string::npos) << elastic.output;
}

TEST_F(Cli, OverridesAreStoredAndSameSeedGivesSameData) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(2.0));
  fs::path a = dir_ / "a.h5", b = dir_ / "b.h5";
  for (const fs::path& p : {a, b}) {
    Result r = sh(fmt::format("run {} -o {} --quiet --set hopper.opening=2.5 --set run.seed=9", scene.string(), p.string()));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  io::RunReader ra(a), rb(b);
  EXPECT_DOUBLE_EQ(ra.scene().opening, 2.5);
  EXPECT_EQ(ra.scene().seed, 9u);
  ASSERT_EQ(ra.frame_count(), rb.frame_count());
  EXPECT_EQ(ra.read_field("vy", 0, ra.frame_count()), rb.read_field("vy", 0, rb.frame_count()));
  EXPECT_EQ(ra.read_field("sxy", 0, ra.frame_count()), rb.read_field("sxy", 0, rb.frame_count()));
  EXPECT_EQ(ra.read_series("events"), rb.read_series("events"));
  std::int64_t last = ra.trajectory_frames().back();
  auto pa = ra.read_positions(last), pb = rb.read_positions(last);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) ASSERT_TRUE(pa[i] == pb[i]) << "disk " << i;
  EXPECT_EQ(ra.read_collisions(last), rb.read_collisions(last));
}

TEST_F(Cli, SigintLeavesReadableIncompletePartAndKeepsOldFile) {
  fs::path scene = write_scene("long.toml", tiny_scene(100000.0));
  fs::path out = dir_ / "run.h5";
  ASSERT_EQ(sh(fmt::format("run {} -o {} -q", write_scene("short.toml", tiny_scene(0.5)).string(), out.string())).status, 0);
  auto bytes = [&] {
    std::ifstream in(out, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string earlier = bytes();
  std::string exe = HOPPER_EXE, s = scene.string(), o = out.string();
  std::vector<char*> argv{exe.data(), const_cast<char*>("run"), s.data(), const_cast<char*>("-o"), o.data(),
                          const_cast<char*>("--quiet"), const_cast<char*>("--force"), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  fs::path part = out.string() + ".part";
  for (int i = 0; i < 200 && !fs::exists(part); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(part));
  // Wait for the first flush (50 frames), read while the run is going.
  std::int64_t flushed = 0;
  for (int i = 0; i < 600 && flushed < 50; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      flushed = io::RunReader(part).frame_count();
    } catch (const std::exception&) {  // caught mid-flush: try again
    }
  }
  EXPECT_GE(flushed, 50);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);

  EXPECT_EQ(bytes(), earlier);  // the earlier complete run is untouched
  io::RunReader r(part);
  EXPECT_FALSE(r.status().complete);
  EXPECT_GE(r.frame_count(), flushed);
  EXPECT_EQ(r.status().frames, r.frame_count());
  EXPECT_NEAR(r.status().sim_time, r.frame_count() * 0.05, 1e-9);
  Result info = sh(fmt::format("info {} --json", part.string()));
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_FALSE(nlohmann::json::parse(info.output)["complete"].get<bool>());
}

// -o never replaces a file that is not a run file (the scene itself
// included), nor a complete run without --force; a second run of the same
// -o while the first is writing is refused and changes nothing.
TEST_F(Cli, OutputsAreNeverReplacedSilently) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(0.5));
  Result r = sh(fmt::format("run {} -o {} -q", scene.string(), scene.string()));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("is not a hopperflow run file: refusing to replace it"), std::string::npos) << r.output;
  std::ifstream in(scene);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), tiny_scene(0.5));

  fs::path out = dir_ / "run.h5";
  ASSERT_EQ(sh(fmt::format("run {} -o {} -q", scene.string(), out.string())).status, 0);
  r = sh(fmt::format("run {} -o {} -q", scene.string(), out.string()));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("already holds a run: pass --force"), std::string::npos) << r.output;
  r = sh(fmt::format("run {} -o {} -q --force --set run.seed=8", scene.string(), out.string()));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(io::RunReader(out).scene().seed, 8u);

  // Two runs, one -o: the second is refused while the first writes; the first completes.
  fs::path longer = write_scene("longer.toml", tiny_scene(20.0));
  fs::path two = dir_ / "two.h5";
  std::string exe = HOPPER_EXE, sc = longer.string(), o = two.string();
  std::vector<char*> argv{exe.data(), const_cast<char*>("run"), sc.data(), const_cast<char*>("-o"), o.data(),
                          const_cast<char*>("--quiet"), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  for (int i = 0; i < 400 && !fs::exists(two.string() + ".part"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  r = sh(fmt::format("run {} -o {} -q --force", longer.string(), two.string()));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("is being written by another process"), std::string::npos) << r.output;
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  io::RunReader done(two);
  EXPECT_TRUE(done.status().complete);
  EXPECT_EQ(done.frame_count(), 400);
}

// Tables, figures, movies and snapshots of an earlier call are not replaced
// without --force: the refusal names the file and leaves it as it was.
TEST_F(Cli, DerivedOutputsAreNeverReplacedSilently) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(3.0));
  fs::path run = dir_ / "run.h5";
  ASSERT_EQ(sh(fmt::format("run {} -o {} -q", scene.string(), run.string())).status, 0);
  auto text = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  struct Case {
    std::string command;  // writes `kept` on its first call
    fs::path kept;
  };
  const std::vector<Case> cases = {
      {fmt::format("analyze {} -o {} -q", run.string(), (dir_ / "tables").string()), dir_ / "tables" / "summary.json"},
      {fmt::format("figures {} -o {} -q", run.string(), (dir_ / "figs").string()),
       dir_ / "figs" / "fig01_velocity_maps.csv"},
      {fmt::format("render {} -o {} --size 320x240 --t1 0.5 -q", run.string(), (dir_ / "m.mp4").string()),
       dir_ / "m.panels.json"},
      {fmt::format("render {} --frame 1 -o {} --size 320x240 -q", run.string(), (dir_ / "s.png").string()),
       dir_ / "s.png"},
      {fmt::format("render {} --codec png -o {} --size 320x240 --t1 0.2 -q", run.string(), (dir_ / "frames").string()),
       dir_ / "frames" / "frame_000000.png"},
  };
  for (const auto& c : cases) {
    Result first = sh(c.command);
    ASSERT_EQ(first.status, 0) << c.command << "\n" << first.output;
    ASSERT_TRUE(fs::exists(c.kept)) << c.command;
    std::ofstream(c.kept, std::ios::trunc) << "an earlier result";
    Result again = sh(c.command);
    EXPECT_EQ(again.status, 1) << c.command << "\n" << again.output;
    EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
    EXPECT_EQ(text(c.kept), "an earlier result") << c.command;
    Result forced = sh(c.command + " --force");
    EXPECT_EQ(forced.status, 0) << c.command << "\n" << forced.output;
    EXPECT_NE(text(c.kept), "an earlier result") << c.command;
  }
  // The names analyze checks are the names it writes.
  std::vector<std::string> written, names = analysis::table_file_names();
  for (const auto& e : fs::directory_iterator(dir_ / "tables")) written.push_back(e.path().filename().string());
  std::sort(written.begin(), written.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(written, names);
  // The movie's panel table alone (the movie deleted) is refused as well.
  fs::remove(dir_ / "m.mp4");
  Result r = sh(cases[2].command);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("m.panels.csv: exists"), std::string::npos) << r.output;
}

// A full file system (a file-size limit, ulimit -f): the run stops with a
// message and exit 1, the .part is left and never renamed or marked complete.
TEST_F(Cli, AFullFileSystemFailsTheRunAndLeavesThePart) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(200.0));
  fs::path out = dir_ / "full.h5";
  const std::string cmd = fmt::format("bash -c 'ulimit -f 300; exec {} run {} -o {} -q' 2>&1", HOPPER_EXE,
                                      scene.string(), out.string());
  FILE* p = popen(cmd.c_str(), "r");
  std::string output;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int st = pclose(p);
  ASSERT_TRUE(WIFEXITED(st)) << output;
  EXPECT_EQ(WEXITSTATUS(st), 1) << output;
  EXPECT_NE(output.find("File too large"), std::string::npos) << output;
  EXPECT_NE(output.find("frames before the failure are in"), std::string::npos) << output;
  EXPECT_EQ(output.find("wrote"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(out.string() + ".part"));
}

TEST_F(Cli, UnwritableOutputFailsBeforeSimulating) {
  fs::path scene = write_scene("long.toml", tiny_scene(100000.0));
  auto t0 = std::chrono::steady_clock::now();
  Result r = sh(fmt::format("run {} -o /proc/hopper-nope/run.h5", scene.string()));
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("/proc/hopper-nope"), std::string::npos) << r.output;
  EXPECT_LT(seconds, 20.0);
}

TEST_F(Cli, SceneAndFileErrorsAreClear) {
  fs::path scene = write_scene("bad.toml", "version = 1\n[hopper]\nopenng = 3\n");
  Result r = sh(fmt::format("run {} -o {}", scene.string(), (dir_ / "x.h5").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(scene.string() + ":3: unknown key 'hopper.openng' (did you mean 'hopper.opening'?)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5.part"));

  // A geometry the neighbour cells rule out names the file, line and key.
  fs::path narrow = write_scene("narrow.toml",
                                "version = 1\n[box]\nwidth = 3.5\nheight = 10.0\nperiodic_x = true\n"
                                "[hopper]\nbase = \"closed\"\n[particles]\nn = 4\n[fields]\nbox = 0.5\n"
                                "[analysis]\nregion_y = [1.0, 9.0]\nwall_margin = 0.0\n");
  r = sh(fmt::format("run {} -o {}", narrow.string(), (dir_ / "n.h5").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(narrow.string() + ":3: box.width = 3.5: a periodic box must be at least"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("twice run.neighbour_box = 0.25"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "n.h5.part"));
  // ... and the remedy it points to works: 3 x (1 + 2 x 0.05) = 3.3 <= 3.5.
  r = sh(fmt::format("run {} -o {} -q --set particles.diameters=[1.0] --set run.neighbour_box=0.05 --set run.duration=1",
                     narrow.string(), (dir_ / "n.h5").string()));
  EXPECT_EQ(r.status, 0) << r.output;

  fs::path text = write_scene("notes.h5", "hello");
  r = sh(fmt::format("info {}", text.string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("not a hopperflow run file"), std::string::npos) << r.output;
}

// An opening barely wider than the small disks (1.02 for d = 1 and 1.2) jams
// at once: the hopper is clogged from the start. run.stop_when_clogged ends the run as complete with
// the reason recorded; analyze then leaves it out without failing, although
// no frame is left after the discard.
TEST_F(Cli, AClogEndsTheRunAndTheAnalysisLeavesItOut) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(50.0));
  fs::path clog = dir_ / "clog.h5", flow = dir_ / "flow.h5";
  Result run = sh(fmt::format("run {} -o {} --set hopper.opening=1.02 --set run.stop_when_clogged=0.5", scene.string(),
                              clog.string()));
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("clogged: no disk left the hopper after t = 0"), std::string::npos) << run.output;
  {
    io::RunReader r(clog);
    EXPECT_TRUE(r.status().complete);
    EXPECT_EQ(r.status().stop_reason.rfind("clogged", 0), 0u) << r.status().stop_reason;
    EXPECT_GE(r.frame_count(), 10);  // stops at its first check after t = 0.5
    EXPECT_LT(r.frame_count(), 1000);
    for (double e : r.read_series("exits")) EXPECT_EQ(e, 0.0);
  }
  Result info = sh(fmt::format("info {}", clog.string()));
  EXPECT_NE(info.output.find("ended early: clogged"), std::string::npos) << info.output;
  ASSERT_EQ(sh(fmt::format("run {} -o {} --quiet --set run.duration=5", scene.string(), flow.string())).status, 0);

  fs::path tables = dir_ / "tables";
  Result an = sh(fmt::format("analyze {} {} -o {}", clog.string(), flow.string(), tables.string()));
  ASSERT_EQ(an.status, 0) << an.output;
  EXPECT_NE(an.output.find("clog.h5: clogged at t = 0"), std::string::npos) << an.output;
  std::ifstream js(tables / "summary.json");
  auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["ensembles"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["ensembles"][0]["opening"].get<double>(), 1.02);
  EXPECT_TRUE(j["ensembles"][0]["members"].empty());
  EXPECT_EQ(j["ensembles"][0]["clogged"].size(), 1u);
  EXPECT_TRUE(j["ensembles"][0]["v_flow"]["value"].is_null());
  EXPECT_EQ(j["ensembles"][1]["members"].size(), 1u);
  EXPECT_GT(j["ensembles"][1]["v_flow"]["value"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["runs"][0]["clogged_at"].get<double>(), 0.0);
  EXPECT_TRUE(j["runs"][1]["clogged_at"].is_null());
}

TEST_F(Cli, ReproduceRunsTheSweepAndSkipsFinishedRuns) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(5.0));
  fs::path out = dir_ / "sweep";
  std::string args = fmt::format("reproduce --scene {} --openings 2.5,3 --duration 2 --quiet -o {}", scene.string(),
                                 out.string());
  Result first = sh(args);
  ASSERT_EQ(first.status, 0) << first.output;
  for (const char* name : {"A2.5_seed1.h5", "A3_seed1.h5"}) {
    io::RunReader r(out / "runs" / name);
    EXPECT_TRUE(r.status().complete);
    EXPECT_EQ(r.frame_count(), 40);  // --duration 2 at tau 0.05
    EXPECT_DOUBLE_EQ(r.scene().discard, 1.0);
  }
  EXPECT_DOUBLE_EQ(io::RunReader(out / "runs" / "A2.5_seed1.h5").scene().opening, 2.5);
  Result second = sh(args);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("A3_seed1.h5 is complete, skipping"), std::string::npos) << second.output;
  EXPECT_EQ(second.output.find("hopper run "), std::string::npos) << second.output;
  // A different duration is a different run: not skipped.
  Result third = sh(fmt::format("reproduce --scene {} --openings 3 --duration 3 --quiet -o {}", scene.string(),
                                out.string()));
  ASSERT_EQ(third.status, 0) << third.output;
  EXPECT_EQ(io::RunReader(out / "runs" / "A3_seed1.h5").frame_count(), 60);
  // Another base scene (here the same box over a funnel) is another run too:
  // a finished file of the same opening, seed and duration is not reused.
  std::string funnel_text = tiny_scene(5.0);
  funnel_text.replace(funnel_text.find("opening = 3"), 11, "opening = 3\nfunnel_angle = 20");
  fs::path funnel = write_scene("funnel.toml", funnel_text);
  Result fourth = sh(fmt::format("reproduce --scene {} --openings 3 --duration 3 --quiet -o {}", funnel.string(),
                                 out.string()));
  ASSERT_EQ(fourth.status, 0) << fourth.output;
  EXPECT_EQ(fourth.output.find("is complete, skipping"), std::string::npos) << fourth.output;
  EXPECT_DOUBLE_EQ(io::RunReader(out / "runs" / "A3_seed1.h5").scene().funnel_angle, 20.0);
}

// Runs side by side give the same trajectories as one at a time, and both
// complete with their tables.
TEST_F(Cli, ReproduceWithJobsMatchesOneAtATime) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(5.0));
  const std::string common = fmt::format("reproduce --scene {} --openings 2.5,3 --seeds 1,2 --duration 2 --quiet",
                                         scene.string());
  Result par = sh(fmt::format("{} --jobs 2 -o {}", common, (dir_ / "par").string()));
  ASSERT_EQ(par.status, 0) << par.output;
  EXPECT_NE(par.output.find("run for opening 2.5, seed 2 done"), std::string::npos) << par.output;
  Result one = sh(fmt::format("{} --jobs 1 -o {}", common, (dir_ / "one").string()));
  ASSERT_EQ(one.status, 0) << one.output;
  for (const char* name : {"A2.5_seed1.h5", "A2.5_seed2.h5", "A3_seed1.h5", "A3_seed2.h5"}) {
    io::RunReader a(dir_ / "par" / "runs" / name), b(dir_ / "one" / "runs" / name);
    ASSERT_TRUE(a.status().complete) << name;
    ASSERT_EQ(a.frame_count(), b.frame_count()) << name;
    EXPECT_EQ(a.status().events, b.status().events) << name;
    const std::int64_t last = a.trajectory_frames().back();
    const auto pa = a.read_positions(last), pb = b.read_positions(last);
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t k = 0; k < pa.size(); ++k) {
      ASSERT_EQ(pa[k].x, pb[k].x) << name << " disk " << k;
      ASSERT_EQ(pa[k].y, pb[k].y) << name << " disk " << k;
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "par" / "tables" / "summary.json"));
}

// A SIGTERM to reproduce (not to its children) stops the runs going, which
// leave readable incomplete files, starts no more, and exits with 130; a
// second call resumes and finishes the sweep.
TEST_F(Cli, ReproduceStopsItsRunsOnSigtermAndResumes) {
  fs::path scene = write_scene("tiny.toml", tiny_scene(5.0));
  fs::path out = dir_ / "sweep";
  const std::string exe = HOPPER_EXE, sc = scene.string(), o = out.string();
  std::vector<char*> argv{const_cast<char*>(exe.c_str()), const_cast<char*>("reproduce"),
                          const_cast<char*>("--scene"), const_cast<char*>(sc.c_str()),
                          const_cast<char*>("--openings"), const_cast<char*>("3,3.5,4"),
                          const_cast<char*>("--duration"), const_cast<char*>("4000"),
                          const_cast<char*>("--jobs"), const_cast<char*>("2"),
                          const_cast<char*>("-o"), const_cast<char*>(o.c_str()), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  const fs::path p1 = out / "runs" / "A3_seed1.h5.part", p2 = out / "runs" / "A3.5_seed1.h5.part";
  for (int i = 0; i < 400 && !(fs::exists(p1) && fs::exists(p2)); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(p1) && fs::exists(p2));  // two runs going at once
  EXPECT_FALSE(fs::exists(out / "runs" / "A4_seed1.h5.part"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  for (const fs::path& p : {p1, p2}) {
    io::RunReader r(p);  // stopped cleanly: readable, marked incomplete
    EXPECT_FALSE(r.status().complete) << p;
  }
  EXPECT_FALSE(fs::exists(out / "runs" / "A4_seed1.h5.part"));  // never started
  EXPECT_FALSE(fs::exists(out / "runs" / "A4_seed1.h5"));
  Result again = sh(fmt::format("reproduce --scene {} --openings 3,3.5,4 --duration 2 --quiet -o {}", sc, o));
  ASSERT_EQ(again.status, 0) << again.output;
  for (const char* name : {"A3_seed1.h5", "A3.5_seed1.h5", "A4_seed1.h5"})
    EXPECT_TRUE(io::RunReader(out / "runs" / name).status().complete) << name;
}

}  // namespace
