#include "analysis/table_reader.h"

#include <fmt/core.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/error.h"

namespace hopperflow::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double num(const json& j) { return j.is_number() ? j.get<double>() : kNaN; }

Value value_of(const json& j) {
  if (!j.is_object()) return {};
  Value v{num(j.value("value", json())), num(j.value("error", json())), j.value("note", std::string())};
  return v;
}

StretchedExpFit stretched_of(const json& j) {
  StretchedExpFit f;
  if (!j.is_object()) return f;
  f.converged = j.value("converged", false);
  f.message = j.value("message", std::string());
  f.beta_fixed = j.value("beta_fixed", true);
  f.lambda = value_of(j.value("lambda", json()));
  f.beta = value_of(j.value("beta", json()));
  f.points = j.value("points", 0);
  f.residual = num(j.value("residual", json()));
  return f;
}

std::optional<Quantity> quantity_of(std::string_view n) {
  for (Quantity q : kQuantities)
    if (name(q) == n) return q;
  return std::nullopt;
}

// One CSV: the header's column names and the rows as text cells.
struct CsvTable {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;
  fs::path path;
  std::size_t at(const std::string& name) const {
    auto it = column.find(name);
    if (it == column.end()) throw Error(fmt::format("{}: no column '{}'", path.string(), name));
    return it->second;
  }
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else cells.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

CsvTable read_csv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot be read", path.string()));
  CsvTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw Error(fmt::format("{}: empty (no header)", path.string()));
  const auto header = split_csv_line(line);
  for (std::size_t k = 0; k < header.size(); ++k) t.column[header[k]] = k;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    t.rows.push_back(split_csv_line(line));
    if (t.rows.back().size() != header.size())
      throw Error(fmt::format("{}: line {} has {} cells, the header {}", path.string(), n, t.rows.back().size(),
                              header.size()));
  }
  return t;
}

double cell_number(const std::string& s, const CsvTable& t) {
  if (s == "nan" || s == "-nan") return kNaN;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw Error(fmt::format("{}: '{}' is not a number", t.path.string(), s));
}

}  // namespace

bool is_table_dir(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::is_regular_file(path / "summary.json", ec);
}

