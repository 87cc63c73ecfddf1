// analyze_run on a synthetic run file written with io::RunWriter: every
// number has a known answer; bad inputs give messages naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/results.h"
#include "analysis/tables.h"
#include "app/commands.h"
#include "core/error.h"
#include "io/run_reader.h"
#include "tests/support/synthetic_run_file.h"

namespace hopperflow::analysis {
namespace {

namespace fs = std::filesystem;

class RunAnalysisTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Run files are written to memory-backed /dev/shm when there is one (flushes are slow on /tmp).
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    dir_ = base / fmt::format("hopper_analysis_test_{}", ::getpid());
    fs::create_directories(dir_);
    testdata::write_synthetic_run(dir_ / "a.h5", spec_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static inline fs::path dir_;
  static inline testdata::SyntheticRun spec_;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(RunAnalysisTest, KnownAnswers) {
  io::RunReader run(dir_ / "a.h5");
  AnalysisOptions o;
  o.top_fraction = 0.2;  // 10 of the 50 disks: exactly the chain
  const RunAnalysis r = analyze_run(run, o);
  const auto& s = spec_;
  // Region y in [10, 30] from the scene, wall margin 2 (default).
  EXPECT_EQ(r.region.rows(), 10);
  EXPECT_EQ(r.region.columns(), 8);
  EXPECT_EQ(r.frames, s.frames - static_cast<std::int64_t>(s.discard / s.tau));
  EXPECT_NEAR(r.t_begin, s.discard, 1e-9);
  // v_flow: noise of std 0.05 averaged over 80 boxes and 3600 correlated frames.
  ASSERT_TRUE(r.v_flow.available());
  EXPECT_NEAR(r.v_flow.value, s.v0, 4 * r.v_flow.error + 1e-4);
  EXPECT_LT(r.v_flow.error, 0.01);
  // One exit every two windows.
  EXPECT_NEAR(r.flux.value, 0.5 / s.tau, 0.01 / s.tau);
  // Momentum balance: linear profiles give exact gradients (noise averages out).
  EXPECT_NEAR(r.momentum.dx_sxy.value, s.shear_slope, 4 * r.momentum.dx_sxy.error + 1e-3);
  EXPECT_NEAR(r.momentum.dy_syy.value, -s.syy_slope, 4 * r.momentum.dy_syy.error + 1e-3);
  EXPECT_NEAR(r.momentum.mass_per_area, 4 / M_PI, 1e-12);  // d = 1, mass 1
  EXPECT_NEAR(r.momentum.weight_density.value, 0.8 * 4 / M_PI, 1e-6);
  // Time-averaged maps cover the whole grid.
  EXPECT_EQ(r.fields.vy.size(), r.fields.grid.size());
  EXPECT_NEAR(r.fields.phi[0], 0.8, 1e-6);
  // Autocorrelations: AR(1) with φ = 0.9 in every box and quantity.
  ASSERT_EQ(r.autocorrelation.size(), 5u);
  const double expected_tau = s.tau * std::log(0.1) / std::log(s.phi_ar);
  for (const auto& a : r.autocorrelation) {
    ASSERT_TRUE(a.tau_01.available()) << name(a.quantity);
    EXPECT_NEAR(a.tau_01.value, expected_tau, 4 * a.tau_01.error + 0.01) << name(a.quantity);
  }
  // Independent boxes: spatial correlations vanish beyond s = 0.
  ASSERT_EQ(r.spatial.size(), 10u);
  const auto* vy = r.space(Quantity::vy, Axis::y);
  ASSERT_NE(vy, nullptr);
  EXPECT_NEAR(vy->C[0], 1.0, 1e-12);
  EXPECT_NEAR(vy->C[1], 0.0, 0.05);
  // Chains: disks 0..9 in one vertical chain, aligned with the y stress axis.
  const ChainStats& c = r.chains;
  EXPECT_EQ(c.windows, r.frames / s.pairs_every);
  EXPECT_EQ(c.windows_with_positions, r.frames / s.trajectory_every);
  EXPECT_EQ(c.largest_ever, s.chain);
  EXPECT_DOUBLE_EQ(c.largest.value, s.chain);
  EXPECT_NEAR(c.stress_fraction.value, 9 * 50.0 / (9 * 50.0 + 1), 1e-12);
  EXPECT_NEAR(c.orientation_deg.value, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(c.overlap.value, 1.0);
  EXPECT_NEAR(c.lifetime.value, r.frames * s.tau, 1e-6);  // members for the whole run
}

// Exits stop at window 600 (t = 30) of 1000 (t = 50): clogged for 20 time
// units, found with the default 10, not with 25; a flowing run never is.
TEST_F(RunAnalysisTest, ClogFoundFromTheExitCount) {
  EXPECT_FALSE(analyze_run(io::RunReader(dir_ / "a.h5"), {}).clogged());
  testdata::SyntheticRun jam = spec_;
  jam.exits_stop = 600;
  testdata::write_synthetic_run(dir_ / "jam.h5", jam);
  io::RunReader run(dir_ / "jam.h5");
  const RunAnalysis r = analyze_run(run, {});
  ASSERT_TRUE(r.clogged());
  // The last exit is counted in window 599 (the count rises in odd windows), which ends at 600 tau.
  EXPECT_NEAR(r.clogged_at, 600 * jam.tau, 1e-9);
  AnalysisOptions patient;
  patient.clog_time = 25;
  EXPECT_FALSE(analyze_run(run, patient).clogged());
  fs::remove(dir_ / "jam.h5");

  // hopper.reflect_probability = 1: disks reach the outlet and bounce back, none exits. Flowing.
  testdata::SyntheticRun bounce = spec_;
  bounce.reflect_only = true;
  testdata::write_synthetic_run(dir_ / "bounce.h5", bounce);
  const RunAnalysis b = analyze_run(io::RunReader(dir_ / "bounce.h5"), {});
  EXPECT_FALSE(b.clogged()) << b.clogged_at;
  EXPECT_EQ(b.flux.value, 0.0);
  fs::remove(dir_ / "bounce.h5");
}

TEST_F(RunAnalysisTest, UntilAnalysesTheRunAsIfItHadEndedThere) {
  // The synthetic fields are drawn frame after frame from one seed, so a
  // 600-frame run is the first 600 frames of the 1000-frame one: --until at
  // its end must give exactly its numbers.
  testdata::SyntheticRun shorter = spec_;
  shorter.frames = 600;
  testdata::write_synthetic_run(dir_ / "short.h5", shorter);
  AnalysisOptions o;
  o.until = 600 * spec_.tau;
  const RunAnalysis cut = analyze_run(io::RunReader(dir_ / "a.h5"), o);
  const RunAnalysis ref = analyze_run(io::RunReader(dir_ / "short.h5"), {});
  fs::remove(dir_ / "short.h5");
  EXPECT_EQ(cut.frames, ref.frames);
  EXPECT_NEAR(cut.t_end, 600 * spec_.tau, 1e-9);
  EXPECT_EQ(cut.t_end, ref.t_end);
  EXPECT_EQ(cut.v_flow.value, ref.v_flow.value);
  EXPECT_EQ(cut.v_flow.error, ref.v_flow.error);
  EXPECT_EQ(cut.flux.value, ref.flux.value);
  const RunAnalysis full = analyze_run(io::RunReader(dir_ / "a.h5"), {});
  EXPECT_NE(cut.v_flow.value, full.v_flow.value);
  o.until = 0.5 * spec_.tau;  // before the first window ends
  const std::string msg = error_of([&] { analyze_run(io::RunReader(dir_ / "a.h5"), o); });
  EXPECT_NE(msg.find("--until"), std::string::npos) << msg;
}

TEST_F(RunAnalysisTest, ShortRunsAndBadRegionsNameFileAndRemedy) {
  io::RunReader run(dir_ / "a.h5");
  const std::string file = (dir_ / "a.h5").string();
  AnalysisOptions o;
  o.discard = 1000;
  auto msg = error_of([&] { analyze_run(run, o); });
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
  EXPECT_NE(msg.find("discarded"), std::string::npos) << msg;
  o = {};
  o.max_lag = 20;  // 400 frames per lag, 10 blocks need 8000 frames
  o.max_lag_auto = false;
  msg = error_of([&] { analyze_run(run, o); });
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
  EXPECT_NE(msg.find("--max-lag"), std::string::npos) << msg;
  o = {};
  o.region_y0 = 50;
  o.region_y1 = 60;
  msg = error_of([&] { analyze_run(run, o); });
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
  EXPECT_NE(msg.find("--region-y"), std::string::npos) << msg;
}

int run_cli(std::vector<std::string> args) {
  CLI::App app;
  app::add_analyze_command(app);
  args.insert(args.begin(), "analyze");
  std::vector<const char*> argv{"hopper"};
  for (auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const app::ExitCode& e) {
    return e.code;
  }
  return 0;
}

TEST_F(RunAnalysisTest, CliWritesTablesAndSummary) {
  const fs::path out = dir_ / "tables";
  testdata::write_synthetic_run(dir_ / "b.h5", spec_, 2);  // a second seed of the same opening
  ASSERT_EQ(run_cli({(dir_ / "a.h5").string(), (dir_ / "b.h5").string(), "-o", out.string(), "-q"}), 0);
  for (const char* t : {"runs.csv", "fields.csv", "autocorrelation.csv", "timescales.csv", "spatial_correlation.csv",
                        "lengths.csv", "momentum_balance.csv", "chains.csv", "chain_sizes.csv", "chain_orientation.csv",
                        "ensembles.csv", "ensemble_scales.csv", "sweep_fits.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(out / t)) << t;
  std::ifstream in(out / "autocorrelation.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "run,opening_d,quantity,lag_time,C,C_err");
  const auto j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_NEAR(j["runs"][0]["v_flow"]["value"].get<double>(), spec_.v0, 0.02);
  ASSERT_EQ(j["ensembles"].size(), 1u);  // same opening, two seeds
  EXPECT_EQ(j["ensembles"][0]["members"].size(), 2u);
  EXPECT_TRUE(j["sweep"]["A0"]["value"].is_null());  // one opening: no A0, with a note
  EXPECT_FALSE(j["sweep"]["A0"]["note"].get<std::string>().empty());
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Tables read back as runs and written again give the same tables: the
// sweep can be re-fitted from committed tables once the run files are gone.
TEST_F(RunAnalysisTest, TablesReadBackReproduceThemselves) {
  const fs::path first = dir_ / "first", again = dir_ / "again";
  ASSERT_EQ(run_cli({(dir_ / "a.h5").string(), "-o", first.string(), "-q", "--region-from-top", "10,40"}), 0);
  ASSERT_EQ(run_cli({first.string(), "-o", again.string(), "-q"}), 0);
  for (const auto& entry : fs::directory_iterator(first)) {
    const auto name = entry.path().filename();
    if (name == "summary.json") continue;  // options differ (the second command was given none)
    EXPECT_EQ(slurp(entry.path()), slurp(again / name)) << name;
  }
  auto a = nlohmann::json::parse(std::ifstream(first / "summary.json"));
  auto b = nlohmann::json::parse(std::ifstream(again / "summary.json"));
  EXPECT_EQ(a["runs"], b["runs"]);
  EXPECT_EQ(a["sweep"], b["sweep"]);
  EXPECT_TRUE(a["runs"][0]["region"]["from_top"].get<bool>());
  // The insertion line of the synthetic run is its box height: depths 10..40 below it.
  EXPECT_DOUBLE_EQ(a["runs"][0]["region"]["y1"].get<double>(), spec_.height - 10);
  // Lag times are printed without round-off noise.
  EXPECT_NE(slurp(first / "autocorrelation.csv").find(",0.15,"), std::string::npos);
  // A broken table names its file.
  std::ofstream(again / "spatial_correlation.csv") << "run,opening_d,quantity,axis,separation_d,C,C_err\nx,1,vy\n";
  const auto msg = error_of([&] { run_cli({again.string(), "-o", (dir_ / "third").string(), "-q"}); });
  EXPECT_NE(msg.find("spatial_correlation.csv"), std::string::npos) << msg;
}

TEST_F(RunAnalysisTest, OneBadFileStopsUnlessKeepGoing) {
  const fs::path bad = dir_ / "foreign.h5";
  std::ofstream(bad) << "not an HDF5 file\n";
  const fs::path out = dir_ / "kg";
  const auto msg = error_of([&] { run_cli({(dir_ / "a.h5").string(), bad.string(), "-o", out.string(), "-q"}); });
  EXPECT_NE(msg.find(bad.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("--keep-going"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_EQ(run_cli({(dir_ / "a.h5").string(), bad.string(), "-o", out.string(), "-q", "--keep-going"}), 1);
  const auto j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(j["runs"].size(), 1u);
  ASSERT_EQ(j["failed"].size(), 1u);
  EXPECT_EQ(j["failed"][0]["file"], bad.string());
}

}  // namespace
}  // namespace hopperflow::analysis
