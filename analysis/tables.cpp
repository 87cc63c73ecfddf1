#include "analysis/tables.h"

#include <fmt/core.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/error.h"

namespace hopperflow::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A coordinate made as k · step (lag time, separation, box centre): printed
// with 12 significant digits so 3 · 0.05 reads 0.15, not 0.15000000000000002.
struct Coord {
  double v;
};

// One CSV file: header first, then rows; numbers in shortest round-trip
// form (coordinates to 12 digits), NaN as "nan", text quoted when it holds a
// comma or quote.
class Csv {
 public:
  Csv(const fs::path& path, std::string_view header) : path_(path), out_(path) {
    if (!out_) throw Error(fmt::format("{}: cannot be written", path.string()));
    out_ << header << '\n';
  }
  template <class... T>
  void row(const T&... cells) {
    bool first = true;
    ((out_ << (first ? "" : ",") << cell(cells), first = false), ...);
    out_ << '\n';
  }
  ~Csv() noexcept(false) {
    out_.close();
    if (!out_ && std::uncaught_exceptions() == 0) throw Error(fmt::format("{}: write failed", path_.string()));
  }

 private:
  static std::string cell(double v) { return fmt::format("{}", v); }
  static std::string cell(Coord c) { return fmt::format("{:.12g}", c.v); }
  static std::string cell(std::int64_t v) { return fmt::format("{}", v); }
  static std::string cell(int v) { return fmt::format("{}", v); }
  static std::string cell(std::uint64_t v) { return fmt::format("{}", v); }
  static std::string cell(bool v) { return v ? "1" : "0"; }
  static std::string cell(std::string_view s) {
    if (s.find_first_of(",\"\n") == std::string_view::npos) return std::string(s);
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  static std::string cell(const std::string& s) { return cell(std::string_view(s)); }
  static std::string cell(const char* s) { return cell(std::string_view(s)); }
  fs::path path_;
  std::ofstream out_;
};

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Openings as "6;7;8" (one CSV cell).
std::string openings_text(const std::vector<double>& a) {
  std::string s;
  for (double x : a) {
    if (!s.empty()) s += ';';
    s += fmt::format("{:g}", x);
  }
  return s;
}

json value_json(const Value& v) {
  json j{{"value", number(v.value)}, {"error", number(v.error)}};
  if (!v.note.empty()) j["note"] = v.note;
  return j;
}

json fit_json(const Fit& f) {
  json j{{"converged", f.converged}, {"message", f.message}, {"points", f.points}, {"residual", number(f.residual)}};
  for (std::size_t i = 0; i < f.names.size(); ++i) j["params"][f.names[i]] = value_json(f.param(f.names[i]));
  return j;
}

json stretched_json(const StretchedExpFit& f) {
  return {{"converged", f.converged},       {"message", f.message},       {"beta_fixed", f.beta_fixed},
          {"lambda", value_json(f.lambda)}, {"beta", value_json(f.beta)}, {"points", f.points},
          {"residual", number(f.residual)}};
}

json run_json(const RunAnalysis& r) {
  json j{{"file", r.path},
         {"scene", r.scene_name},
         {"opening", r.opening},
         {"funnel_angle", r.funnel_angle},
         {"seed", r.seed},
         {"tau", r.tau},
         {"t_begin", r.t_begin},
         {"t_end", r.t_end},
         {"discard", number(r.discard)},
         {"frames", r.frames},
         {"region",
          {{"y0", r.region.y0},
           {"y1", r.region.y1},
           {"wall_margin", r.region.wall_margin},
           {"from_top", r.region.from_top},
           {"ix", {r.region.ix0, r.region.ix1}},
           {"iy", {r.region.iy0, r.region.iy1}}}},
         {"v_flow", value_json(r.v_flow)},
         {"flux", value_json(r.flux)},
         {"clogged_at", number(r.clogged_at)}};
  const auto& m = r.momentum;
  j["momentum_balance"] = {{"dx_sxy", value_json(m.dx_sxy)}, {"dx_syx", value_json(m.dx_syx)},
                           {"dy_syy", value_json(m.dy_syy)}, {"weight_density", value_json(m.weight_density)},
                           {"phi", number(m.phi)},           {"mass_per_area", number(m.mass_per_area)}};
  for (const auto& a : r.autocorrelation) j["tau_01"][std::string(name(a.quantity))] = value_json(a.tau_01);
  for (const auto& s : r.spatial) {
    json& e = j["spatial"][std::string(name(s.axis))][std::string(name(s.quantity))];
    e = {{"fixed_beta", stretched_json(s.fixed_beta)},
         {"free_beta", stretched_json(s.free_beta)},
         {"lambda_04", value_json(s.lambda_04)},
         {"length_1e", value_json(s.y_1e)}};
  }
  const auto& c = r.chains;
  j["chains"] = {{"windows", c.windows},
                 {"windows_with_positions", c.windows_with_positions},
                 {"top_fraction", c.top_fraction},
                 {"mean_size", number(c.mean_size)},
                 {"largest", value_json(c.largest)},
                 {"largest_ever", c.largest_ever},
                 {"stress_fraction", value_json(c.stress_fraction)},
                 {"collision_fraction", value_json(c.collision_fraction)},
                 {"orientation_deg", value_json(c.orientation_deg)},
                 {"overlap", value_json(c.overlap)},
                 {"lifetime", value_json(c.lifetime)}};
  return j;
}

json ensemble_json(const EnsemblePoint& e, const std::vector<RunAnalysis>& runs) {
  json j{{"opening", e.opening},           {"v_flow", value_json(e.v_flow)},
         {"flux", value_json(e.flux)},     {"inv_v_flow", value_json(e.inv_v_flow)},
         {"y_s", value_json(e.y_s)},       {"dx_sxy", value_json(e.dx_sxy)},
         {"dy_syy", value_json(e.dy_syy)}, {"weight_density", value_json(e.weight_density)}};
  j["members"] = json::array();
  for (auto i : e.members) j["members"].push_back(runs[i].path);
  j["clogged"] = json::array();
  for (auto i : e.clogged) j["clogged"].push_back(runs[i].path);
  for (std::size_t q = 0; q < kQuantities.size(); ++q) {
    const std::string n(name(kQuantities[q]));
    j["tau_01"][n] = value_json(e.tau_01[q]);
    j["lambda_y"][n] = value_json(e.lambda_y[q]);
    j["lambda_04_y"][n] = value_json(e.lambda_04_y[q]);
    j["lambda_free_y"][n] = value_json(e.lambda_free_y[q]);
    j["beta_free_y"][n] = value_json(e.beta_free_y[q]);
  }
  return j;
}

}  // namespace