std::vector<RunAnalysis> read_run_tables(const fs::path& dir) {
  const fs::path sp = dir / "summary.json";
  json summary;
  {
    std::ifstream in(sp);
    if (!in) throw Error(fmt::format("{}: cannot be read", sp.string()));
    try {
      in >> summary;
    } catch (const json::exception& e) {
      throw Error(fmt::format("{}: not valid JSON ({})", sp.string(), e.what()));
    }
  }
  if (!summary.contains("runs") || !summary["runs"].is_array())
    throw Error(fmt::format("{}: no 'runs' array (not a `hopper analyze` summary)", sp.string()));

  std::vector<RunAnalysis> runs;
  std::map<std::string, std::size_t> by_path;
  for (const auto& j : summary["runs"]) {
    RunAnalysis r;
    try {
      r.path = j.at("file").get<std::string>();
      r.scene_name = j.value("scene", std::string());
      r.opening = num(j.at("opening"));
      r.funnel_angle = num(j.value("funnel_angle", json(0.0)));
      r.seed = j.value("seed", std::uint64_t{0});
      r.tau = num(j.at("tau"));
      r.t_begin = num(j.at("t_begin"));
      r.t_end = num(j.at("t_end"));
      r.frames = j.value("frames", std::int64_t{0});
      r.discard = num(j.value("discard", json()));
      const auto& g = j.at("region");
      r.region.y0 = num(g.at("y0"));
      r.region.y1 = num(g.at("y1"));
      r.region.wall_margin = num(g.at("wall_margin"));
      r.region.from_top = g.value("from_top", false);
      r.region.ix0 = g.at("ix")[0], r.region.ix1 = g.at("ix")[1];
      r.region.iy0 = g.at("iy")[0], r.region.iy1 = g.at("iy")[1];
      r.v_flow = value_of(j.at("v_flow"));
      r.flux = value_of(j.at("flux"));
      r.clogged_at = num(j.value("clogged_at", json()));
      const auto& m = j.at("momentum_balance");
      r.momentum.dx_sxy = value_of(m.at("dx_sxy"));
      r.momentum.dx_syx = value_of(m.at("dx_syx"));
      r.momentum.dy_syy = value_of(m.at("dy_syy"));
      r.momentum.weight_density = value_of(m.at("weight_density"));
      r.momentum.phi = num(m.at("phi"));
      r.momentum.mass_per_area = num(m.at("mass_per_area"));
      for (Quantity q : kQuantities) {
        Autocorrelation a;
        a.quantity = q;
        a.tau_01 = value_of(j.at("tau_01").at(std::string(name(q))));
        r.autocorrelation.push_back(std::move(a));
      }
      for (Axis axis : {Axis::y, Axis::x})
        for (Quantity q : kQuantities) {
          const auto& e = j.at("spatial").at(std::string(name(axis))).at(std::string(name(q)));
          SpatialCorrelation s;
          s.quantity = q;
          s.axis = axis;
          s.fixed_beta = stretched_of(e.at("fixed_beta"));
          s.free_beta = stretched_of(e.at("free_beta"));
          s.lambda_04 = value_of(e.at("lambda_04"));
          s.y_1e = value_of(e.at("length_1e"));
          r.spatial.push_back(std::move(s));
        }
      if (j.contains("chains")) {
        const auto& c = j["chains"];
        r.chains.windows = c.value("windows", std::int64_t{0});
        r.chains.windows_with_positions = c.value("windows_with_positions", std::int64_t{0});
        r.chains.top_fraction = num(c.value("top_fraction", json()));
        r.chains.mean_size = num(c.value("mean_size", json()));
        r.chains.largest = value_of(c.value("largest", json()));
        r.chains.largest_ever = c.value("largest_ever", std::int64_t{0});
        r.chains.stress_fraction = value_of(c.value("stress_fraction", json()));
        r.chains.collision_fraction = value_of(c.value("collision_fraction", json()));
        r.chains.orientation_deg = value_of(c.value("orientation_deg", json()));
        r.chains.overlap = value_of(c.value("overlap", json()));
        r.chains.lifetime = value_of(c.value("lifetime", json()));
      }
    } catch (const json::exception& e) {
      throw Error(fmt::format("{}: run entry {} is incomplete ({})", sp.string(), runs.size(), e.what()));
    }
    by_path[r.path] = runs.size();
    runs.push_back(std::move(r));
  }
  auto run_of = [&](const CsvTable& t, const std::vector<std::string>& row) -> RunAnalysis& {
    auto it = by_path.find(row[t.at("run")]);
    if (it == by_path.end())
      throw Error(fmt::format("{}: run '{}' is not in summary.json", t.path.string(), row[t.at("run")]));
    return runs[it->second];
  };

  {
    const auto t = read_csv(dir / "autocorrelation.csv");
    const auto cq = t.at("quantity"), cl = t.at("lag_time"), cc = t.at("C"), ce = t.at("C_err");
    for (const auto& row : t.rows) {
      auto q = quantity_of(row[cq]);
      if (!q) throw Error(fmt::format("{}: unknown quantity '{}'", t.path.string(), row[cq]));
      auto& a = run_of(t, row).autocorrelation[static_cast<int>(*q)];
      a.lag.push_back(cell_number(row[cl], t));
      a.C.push_back(cell_number(row[cc], t));
      a.C_err.push_back(cell_number(row[ce], t));
    }
  }
  {
    const auto t = read_csv(dir / "spatial_correlation.csv");
    const auto cq = t.at("quantity"), ca = t.at("axis"), cs = t.at("separation_d"), cc = t.at("C"),
               ce = t.at("C_err");
    for (const auto& row : t.rows) {
      auto q = quantity_of(row[cq]);
      if (!q || (row[ca] != "y" && row[ca] != "x"))
        throw Error(fmt::format("{}: unknown quantity or axis '{}', '{}'", t.path.string(), row[cq], row[ca]));
      const Axis axis = row[ca] == "y" ? Axis::y : Axis::x;
      auto& s = run_of(t, row).spatial[(axis == Axis::y ? 0 : kQuantities.size()) + static_cast<int>(*q)];
      s.separation.push_back(cell_number(row[cs], t));
      s.C.push_back(cell_number(row[cc], t));
      s.C_err.push_back(cell_number(row[ce], t));
    }
  }
  if (fs::exists(dir / "chain_sizes.csv")) {
    const auto t = read_csv(dir / "chain_sizes.csv");
    for (const auto& row : t.rows) {
      auto& h = run_of(t, row).chains.size_histogram;
      const auto size = static_cast<std::size_t>(cell_number(row[t.at("size")], t));
      if (h.size() <= size) h.resize(size + 1, 0);
      h[size] = static_cast<std::int64_t>(cell_number(row[t.at("chains")], t));
    }
  }
  if (fs::exists(dir / "chain_orientation.csv")) {
    const auto t = read_csv(dir / "chain_orientation.csv");
    for (const auto& row : t.rows) run_of(t, row).chains.orientation_histogram.push_back(cell_number(row[t.at("fraction")], t));
  }
  if (fs::exists(dir / "fields.csv")) {
    const auto t = read_csv(dir / "fields.csv");
    // The grid: box side from neighbouring centres, extent from the largest index.
    std::map<std::string, std::pair<int, int>> extent;
    for (const auto& row : t.rows) {
      auto& e = extent[row[t.at("run")]];
      e.first = std::max(e.first, std::stoi(row[t.at("ix")]) + 1);
      e.second = std::max(e.second, std::stoi(row[t.at("iy")]) + 1);
    }
    const char* names[] = {"count",        "vx_d_per_time", "vy_d_per_time", "sxx_mg_per_d",    "sxy_mg_per_d",
                           "syx_mg_per_d", "syy_mg_per_d",  "phi",           "ncoll_per_window"};
    std::size_t col[9];
    for (int k = 0; k < 9; ++k) col[k] = t.at(names[k]);
    for (const auto& row : t.rows) {
      auto& r = run_of(t, row);
      auto& f = r.fields;
      if (f.count.empty()) {
        const auto [nx, ny] = extent[r.path];
        f.grid.nx = nx;
        f.grid.ny = ny;
        for (auto* v : {&f.count, &f.vx, &f.vy, &f.sxx, &f.sxy, &f.syx, &f.syy, &f.phi, &f.ncoll})
          v->assign(f.grid.size(), kNaN);
        f.frames = r.frames;
      }
      const int ix = std::stoi(row[t.at("ix")]), iy = std::stoi(row[t.at("iy")]);
      const double x = cell_number(row[t.at("x_d")], t), y = cell_number(row[t.at("y_d")], t);
      if (ix == 0 && iy == 0) f.grid.box = 2 * x;
      // The last column/row may be partial: its centre is halfway to the edge.
      if (ix == f.grid.nx - 1) f.grid.width = 2 * x - ix * f.grid.box;
      if (iy == f.grid.ny - 1) f.grid.height = 2 * y - iy * f.grid.box;
      std::vector<double>* out[] = {&f.count, &f.vx, &f.vy, &f.sxx, &f.sxy, &f.syx, &f.syy, &f.phi, &f.ncoll};
      const auto c = f.grid.index(ix, iy);
      for (int k = 0; k < 9; ++k) (*out[k])[c] = cell_number(row[col[k]], t);
    }
  }
  return runs;
}

}  // namespace hopperflow::analysis
