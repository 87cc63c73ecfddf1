// A sweep as a plan: `hopper reproduce --plan / --print-commands / --task /
// --merge` (and mpirun when built with MPI) give the tables of the one-step
// sequential sweep, through the built binary.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/run_reader.h"
#include "tests/app/cli_support.h"
#include "tests/support/temp_dir_test.h"

namespace fs = std::filesystem;
using namespace hopperflow;

namespace {

using test::hopper;
using test::Result;
using test::shell;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Sweep : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    std::ofstream(dir_ / "tiny.toml") << test::tiny_scene(5);
  }
  std::string spec() const {
    return fmt::format("--scene {} --openings 3,3.5 --seeds 1,2 --duration 2 --quiet", (dir_ / "tiny.toml").string());
  }
  // The sweep options of a tiny sweep over `openings` whose runs take a checkpoint every 0.25.
  std::string checkpointed_spec(const std::string& openings) {
    std::string text = test::tiny_scene(5);
    text.replace(text.find("[run]"), 5, "[run]\ncheckpoint_every = 0.25");
    std::ofstream(dir_ / "ckpt.toml") << text;
    return fmt::format("--scene {} --openings {} --seeds 1,2 --duration 2", (dir_ / "ckpt.toml").string(), openings);
  }
  // Every table of `a` equals the one of `b`, the sweep directories' names aside.
  void expect_same_tables(const fs::path& a, const fs::path& b) {
    std::size_t compared = 0;
    for (const auto& e : fs::directory_iterator(a / "tables")) {
      const std::string name = e.path().filename().string();
      const fs::path other = b / "tables" / name;
      ASSERT_TRUE(fs::exists(other)) << other;
      std::string ta = read(e.path()), tb = read(other);
      for (std::size_t at; (at = ta.find(a.string())) != std::string::npos;) ta.replace(at, a.string().size(), "DIR");
      for (std::size_t at; (at = tb.find(b.string())) != std::string::npos;) tb.replace(at, b.string().size(), "DIR");
      EXPECT_EQ(ta, tb) << name;
      ++compared;
    }
    EXPECT_GE(compared, 5u);
  }
};

TEST_F(Sweep, PlanWritesThePlanAndNothingElse) {
  const fs::path d = dir_ / "planned";
  Result r = hopper(fmt::format("reproduce {} --plan -o {}", spec(), d.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"plan.json"});
  const auto j = nlohmann::json::parse(read(d / "plan.json"));
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["runs"][1]["opening"].get<double>(), 3.0);
  EXPECT_EQ(j["runs"][1]["seed"].get<int>(), 2);
  EXPECT_EQ(j["runs"][1]["output"].get<std::string>(), (d / "runs" / "A3_seed2.h5").string());
  EXPECT_EQ(j["runs"][1]["scene"].get<std::string>(), (dir_ / "tiny.toml").string());
  const auto sets = j["runs"][1]["set"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(sets.begin(), sets.end(), "run.duration=2"), sets.end());
  // A task index outside the plan, and a plan that is not there, are refused with the reason.
  Result bad = hopper(fmt::format("reproduce --task 4 -o {}", d.string()));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("has items 0 to 3"), std::string::npos) << bad.output;
  Result none = hopper(fmt::format("reproduce --merge -o {}", (dir_ / "nothing").string()));
  EXPECT_NE(none.status, 0);
  EXPECT_NE(none.output.find("reproduce --plan"), std::string::npos) << none.output;
}

