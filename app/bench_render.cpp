#include "app/bench_render.h"

#include <fmt/core.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/run_reader.h"

extern char** environ;

namespace hopperflow::app {
namespace {

struct Sample {
  double cpu = 0, wall = 0;  // seconds
};

struct Case {
  std::string binary_label, size;
  std::filesystem::path binary;
  double t0 = 0, t1 = 0;
  std::int64_t frames = 0;
  std::vector<Sample> samples;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? std::nan("") : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// Runs argv as a child; CPU = user + system time of the child and all its threads.
Sample run_child(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (int rc = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ); rc != 0)
    throw Error(fmt::format("hopper bench --render: cannot start {}: {}", args[0], std::strerror(rc)));
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) != pid) throw Error(fmt::format("hopper bench --render: lost the child {}", args[0]));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error(fmt::format("hopper bench --render: '{} {}' failed (status {})", args[0], args[1], status));
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return {sec(ru.ru_utime) + sec(ru.ru_stime), wall};
}

bool large(const std::string& size) {
  int w = 0, h = 0;
  if (std::sscanf(size.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0)
    throw Error(fmt::format("hopper bench --render: size '{}' is not WxH", size));
  return static_cast<long>(w) * h > 1920L * 1080L;
}

}  // namespace

void run_render_bench(const RenderBenchOptions& opt) {
  io::RunReader run(opt.run);
  const auto& traj = run.trajectory_frames();
  if (traj.empty()) throw Error(fmt::format("{}: the run stored no positions to render", opt.run.string()));
  const double first = run.frame_times()[traj.front()], last = run.frame_times()[traj.back()];
  const double t0 = opt.t0 >= 0 ? std::max(opt.t0, first) : first + 0.4 * (last - first);
  if (t0 > last) throw Error(fmt::format("hopper bench --render: --t0 {:g} is after the last stored positions ({:g})", t0, last));
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  std::vector<std::pair<std::string, std::filesystem::path>> binaries;
  if (!opt.against.empty()) {
    if (access(opt.against.c_str(), X_OK) != 0)
      throw Error(fmt::format("hopper bench --render: --against {} is not an executable", opt.against.string()));
    binaries.emplace_back("against", std::filesystem::absolute(opt.against));
  }
  binaries.emplace_back("this", self);
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / fmt::format("hopper-bench-render-{}", getpid());
  std::filesystem::create_directories(tmp);
  std::vector<Case> cases;
  for (const auto& size : opt.sizes) {
    const double t1 = std::min(last, t0 + (large(size) ? opt.duration_large : opt.duration_1080));
    for (const auto& [label, bin] : binaries) {
      Case c{.binary_label = label, .size = size, .binary = bin, .t0 = t0, .t1 = t1, .frames = 0, .samples = {}};
      c.frames = static_cast<std::int64_t>(std::floor((t1 - t0) * 10 + 1e-9)) + 1;  // render's 10 frames per time unit
      cases.push_back(c);
    }
  }
  try {
    for (int r = 0; r < opt.repeats; ++r)
      for (Case& c : cases) {
        const std::string out = (tmp / fmt::format("{}_{}.mp4", c.binary_label, c.size)).string();
        std::filesystem::remove(out);
        c.samples.push_back(run_child({c.binary.string(), "render", opt.run.string(), "-o", out, "--t0",
                                       fmt::format("{}", c.t0), "--t1", fmt::format("{}", c.t1), "--size", c.size,
                                       "--no-panel-table", "-q"}));
        if (!opt.json)
          fmt::print(stderr, "  {} {} repeat {}: {:.1f} frames per CPU second, {:.1f} per wall second\n", c.binary_label,
                     c.size, r + 1, c.frames / c.samples.back().cpu, c.frames / c.samples.back().wall);
      }
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);

  auto rates = [](const Case& c, bool cpu) {
    std::vector<double> v;
    for (const Sample& s : c.samples) v.push_back(static_cast<double>(c.frames) / (cpu ? s.cpu : s.wall));
    return v;
  };
  if (opt.json) {
    nlohmann::json j;
    j["run"] = opt.run.string();
    j["what"] = "frames rendered + encoded per CPU second (user + system, all threads) and per wall second of one "
                "`hopper render` process, default dashboard, --no-panel-table";
    for (const Case& c : cases) {
      nlohmann::json s;
      s["binary"] = c.binary.string();
      s["role"] = c.binary_label;
      s["size"] = c.size;
      s["t0"] = c.t0;
      s["t1"] = c.t1;
      s["frames"] = c.frames;
      s["frames_per_cpu_second"] = median(rates(c, true));
      s["frames_per_wall_second"] = median(rates(c, false));
      s["repeats_cpu"] = rates(c, true);
      s["repeats_wall"] = rates(c, false);
      j["cases"].push_back(s);
    }
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("{:<8} {:<10} {:>7} {:>16} {:>14} {:>16} {:>14}\n", "binary", "size", "frames", "frames/CPU-s",
             "min..max", "frames/wall-s", "min..max");
  for (const Case& c : cases) {
    const auto cpu = rates(c, true), wall = rates(c, false);
    const auto [clo, chi] = std::minmax_element(cpu.begin(), cpu.end());
    const auto [wlo, whi] = std::minmax_element(wall.begin(), wall.end());
    fmt::print("{:<8} {:<10} {:>7} {:>16.1f} {:>14} {:>16.1f} {:>14}\n", c.binary_label, c.size, c.frames, median(cpu),
               fmt::format("{:.1f}..{:.1f}", *clo, *chi), median(wall), fmt::format("{:.1f}..{:.1f}", *wlo, *whi));
  }
  if (binaries.size() == 2)
    for (std::size_t k = 0; k + 1 < cases.size(); k += 2)
      fmt::print("{}: this / against = {:.2f} (frames per CPU second, ratio of medians)\n", cases[k].size,
                 median(rates(cases[k + 1], true)) / median(rates(cases[k], true)));
  fmt::print("median of {} alternated repeats; t = {:g} .. t0 + {:g} (up to 1920x1080) or + {:g} (larger); "
             "CPU = user + system of the whole render process\n",
             opt.repeats, t0, opt.duration_1080, opt.duration_large);
}

}  // namespace hopperflow::app
