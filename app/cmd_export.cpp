// `hopper export RUN.h5 -o OUT.{gsd,xyz,xdmf}`: the run's disks (and, for
// XDMF, its box fields) for OVITO, ParaView, VisIt, HOOMD or ASE, read from
// the run file without re-simulating (formats: docs/export.md).
#include <fmt/core.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "io/export.h"
#include "io/run_reader.h"

namespace hopperflow::app {
namespace {

struct ExportArgs {
  std::string run, output;
  io::ExportSelection sel;
  bool json = false;
};

void run_export(const ExportArgs& a) {
  io::RunReader run(a.run);
  io::ExportSummary s = io::export_run(run, a.output, a.sel);
  const auto& times = run.frame_times();
  if (a.json) {
    nlohmann::json j;
    j["run"] = a.run;
    j["output"] = s.output.string();
    j["format"] = io::export_format_name(s.format);
    j["frames"] = s.frames.size();
    j["particles"] = s.particles;
    j["bytes"] = s.bytes;
    j["t_first"] = times[static_cast<std::size_t>(s.frames.front())];
    j["t_last"] = times[static_cast<std::size_t>(s.frames.back())];
    j["run_frames"] = s.frames;
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("{}: {} frames of {} disks (t = {:g} .. {:g}) as {}, {:.2f} MB\n", s.output.string(), s.frames.size(),
             s.particles, times[static_cast<std::size_t>(s.frames.front())],
             times[static_cast<std::size_t>(s.frames.back())], io::export_format_name(s.format),
             static_cast<double>(s.bytes) / 1e6);
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  auto* cmd = app.add_subcommand("export", "Write a run's disks as GSD (HOOMD/OVITO), extended XYZ, or an XDMF "
                                           "sidecar for ParaView/VisIt");
  cmd->add_option("run", args->run, "Run file (.h5, or an unfinished .h5.part)")->required();
  cmd->add_option("-o,--output", args->output, "Output file; its extension picks the format: .gsd, .xyz, .xdmf")
      ->required()
      ->check(CLI::Validator(
          [](const std::string& out) -> std::string {
            try {
              io::export_format_of(out);
              return "";
            } catch (const Error& e) {
              return e.what();
            }
          },
          "FILE.{gsd,xyz,xdmf}"));
  cmd->add_option("--t0", args->sel.t0, "First window start time to export (default: the first stored)");
  cmd->add_option("--t1", args->sel.t1, "Last window start time to export (default: the last stored)");
  cmd->add_option("--every", args->sel.every, "Export every n-th frame with positions")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--force", args->sel.overwrite, "Replace an existing output file");
  cmd->add_flag("--json", args->json, "Print the summary as JSON");
  cmd->callback([args] { run_export(*args); });
}

}  // namespace hopperflow::app