// Tasks (the job-array path), one printed command run by the shell (the GNU
// parallel path), then --merge: the tables of the sequential sweep.
TEST_F(Sweep, TasksThenMergeGiveTheSequentialTables) {
  const fs::path seq = dir_ / "seq", dist = dir_ / "dist";
  Result s = hopper(fmt::format("reproduce {} --jobs 1 -o {}", spec(), seq.string()));
  ASSERT_EQ(s.status, 0) << s.output;
  ASSERT_EQ(hopper(fmt::format("reproduce {} --plan -o {}", spec(), dist.string())).status, 0);
  Result cmds = hopper(fmt::format("reproduce --print-commands -o {}", dist.string()));
  ASSERT_EQ(cmds.status, 0) << cmds.output;
  std::vector<std::string> lines;
  std::istringstream in(cmds.output);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u) << cmds.output;
  for (const auto& l : lines) EXPECT_EQ(l.rfind(fs::canonical(HOPPER_EXE).string() + " run ", 0), 0u) << l;
  for (int i : {0, 1, 2}) {
    Result t = hopper(fmt::format("reproduce --task {} -o {}", i, dist.string()));
    ASSERT_EQ(t.status, 0) << t.output;
  }
  // Merging early names the missing run and analyses the others.
  Result early = hopper(fmt::format("reproduce --merge -o {}", dist.string()));
  ASSERT_EQ(early.status, 0) << early.output;
  EXPECT_NE(read(dist / "report.md").find("| 3 | 3.5 | 2 | missing |"), std::string::npos) << read(dist / "report.md");
  // The last run by its printed command, from another working directory.
  Result last = shell(fmt::format("cd / && {} --quiet", lines[3]));
  ASSERT_EQ(last.status, 0) << last.output;
  Result again = hopper(fmt::format("reproduce --task 0 -o {}", dist.string()));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("is finished already"), std::string::npos) << again.output;
  Result merged = hopper(fmt::format("reproduce --merge -o {}", dist.string()));
  ASSERT_EQ(merged.status, 0) << merged.output;
  EXPECT_EQ(read(dist / "report.md").find("missing |"), std::string::npos) << read(dist / "report.md");
  expect_same_tables(seq, dist);
  EXPECT_TRUE(fs::exists(dist / "figures"));
  // The tables name the commit that wrote each run.
  const std::string prov = read(dist / "tables" / "provenance.csv");
  io::RunReader run(dist / "runs" / "A3_seed1.h5");
  EXPECT_FALSE(run.creator().commit.empty());
  EXPECT_NE(prov.find(run.creator().commit), std::string::npos) << prov;
}

// A run killed in the middle of a checkpoint write (SIGKILL, as at a node
// loss) is continued from its last checkpoint by the next --task of its item,
// and the sweep ends with the sequential sweep's tables.
TEST_F(Sweep, AKilledRunIsContinuedFromItsCheckpoint) {
  const std::string sweep_spec = checkpointed_spec("3");
  const fs::path seq = dir_ / "seq", dist = dir_ / "dist";
  ASSERT_EQ(hopper(fmt::format("reproduce {} --quiet --jobs 1 -o {}", sweep_spec, seq.string())).status, 0);
  ASSERT_EQ(hopper(fmt::format("reproduce {} --plan -o {}", sweep_spec, dist.string())).status, 0);
  Result killed = shell(fmt::format("HOPPERFLOW_TEST_KILL_IN_CHECKPOINT=3 {} reproduce --task 0 -o {}", HOPPER_EXE,
                                    dist.string()));
  EXPECT_NE(killed.status, 0) << killed.output;
  const fs::path part = dist / "runs" / "A3_seed1.h5.part";
  ASSERT_TRUE(fs::exists(part)) << killed.output;
  ASSERT_TRUE(fs::exists(part.string() + ".ckpt"));
  EXPECT_GT(io::RunReader(part).frame_count(), 0);
  hopper(fmt::format("reproduce --merge -o {}", dist.string()));
  EXPECT_NE(read(dist / "report.md").find("partial"), std::string::npos) << read(dist / "report.md");
  Result again = hopper(fmt::format("reproduce --task 0 -o {}", dist.string()));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("resuming " + part.string() + " from its checkpoint at t = 0.5"), std::string::npos)
      << again.output;
  EXPECT_FALSE(fs::exists(part));
  EXPECT_FALSE(fs::exists(part.string() + ".ckpt"));
  ASSERT_EQ(hopper(fmt::format("reproduce --task 1 -o {} --quiet", dist.string())).status, 0);
  ASSERT_EQ(hopper(fmt::format("reproduce --merge -o {}", dist.string())).status, 0);
  expect_same_tables(seq, dist);
}