json summary_json(const SweepAnalysis& sw, const AnalysisOptions& o,
                  const std::vector<std::pair<std::string, std::string>>& failed) {
  json j;
  // A setting not given on the command line is the runs' own scene value:
  // that value, or the list of distinct values when the runs differ.
  auto opt = [&](const std::optional<double>& v, auto of_run) {
    if (v) return json(*v);
    std::vector<double> seen;
    for (const auto& r : sw.runs)
      if (std::find(seen.begin(), seen.end(), of_run(r)) == seen.end()) seen.push_back(of_run(r));
    if (seen.size() == 1) return json(seen[0]);
    json a = json::array();
    for (double x : seen) a.push_back(number(x));
    return a;
  };
  j["options"] = {{"region_y0", opt(o.region_y0, [](const RunAnalysis& r) { return r.region.y0; })},
                  {"region_y1", opt(o.region_y1, [](const RunAnalysis& r) { return r.region.y1; })},
                  {"region_from_top", o.region_from_top0 ? json{*o.region_from_top0, *o.region_from_top1} : json(nullptr)},
                  {"wall_margin", opt(o.wall_margin, [](const RunAnalysis& r) { return r.region.wall_margin; })},
                  {"discard", opt(o.discard, [](const RunAnalysis& r) { return r.discard; })},
                  {"max_lag", o.max_lag},
                  {"beta", o.beta},
                  {"spatial_norm", std::string(name(o.spatial_norm))},
                  {"top_fraction", o.top_fraction},
                  {"blocks", o.blocks},
                  {"bootstrap", o.bootstrap},
                  {"bootstrap_seed", o.bootstrap_seed},
                  {"chain_windows", o.chain_windows},
                  {"clog_time", o.clog_time},
                  {"keep_clogged", o.keep_clogged},
                  {"fixed_a0", o.fixed_a0},
                  {"window_v_min", o.window_v_min},
                  {"window_count", o.window_count}};
  j["units"] = {{"length", "d (small-disk diameter)"},
                {"time", "sqrt(d/g)"},
                {"velocity", "d / sqrt(d/g)"},
                {"stress", "m g / d (m: small-disk mass)"},
                {"stress_gradient", "m g / d^2"}};
  j["runs"] = json::array();
  for (const auto& r : sw.runs) j["runs"].push_back(run_json(r));
  j["ensembles"] = json::array();
  for (const auto& e : sw.ensembles) j["ensembles"].push_back(ensemble_json(e, sw.runs));
  json& s = j["sweep"];
  s["v_flow_linear"] = fit_json(sw.v_flow_linear);
  s["A0"] = value_json(sw.A0);
  for (const auto& q : sw.tau_vs_inv_v) s["tau_vs_inv_v_flow"][std::string(name(q.quantity))] = fit_json(q.fit);
  for (const auto& p : sw.power_laws) s["power_laws"][p.quantity] = fit_json(p.fit);
  s["A0_window"] = value_json(sw.A0_window);
  s["window_openings"] = sw.window_openings;
  s["crossover_A"] = value_json(sw.crossover_A);
  s["power_law_variants"] = json::array();
  for (const auto& p : sw.power_law_variants)
    s["power_law_variants"].push_back({{"quantity", p.quantity},
                                       {"method", p.method},
                                       {"a0_mode", p.a0_mode},
                                       {"window", p.window},
                                       {"a0", value_json(p.a0)},
                                       {"openings", p.openings},
                                       {"fit", fit_json(p.fit)}});
  j["warnings"] = sw.warnings;
  j["failed"] = json::array();
  for (const auto& [file, why] : failed) j["failed"].push_back({{"file", file}, {"error", why}});
  return j;
}

