#pragma once
// io::export_run — writes the particles (and, for XDMF, the box fields) of a
// run file in a format other tools open, without re-simulating:
//   .gsd   HOOMD-blue's GSD, "hoomd" schema (OVITO, HOOMD, freud, signac)
//   .xyz   extended XYZ with a Properties= header (OVITO, ASE)
//   .xdmf  an XDMF sidecar pointing into the run file itself (ParaView, VisIt)
// Formats and conventions: docs/export.md.
//
//   io::RunReader run("runs/a.h5");
//   io::ExportSummary s = io::export_run(run, "a.gsd", {.t0 = 100});
//
// CONTRACT (shared with app/).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "io/run_reader.h"

namespace hopperflow::io {

enum class ExportFormat { Gsd, Xyz, Xdmf };

// Which stored frames to export: trajectory frames (those with positions)
// whose window start lies in [t0, t1], then every `every`-th of those.
struct ExportSelection {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  std::int64_t every = 1;
  bool overwrite = false;  // replace an existing output file
};

struct ExportSummary {
  std::filesystem::path output;
  ExportFormat format = ExportFormat::Gsd;
  std::vector<std::int64_t> frames;  // run-file frame indices written
  std::int64_t particles = 0;
  std::uintmax_t bytes = 0;
};

// The format named by the output's extension (.gsd, .xyz/.extxyz, .xdmf/.xmf);
// throws Error naming the path otherwise.
ExportFormat export_format_of(const std::filesystem::path& output);
const char* export_format_name(ExportFormat f);

// The run-file frames a selection picks; throws Error if it picks none.
std::vector<std::int64_t> select_export_frames(const RunReader& run, const ExportSelection& sel);

// Writes `output` (under a temporary name, renamed when complete). Refuses an
// existing output unless sel.overwrite.
ExportSummary export_run(const RunReader& run, const std::filesystem::path& output, const ExportSelection& sel);

// The writers, each for an already selected frame list, to an open path.
void write_gsd(const RunReader& run, const std::vector<std::int64_t>& frames, const std::filesystem::path& out);
void write_extxyz(const RunReader& run, const std::vector<std::int64_t>& frames, const std::filesystem::path& out);
// `final_path` is where the sidecar will live: the run file is named relative to it.
void write_xdmf(const RunReader& run, const std::vector<std::int64_t>& frames, const std::filesystem::path& out,
                const std::filesystem::path& final_path);

// Type name of species k for viewers: "d" + diameter ("d1", "d1.2").
std::string species_type_name(const SceneDesc& scene, int k);

}  // namespace hopperflow::io