// --movies after the merge: a movie per finished run and the comparison movie,
// read back with ffprobe: H.264 yuv420p at the default 1920x1080 and 25 fps,
// one frame per 0.1 time units of stored positions (the comparison movie over
// the span all runs stored), the container's duration = frames / 25; a sweep
// without --movies makes none.
TEST_F(Sweep, MoviesAreRenderedAfterTheMerge) {
  const fs::path d = dir_ / "movies";
  const std::string one = fmt::format("--scene {} --openings 3,3.5 --duration 2 --quiet -o {}",
                                      (dir_ / "tiny.toml").string(), d.string());
  Result plain = hopper(fmt::format("reproduce {}", one));
  ASSERT_EQ(plain.status, 0) << plain.output;
  EXPECT_FALSE(fs::exists(d / "movies"));
  Result r = hopper(fmt::format("reproduce --merge --movies -o {}", d.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("movies ok"), std::string::npos) << r.output;
  // Stored-position span of each run, from the run files.
  double common_first = -1e300, common_last = 1e300;
  auto frames_of = [](double first, double last) { return static_cast<long>(std::floor((last - first) * 10 + 1e-9)) + 1; };
  std::vector<std::pair<std::string, long>> expected;
  for (const char* run : {"A3_seed1", "A3.5_seed1"}) {
    io::RunReader rr(d / "runs" / fmt::format("{}.h5", run));
    const auto& traj = rr.trajectory_frames();
    ASSERT_GE(traj.size(), 2u) << run;
    const double first = rr.frame_times()[traj.front()], last = rr.frame_times()[traj.back()];
    common_first = std::max(common_first, first);
    common_last = std::min(common_last, last);
    expected.emplace_back(fmt::format("{}.mp4", run), frames_of(first, last));
  }
  expected.emplace_back("sweep.mp4", frames_of(common_first, common_last));
  for (const auto& [name, frames] : expected) {
    const test::Probe p = test::ffprobe((d / "movies" / name).string());
    ASSERT_TRUE(p.ok) << name << ": " << p.error;
    EXPECT_EQ(p.codec, "h264") << name;
    EXPECT_EQ(p.pix_fmt, "yuv420p") << name;
    EXPECT_EQ(p.width, 1920) << name;
    EXPECT_EQ(p.height, 1080) << name;
    EXPECT_DOUBLE_EQ(p.fps, 25.0) << name;
    EXPECT_EQ(p.frames, frames) << name;
    EXPECT_NEAR(p.duration, frames / 25.0, 0.5 / 25) << name;
  }
  // The comparison movie at another size, frame rate and time range.
  const double t0 = common_first + 0.3, t1 = common_first + 0.8;
  const fs::path small = dir_ / "small.mp4";
  Result c = hopper(fmt::format("render {} {} -o {} --size 640x360 --fps 10 --t0 {} --t1 {} -q",
                                (d / "runs" / "A3_seed1.h5").string(), (d / "runs" / "A3.5_seed1.h5").string(),
                                small.string(), t0, t1));
  ASSERT_EQ(c.status, 0) << c.output;
  const test::Probe p = test::ffprobe(small.string());
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.width, 640);
  EXPECT_EQ(p.height, 360);
  EXPECT_DOUBLE_EQ(p.fps, 10.0);
  EXPECT_EQ(p.frames, frames_of(t0, t1));
  EXPECT_NEAR(p.duration, frames_of(t0, t1) / 10.0, 0.5 / 10);
}