void write_tables(const SweepAnalysis& sw, const AnalysisOptions& options, const fs::path& dir,
                  const std::vector<std::pair<std::string, std::string>>& failed) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  {
    Csv t(dir / "runs.csv",
          "run,opening_d,funnel_angle_deg,seed,tau_time,t_begin_time,t_end_time,frames,region_y0_d,region_y1_d,wall_margin_d,"
          "region_columns,region_rows,v_flow_d_per_time,v_flow_err_d_per_time,flux_per_time,flux_err_per_time,"
          "clogged_at_time,region_from_top");
    for (const auto& r : sw.runs)
      t.row(r.path, r.opening, r.funnel_angle, r.seed, r.tau, r.t_begin, r.t_end, r.frames, r.region.y0, r.region.y1,
            r.region.wall_margin, r.region.columns(), r.region.rows(), r.v_flow.value, r.v_flow.error, r.flux.value,
            r.flux.error, r.clogged_at, r.region.from_top);
  }
  {
    Csv t(dir / "fields.csv",
          "run,opening_d,ix,iy,x_d,y_d,count,vx_d_per_time,vy_d_per_time,sxx_mg_per_d,sxy_mg_per_d,syx_mg_per_d,"
          "syy_mg_per_d,phi,ncoll_per_window");
    for (const auto& r : sw.runs) {
      const auto& f = r.fields;
      for (int iy = 0; iy < f.grid.ny; ++iy)
        for (int ix = 0; ix < f.grid.nx; ++ix) {
          const auto c = f.grid.index(ix, iy);
          t.row(r.path, r.opening, ix, iy, Coord{f.grid.x_center(ix)}, Coord{f.grid.y_center(iy)}, f.count[c], f.vx[c], f.vy[c],
                f.sxx[c], f.sxy[c], f.syx[c], f.syy[c], f.phi[c], f.ncoll[c]);
        }
    }
  }
  {
    Csv t(dir / "autocorrelation.csv", "run,opening_d,quantity,lag_time,C,C_err");
    for (const auto& r : sw.runs)
      for (const auto& a : r.autocorrelation)
        for (std::size_t k = 0; k < a.C.size(); ++k)
          t.row(r.path, r.opening, name(a.quantity), Coord{a.lag[k]}, a.C[k], a.C_err[k]);
  }
  {
    Csv t(dir / "timescales.csv", "run,opening_d,quantity,tau_01_time,tau_01_err_time,note");
    for (const auto& r : sw.runs)
      for (const auto& a : r.autocorrelation)
        t.row(r.path, r.opening, name(a.quantity), a.tau_01.value, a.tau_01.error, a.tau_01.note);
  }
  {
    Csv t(dir / "spatial_correlation.csv", "run,opening_d,quantity,axis,separation_d,C,C_err");
    for (const auto& r : sw.runs)
      for (const auto& s : r.spatial)
        for (std::size_t k = 0; k < s.C.size(); ++k)
          t.row(r.path, r.opening, name(s.quantity), name(s.axis), Coord{s.separation[k]}, s.C[k], s.C_err[k]);
  }
  {
    Csv t(dir / "lengths.csv", "run,opening_d,quantity,axis,method,lambda_d,lambda_err_d,beta,beta_err,converged,note");
    for (const auto& r : sw.runs)
      for (const auto& s : r.spatial) {
        for (const auto* f : {&s.fixed_beta, &s.free_beta})
          t.row(r.path, r.opening, name(s.quantity), name(s.axis), f->beta_fixed ? "fit_fixed_beta" : "fit_free_beta",
                f->lambda.value, f->lambda.error, f->beta.value, f->beta.error, f->converged,
                f->converged ? std::string() : f->message);
        t.row(r.path, r.opening, name(s.quantity), name(s.axis), "crossing_0.4", s.lambda_04.value, s.lambda_04.error,
              kNaN, kNaN, s.lambda_04.available(), s.lambda_04.note);
        t.row(r.path, r.opening, name(s.quantity), name(s.axis), "crossing_1/e", s.y_1e.value, s.y_1e.error, kNaN, kNaN,
              s.y_1e.available(), s.y_1e.note);
      }
  }
  {
    Csv t(dir / "momentum_balance.csv",
          "run,opening_d,dx_sxy_mg_per_d2,dx_sxy_err_mg_per_d2,dx_syx_mg_per_d2,dx_syx_err_mg_per_d2,dy_syy_mg_per_d2,"
          "dy_syy_err_mg_per_d2,weight_density_mg_per_d2,weight_density_err_mg_per_d2,phi,mass_per_area_m_per_d2");
    for (const auto& r : sw.runs) {
      const auto& m = r.momentum;
      t.row(r.path, r.opening, m.dx_sxy.value, m.dx_sxy.error, m.dx_syx.value, m.dx_syx.error, m.dy_syy.value,
            m.dy_syy.error, m.weight_density.value, m.weight_density.error, m.phi, m.mass_per_area);
    }
  }
  {
    Csv t(dir / "chains.csv",
          "run,opening_d,windows,windows_with_positions,top_fraction,mean_size,largest_mean,largest_err,largest_ever,"
          "stress_fraction,stress_fraction_err,collision_fraction,collision_fraction_err,orientation_deg,"
          "orientation_err_deg,overlap,overlap_err,lifetime_time,lifetime_err_time");
    // largest_mean/largest_err/largest_ever count disks; the fractions and overlap are pure numbers.
    for (const auto& r : sw.runs) {
      const auto& c = r.chains;
      t.row(r.path, r.opening, c.windows, c.windows_with_positions, c.top_fraction, c.mean_size, c.largest.value,
            c.largest.error, c.largest_ever, c.stress_fraction.value, c.stress_fraction.error,
            c.collision_fraction.value, c.collision_fraction.error, c.orientation_deg.value, c.orientation_deg.error,
            c.overlap.value, c.overlap.error, c.lifetime.value, c.lifetime.error);
    }
  }
  {
    Csv t(dir / "chain_sizes.csv", "run,opening_d,size,chains");
    for (const auto& r : sw.runs)
      for (std::size_t s = 1; s < r.chains.size_histogram.size(); ++s)
        t.row(r.path, r.opening, s, r.chains.size_histogram[s]);
  }
  {
    Csv t(dir / "chain_orientation.csv", "run,opening_d,angle_lo_deg,angle_hi_deg,fraction");
    for (const auto& r : sw.runs)
      for (std::size_t b = 0; b < r.chains.orientation_histogram.size(); ++b)
        t.row(r.path, r.opening, 10.0 * b, 10.0 * (b + 1), r.chains.orientation_histogram[b]);
  }
  {
    Csv t(dir / "ensembles.csv",
          "opening_d,members,v_flow_d_per_time,v_flow_err_d_per_time,inv_v_flow_time_per_d,inv_v_flow_err_time_per_d,"
          "flux_per_time,flux_err_per_time,y_s_d,y_s_err_d,dx_sxy_mg_per_d2,dx_sxy_err_mg_per_d2,dy_syy_mg_per_d2,"
          "dy_syy_err_mg_per_d2,weight_density_mg_per_d2,weight_density_err_mg_per_d2,clogged_runs");
    for (const auto& e : sw.ensembles)
      t.row(e.opening, e.members.size(), e.v_flow.value, e.v_flow.error, e.inv_v_flow.value, e.inv_v_flow.error,
            e.flux.value, e.flux.error, e.y_s.value, e.y_s.error, e.dx_sxy.value, e.dx_sxy.error, e.dy_syy.value,
            e.dy_syy.error, e.weight_density.value, e.weight_density.error, e.clogged.size());
  }
  {
    Csv t(dir / "ensemble_scales.csv",
          "opening_d,quantity,tau_01_time,tau_01_err_time,lambda_d,lambda_err_d,lambda_04_d,lambda_04_err_d,"
          "lambda_free_d,lambda_free_err_d,beta_free,beta_free_err");
    for (const auto& e : sw.ensembles)
      for (std::size_t q = 0; q < kQuantities.size(); ++q)
        t.row(e.opening, name(kQuantities[q]), e.tau_01[q].value, e.tau_01[q].error, e.lambda_y[q].value,
              e.lambda_y[q].error, e.lambda_04_y[q].value, e.lambda_04_y[q].error, e.lambda_free_y[q].value,
              e.lambda_free_y[q].error, e.beta_free_y[q].value, e.beta_free_y[q].error);
  }
  {
    Csv t(dir / "sweep_fits.csv", "fit,parameter,value,error,converged,points,message");
    auto fit_rows = [&](const std::string& fit, const Fit& f) {
      for (std::size_t i = 0; i < f.names.size(); ++i)
        t.row(fit, f.names[i], f.converged ? f.params[i] : kNaN, f.converged ? f.errors[i] : kNaN, f.converged,
              f.points, f.message);
    };
    fit_rows("v_flow_linear", sw.v_flow_linear);
    t.row("A0", "A0", sw.A0.value, sw.A0.error, sw.A0.available(), sw.v_flow_linear.points, sw.A0.note);
    for (const auto& q : sw.tau_vs_inv_v) fit_rows(fmt::format("tau_vs_inv_v_flow_{}", name(q.quantity)), q.fit);
    for (const auto& p : sw.power_laws) fit_rows("power_law_" + p.quantity, p.fit);
    t.row("A0_window", "A0", sw.A0_window.value, sw.A0_window.error, sw.A0_window.available(),
          sw.window_openings.size(), sw.A0_window.note);
    t.row("crossover", "A", sw.crossover_A.value, sw.crossover_A.error, sw.crossover_A.available(),
          sw.ensembles.size(), sw.crossover_A.note);
  }
  {
    Csv t(dir / "power_laws.csv",
          "quantity,method,a0_mode,a0_d,a0_err_d,window,openings_d,exponent,exponent_err,prefactor,prefactor_err,"
          "converged,points,message");
    for (const auto& p : sw.power_law_variants) {
      const Value e = p.fit.param("exponent"), c = p.fit.param("prefactor");
      t.row(p.quantity, p.method, p.a0_mode, p.a0.value, p.a0.error, p.window, openings_text(p.openings), e.value,
            e.error, c.value, c.error, p.fit.converged, p.fit.points, p.fit.message);
    }
  }
  const fs::path json_path = dir / "summary.json";
  std::ofstream js(json_path);
  js << summary_json(sw, options, failed).dump(2) << '\n';
  js.close();
  if (!js) throw Error(fmt::format("{}: write failed", json_path.string()));
}

