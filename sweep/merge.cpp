#include "sweep/merge.h"

#include <fmt/core.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "sweep/process.h"

namespace hopperflow::sweep {
namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    out.flush();
    if (!out) throw Error(fmt::format("{}: cannot be written", tmp.string()));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(fmt::format("{}: cannot be written: {}", path.string(), ec.message()));
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// The commits of the finished runs, one row per plan item.
std::string provenance_csv(const Plan& plan, const MergeReport& m) {
  std::string s = "index,opening,seed,state,file,creator_version,commit,dirty\n";
  for (const auto& it : plan.items) {
    const ItemStatus& st = m.items[it.index];
    s += fmt::format("{},{},{},{},{},{},{},{}\n", it.index, it.opening, it.seed, state_name(st.state),
                     csv_field(it.output.string()), csv_field(st.creator.version), csv_field(st.creator.commit),
                     finished(st.state) ? (st.creator.dirty ? "1" : "0") : "");
  }
  return s;
}

}  // namespace

std::string report_text(const Plan& plan, const MergeReport& m) {
  std::size_t count[5] = {};
  for (const auto& st : m.items) ++count[static_cast<int>(st.state)];
  std::string s = fmt::format("# Sweep {}\n\n{} runs of {}: {} complete, {} clogged, {} partial, {} missing, {} foreign.\n\n",
                              plan.dir.string(), plan.items.size(), plan.scene.string(), count[2], count[3], count[1],
                              count[0], count[4]);
  s += "| # | opening | seed | state | run file | written by | note |\n|---|---|---|---|---|---|---|\n";
  for (const auto& it : plan.items) {
    const ItemStatus& st = m.items[it.index];
    s += fmt::format("| {} | {:g} | {} | {} | {} | {} | {} |\n", it.index, it.opening, it.seed, state_name(st.state),
                     fs::relative(it.output, plan.dir).string(),
                     st.creator.version.empty() ? "" : "hopperflow " + st.creator.version, st.detail);
  }
  std::vector<std::size_t> todo;
  for (const auto& it : plan.items)
    if (!finished(m.items[it.index].state)) todo.push_back(it.index);
  if (!todo.empty()) {
    s += "\nNot finished (run each with `hopper reproduce --task I -o DIR`, or all with `hopper reproduce -o DIR`):";
    for (auto i : todo) s += fmt::format(" {}", i);
    s += "\n";
  }
  if (count[3] > 0) s += "\nClogged runs are analysed but left out of their opening's ensemble (tables/summary.json).\n";
  auto step = [](int rc) { return rc < 0 ? std::string("not run") : rc == 0 ? std::string("ok") : fmt::format("failed ({})", rc); };
  s += fmt::format("\nAnalysis of the {} finished runs: tables/ {}, figures/ {}.\n", m.finished, step(m.analyze_status),
                   step(m.figures_status));
  return s;
}

MergeReport merge(const Plan& plan, const ExecOptions& opt) {
  MergeReport m;
  std::vector<std::string> files;
  for (const auto& it : plan.items) {
    m.items.push_back(inspect(plan, it));
    if (finished(m.items.back().state)) files.push_back(it.output.string()), ++m.finished;
  }
  auto self = [&](std::vector<std::string> args) {
    if (opt.log) opt.log(shell_command("hopper", args));
    return wait_process(start_process(opt.executable, args));
  };
  if (!files.empty()) {
    std::vector<std::string> analyze{"analyze"}, figures{"figures"};
    analyze.insert(analyze.end(), files.begin(), files.end());
    figures.insert(figures.end(), files.begin(), files.end());
    // The sweep's own tables and figures, regenerated from the plan's runs.
    analyze.insert(analyze.end(), {"-o", plan.tables_dir().string(), "--force"});
    figures.insert(figures.end(), {"-o", plan.figures_dir().string(), "--force"});
    m.analyze_status = self(analyze);
    if (m.analyze_status != kInterruptedStatus) m.figures_status = self(figures);
  }
  std::error_code ec;
  fs::create_directories(plan.tables_dir(), ec);
  write_file(plan.tables_dir() / "provenance.csv", provenance_csv(plan, m));
  write_file(plan.dir / "report.md", report_text(plan, m));
  return m;
}

}  // namespace hopperflow::sweep