// A run claimed by a live process elsewhere is not run twice; a claim left by
// a dead process of this host is taken over.
TEST_F(Sweep, ClaimedRunsAreLeftAloneAndStaleClaimsTakenOver) {
  const fs::path d = dir_ / "claims";
  ASSERT_EQ(hopper(fmt::format("reproduce {} --plan -o {}", spec(), d.string())).status, 0);
  fs::create_directories(d / "runs");
  std::ofstream(d / "runs" / "A3_seed1.h5.claim") << "some-other-node 4242 1700000000\n";
  Result held = hopper(fmt::format("reproduce --task 0 -o {}", d.string()));
  EXPECT_NE(held.status, 0);
  EXPECT_NE(held.output.find("claimed by some-other-node pid 4242"), std::string::npos) << held.output;
  EXPECT_FALSE(fs::exists(d / "runs" / "A3_seed1.h5"));
  // A pid that cannot be alive (beyond pid_max) on this host.
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::ofstream(d / "runs" / "A3_seed2.h5.claim") << host << " 99999999 1700000000\n";
  Result stale = hopper(fmt::format("reproduce --task 1 -o {}", d.string()));
  ASSERT_EQ(stale.status, 0) << stale.output;
  EXPECT_TRUE(io::RunReader(d / "runs" / "A3_seed2.h5").status().complete);
  EXPECT_FALSE(fs::exists(d / "runs" / "A3_seed2.h5.claim"));  // released when done
}

// A claim whose executor has died stays held while the run it started still
// lives (stopping after the SIGTERM of its executor's death, it writes its
// last frame), and is taken over once that run has ended, also when it is a
// zombie no one reaps.
TEST_F(Sweep, AClaimIsHeldUntilTheDeadExecutorsRunHasEnded) {
  const fs::path d = dir_ / "claims";
  ASSERT_EQ(hopper(fmt::format("reproduce {} --plan -o {}", spec(), d.string())).status, 0);
  fs::create_directories(d / "runs");
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  // Executor pid beyond pid_max (dead); the run is this test process (alive).
  std::ofstream(d / "runs" / "A3_seed1.h5.claim") << host << " 99999999 1700000000 " << getpid() << "\n";
  Result held = hopper(fmt::format("reproduce --task 0 -o {}", d.string()));
  EXPECT_NE(held.status, 0);
  EXPECT_NE(held.output.find(fmt::format("its run pid {} is still stopping", getpid())), std::string::npos)
      << held.output;
  EXPECT_FALSE(fs::exists(d / "runs" / "A3_seed1.h5"));
  const pid_t zombie = fork();
  ASSERT_GE(zombie, 0);
  if (zombie == 0) _exit(0);
  siginfo_t exited{};
  ASSERT_EQ(waitid(P_PID, zombie, &exited, WEXITED | WNOWAIT), 0);  // it has exited, not been reaped: a zombie
  std::ofstream(d / "runs" / "A3_seed1.h5.claim") << host << " 99999999 1700000000 " << zombie << "\n";
  Result taken = hopper(fmt::format("reproduce --task 0 -o {}", d.string()));
  waitpid(zombie, nullptr, 0);
  ASSERT_EQ(taken.status, 0) << taken.output;
  EXPECT_TRUE(io::RunReader(d / "runs" / "A3_seed1.h5").status().complete);
  EXPECT_FALSE(fs::exists(d / "runs" / "A3_seed1.h5.claim"));
}

// A killed executor can leave its claim next to a run that had just ended
// (a step SIGKILLed as a whole, e.g. by scancel): repeating the sweep, or the
// item's --task, removes that stale claim; a claim of a live process stays.
TEST_F(Sweep, AStaleClaimOfAFinishedRunIsRemovedByTheRepeat) {
  const fs::path d = dir_ / "finished";
  ASSERT_EQ(hopper(fmt::format("reproduce {} --jobs 1 -o {}", spec(), d.string())).status, 0);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  // Executor and run pids beyond pid_max (dead), and this test process (alive).
  std::ofstream(d / "runs" / "A3_seed1.h5.claim") << host << " 99999999 1700000000 99999998\n";
  std::ofstream(d / "runs" / "A3_seed2.h5.claim") << host << " " << getpid() << " 1700000000\n";
  std::ofstream(d / "runs" / "A3.5_seed1.h5.claim") << host << " 99999999 1700000000 99999998\n";
  Result again = hopper(fmt::format("reproduce {} --jobs 1 -o {}", spec(), d.string()));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_FALSE(fs::exists(d / "runs" / "A3_seed1.h5.claim"));
  EXPECT_TRUE(fs::exists(d / "runs" / "A3_seed2.h5.claim"));
  EXPECT_FALSE(fs::exists(d / "runs" / "A3.5_seed1.h5.claim"));
  std::ofstream(d / "runs" / "A3.5_seed2.h5.claim") << host << " 99999999 1700000000 99999998\n";
  Result task = hopper(fmt::format("reproduce --task 3 -o {}", d.string()));
  ASSERT_EQ(task.status, 0) << task.output;
  EXPECT_NE(task.output.find("is finished already"), std::string::npos) << task.output;
  EXPECT_FALSE(fs::exists(d / "runs" / "A3.5_seed2.h5.claim"));
  EXPECT_TRUE(io::RunReader(d / "runs" / "A3.5_seed2.h5").status().complete);
}