const std::vector<std::string>& table_file_names() {
  static const std::vector<std::string> names = {
      "runs.csv", "fields.csv", "autocorrelation.csv", "timescales.csv", "spatial_correlation.csv", "lengths.csv",
      "momentum_balance.csv", "chains.csv", "chain_sizes.csv", "chain_orientation.csv", "ensembles.csv",
      "ensemble_scales.csv", "sweep_fits.csv", "power_laws.csv", "summary.json"};
  return names;
}

namespace {

std::string pm(const Value& v, int digits = 3) {
  if (!v.available()) return "n/a";
  if (!std::isfinite(v.error)) return fmt::format("{:.{}g}", v.value, digits);
  return fmt::format("{:.{}g} ± {:.2g}", v.value, digits, v.error);
}

}  // namespace

std::string text_summary(const SweepAnalysis& sw) {
  std::string s;
  for (const auto& r : sw.runs) {
    const auto* syy = r.space(Quantity::syy, Axis::y);
    const auto* vy = r.space(Quantity::vy, Axis::y);
    const auto* sxy = r.autocorr(Quantity::sxy);
    s += fmt::format("{}: A = {:g}, seed {}, t = {:g}..{:g} ({} frames)\n", r.path, r.opening, r.seed, r.t_begin,
                     r.t_end, r.frames);
    if (r.clogged()) s += fmt::format("  CLOGGED at t = {:.4g} (no exit after that)\n", r.clogged_at);
    s += fmt::format("  v_flow = {}  flux = {} /time  tau_0.1(sxy) = {}\n", pm(r.v_flow), pm(r.flux),
                     sxy ? pm(sxy->tau_01) : "n/a");
    s += fmt::format("  lambda(vy) = {}  lambda(syy) = {}  (beta = {:g} fixed)\n",
                     vy ? pm(vy->fixed_beta.lambda) : "n/a", syy ? pm(syy->fixed_beta.lambda) : "n/a",
                     vy ? vy->fixed_beta.beta.value : kNaN);
    s += fmt::format("  dx sxy = {}  dy syy = {}  weight density = {}\n", pm(r.momentum.dx_sxy), pm(r.momentum.dy_syy),
                     pm(r.momentum.weight_density));
    s += fmt::format("  chains: {} windows, largest {} disks, stress share {}\n", r.chains.windows,
                     pm(r.chains.largest), pm(r.chains.stress_fraction));
  }
  if (sw.ensembles.size() > 1) {
    s += fmt::format("sweep over {} openings: A0 = {}\n", sw.ensembles.size(), pm(sw.A0));
    for (const auto& p : sw.power_laws)
      s += fmt::format("  {} ~ (A - A0)^p: p = {}{}\n", p.quantity, pm(p.fit.param("exponent")),
                       p.fit.converged ? "" : " (" + p.fit.message + ")");
    s += fmt::format("  shear/pressure gradient crossover at A = {}{}\n", pm(sw.crossover_A),
                     sw.crossover_A.note.empty() ? "" : " (" + sw.crossover_A.note + ")");
    s += fmt::format("  paper window (openings {}): A0 = {}\n", openings_text(sw.window_openings), pm(sw.A0_window));
    s += "  exponents side by side (power_laws.csv): quantity method | A0 fitted all, fixed all, fitted window, "
         "fixed window\n";
    const std::size_t per = sw.power_law_variants.size() / 4;
    for (std::size_t k = 0; k < per; ++k) {
      const auto& v = sw.power_law_variants;
      s += fmt::format("    {} {} | {} | {} | {} | {}\n", v[k].quantity, v[k].method,
                       pm(v[k].fit.param("exponent")), pm(v[per + k].fit.param("exponent")),
                       pm(v[2 * per + k].fit.param("exponent")), pm(v[3 * per + k].fit.param("exponent")));
    }
  }
  for (const auto& w : sw.warnings) s += "warning: " + w + "\n";
  return s;
}

}  // namespace hopperflow::analysis
