// export_run: frame selection, output safety and dispatch to the format writers.
#include "io/export.h"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <system_error>

#include "core/error.h"

namespace hopperflow::io {
namespace fs = std::filesystem;

ExportFormat export_format_of(const fs::path& output) {
  std::string ext = output.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".gsd") return ExportFormat::Gsd;
  if (ext == ".xyz" || ext == ".extxyz") return ExportFormat::Xyz;
  if (ext == ".xdmf" || ext == ".xmf") return ExportFormat::Xdmf;
  throw Error(fmt::format("{}: unknown export format '{}' (use .gsd, .xyz or .xdmf)", output.string(),
                          ext.empty() ? "(no extension)" : ext));
}

const char* export_format_name(ExportFormat f) {
  switch (f) {
    case ExportFormat::Gsd: return "gsd";
    case ExportFormat::Xyz: return "extxyz";
    case ExportFormat::Xdmf: return "xdmf";
  }
  return "?";
}

std::string species_type_name(const SceneDesc& scene, int k) {
  if (k < 0 || static_cast<std::size_t>(k) >= scene.species.size()) return fmt::format("s{}", k);
  return fmt::format("d{:g}", scene.species[static_cast<std::size_t>(k)].diameter);
}

std::vector<std::int64_t> select_export_frames(const RunReader& run, const ExportSelection& sel) {
  if (sel.every < 1) throw Error(fmt::format("--every must be at least 1 (got {})", sel.every));
  if (sel.t1 < sel.t0) throw Error(fmt::format("--t1 ({:g}) is before --t0 ({:g})", sel.t1, sel.t0));
  const auto& times = run.frame_times();
  std::vector<std::int64_t> in_range;
  for (std::int64_t f : run.trajectory_frames())
    if (times[static_cast<std::size_t>(f)] >= sel.t0 && times[static_cast<std::size_t>(f)] <= sel.t1)
      in_range.push_back(f);
  std::vector<std::int64_t> out;
  for (std::size_t k = 0; k < in_range.size(); k += static_cast<std::size_t>(sel.every)) out.push_back(in_range[k]);
  if (out.empty()) {
    const auto& traj = run.trajectory_frames();
    if (traj.empty())
      throw Error(fmt::format("{}: holds no frame with positions (nothing to export)", run.path().string()));
    throw Error(fmt::format("{}: no frame with positions in t = [{:g}, {:g}] (positions are stored from t = {:g} "
                            "to t = {:g})",
                            run.path().string(), sel.t0, sel.t1, times[static_cast<std::size_t>(traj.front())],
                            times[static_cast<std::size_t>(traj.back())]));
  }
  return out;
}

ExportSummary export_run(const RunReader& run, const fs::path& output, const ExportSelection& sel) {
  ExportSummary s;
  s.output = output;
  s.format = export_format_of(output);
  s.frames = select_export_frames(run, sel);
  s.particles = run.particle_count();
  std::error_code ec;
  if (fs::equivalent(output, run.path(), ec))
    throw Error(fmt::format("{}: is the run file itself", output.string()));
  if (fs::exists(output, ec) && !sel.overwrite)
    throw Error(fmt::format("{}: exists (not overwritten; pass --force to replace it)", output.string()));
  if (fs::is_directory(output, ec)) throw Error(fmt::format("{}: is a directory", output.string()));
  fs::path dir = output.parent_path();
  if (!dir.empty() && !fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) throw Error(fmt::format("{}: cannot create directory {}: {}", output.string(), dir.string(), ec.message()));
  }
  fs::path tmp = output.string() + ".part";
  try {
    switch (s.format) {
      case ExportFormat::Gsd: write_gsd(run, s.frames, tmp); break;
      case ExportFormat::Xyz: write_extxyz(run, s.frames, tmp); break;
      case ExportFormat::Xdmf: write_xdmf(run, s.frames, tmp, output); break;
    }
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, output, ec);
  if (ec) throw Error(fmt::format("{}: cannot rename {} to it: {}", output.string(), tmp.string(), ec.message()));
  s.bytes = fs::file_size(output, ec);
  return s;
}

}  // namespace hopperflow::io