// srun with several tasks but no MPI plugin (`--mpi=none`, Slurm's default)
// starts copies that cannot talk to each other: refused before anything is
// written, naming the remedy. A batch script (SLURM_NTASKS, no step task
// count) is one process and runs.
TEST_F(Sweep, SrunTasksWithoutAnMpiPluginAreRefused) {
  const fs::path d = dir_ / "srun";
  Result r = shell(fmt::format("env -u PMIX_RANK -u PMI_RANK -u PMI_SIZE -u OMPI_COMM_WORLD_SIZE "
                               "SLURM_STEP_NUM_TASKS=3 SLURM_NTASKS=3 SLURM_PROCID=1 {} reproduce {} -o {}",
                               HOPPER_EXE, spec(), d.string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("srun --mpi=pmix"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d));
  Result batch = shell(fmt::format("env -u SLURM_STEP_NUM_TASKS SLURM_NTASKS=3 SLURM_PROCID=0 {} reproduce {} --plan -o {}",
                                   HOPPER_EXE, spec(), d.string()));
  ASSERT_EQ(batch.status, 0) << batch.output;
  EXPECT_TRUE(fs::exists(d / "plan.json"));
}

#ifdef HOPPER_MPIEXEC
// The processes whose command line mentions `text` (a sweep's unique directory): its ranks and runs.
std::vector<pid_t> processes_mentioning(const std::string& text) {
  std::vector<pid_t> found;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read(e.path() / "cmdline");  // empty for a zombie
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    const pid_t pid = std::stoi(name);
    if (pid != getpid() && cmdline.find(text) != std::string::npos) found.push_back(pid);
  }
  return found;
}

// True once no process mentions `text` any more, false after `seconds`.
bool wait_until_none_mention(const std::string& text, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!processes_mentioning(text).empty()) {
    if (std::chrono::steady_clock::now() > until) return false;
    usleep(50000);
  }
  return true;
}

// SIGKILLs, when the test ends however it ends, every process still working on the sweep in `dir`.
struct KillLeftovers {
  std::string dir;
  ~KillLeftovers() {
    for (pid_t pid : processes_mentioning(dir)) kill(pid, SIGKILL);
  }
};

// mpirun hands the runs out from rank 0 and merges once: the sequential tables.
TEST_F(Sweep, MpirunGivesTheSequentialTables) {
  const fs::path seq = dir_ / "seq", mpi = dir_ / "mpi";
  ASSERT_EQ(hopper(fmt::format("reproduce {} --jobs 1 -o {}", spec(), seq.string())).status, 0);
  Result m = shell(fmt::format("{} --oversubscribe --allow-run-as-root -n 3 {} reproduce {} -o {}", HOPPER_MPIEXEC,
                               HOPPER_EXE, spec(), mpi.string()));
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_NE(m.output.find("on 3 ranks"), std::string::npos) << m.output;
  expect_same_tables(seq, mpi);
  EXPECT_EQ(read(mpi / "report.md").find("missing |"), std::string::npos);
}

// A worker rank SIGKILLed while it runs an item (right after the item's first
// checkpoint) makes mpirun end the job; every run that was going keeps its
// .part, the dead rank's claim stays behind. The same command again takes the
// stale claim over, continues the partial runs and gives the sequential tables;
// so does the plain sequential `hopper reproduce` after the same loss.
TEST_F(Sweep, AKilledRankLeavesASweepTheRepeatedCommandCompletes) {
  const std::string sweep_spec = checkpointed_spec("3,3.5");
  const fs::path seq = dir_ / "seq";
  ASSERT_EQ(hopper(fmt::format("reproduce {} --quiet --jobs 1 -o {}", sweep_spec, seq.string())).status, 0);
  // `timeout` bounds a hung job; mpirun passes its SIGTERM on to the ranks.
  auto mpirun = [&](const fs::path& d, const std::string& rank2_env) {
    const std::string args = fmt::format("{} reproduce {} --quiet -o {}", HOPPER_EXE, sweep_spec, d.string());
    return shell(fmt::format("timeout -k 10 120 {} --oversubscribe --allow-run-as-root -n 2 {} : -n 1 env {} {}",
                             HOPPER_MPIEXEC, args, rank2_env, args));
  };
  for (const bool sequential_repeat : {false, true}) {
    SCOPED_TRACE(sequential_repeat ? "repeated without MPI" : "repeated with mpirun");
    const fs::path d = dir_ / (sequential_repeat ? "seq-repeat" : "mpi-repeat");
    KillLeftovers leftovers{d.string()};
    Result killed = mpirun(d, "HOPPERFLOW_TEST_KILL_PARENT_AFTER_CHECKPOINT=1");
    EXPECT_NE(killed.status, 0) << killed.output;
    EXPECT_NE(killed.output.find("rank 2"), std::string::npos) << killed.output;  // mpirun names the lost rank
    EXPECT_NE(killed.output.find("signal 9"), std::string::npos) << killed.output;
    // The runs orphaned by the killed ranks stop at their next frame (SIGTERM from the rank's death).
    ASSERT_TRUE(wait_until_none_mention(d.string(), 20)) << "processes of the killed sweep are still running";
    std::size_t claims = 0, checkpointed_parts = 0;
    for (const auto& e : fs::directory_iterator(d / "runs")) {
      claims += e.path().extension() == ".claim";
      checkpointed_parts += e.path().extension() == ".part" && fs::exists(e.path().string() + ".ckpt");
    }
    EXPECT_GE(claims, 1u) << "the killed rank's claim";
    ASSERT_GE(checkpointed_parts, 1u) << "the killed rank's run, stopped after its checkpoint";
    // Without --quiet and one run at a time the runs say where they continue from.
    Result again = sequential_repeat ? hopper(fmt::format("reproduce {} --jobs 1 -o {}", sweep_spec, d.string()))
                                     : mpirun(d, "");
    ASSERT_EQ(again.status, 0) << again.output;
    if (sequential_repeat) {
      // Which checkpoint depends on how far each run got before the loss (t = 0.25, 0.5, ...).
      EXPECT_NE(again.output.find("from its checkpoint at t = "), std::string::npos) << again.output;
    } else {
      EXPECT_NE(again.output.find("on 3 ranks"), std::string::npos) << again.output;
    }
    for (const auto& e : fs::directory_iterator(d / "runs"))
      EXPECT_EQ(e.path().extension(), ".h5") << e.path() << " left behind";
    for (const char* run : {"A3_seed1", "A3_seed2", "A3.5_seed1", "A3.5_seed2"})
      EXPECT_TRUE(io::RunReader(d / "runs" / fmt::format("{}.h5", run)).status().complete) << run;
    expect_same_tables(seq, d);
    EXPECT_EQ(read(d / "report.md").find("missing |"), std::string::npos) << read(d / "report.md");
  }
}
#else
// Started by an MPI launcher, a hopper built without MPI refuses rather than running the sweep once per rank.
TEST_F(Sweep, WithoutMpiALaunchedSweepIsRefused) {
  Result r = shell(fmt::format("OMPI_COMM_WORLD_SIZE=3 OMPI_COMM_WORLD_RANK=0 {} reproduce {} -o {}", HOPPER_EXE,
                               spec(), (dir_ / "x").string()));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("built without MPI"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "x" / "runs"));
}
#endif

}  // namespace
