#include "render/movie/panel_table.h"

#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "render/image.h"

namespace hopperflow::render {

namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.8g}", v) : ""; }

nlohmann::json jnum(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json scale_json(const ColorScale& s) {
  return {{"colormap", s.colormap}, {"lo", s.lo}, {"hi", s.hi}, {"scale", s.log ? "log" : "linear"}};
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << text;
    out.close();
    if (!out) throw Error(fmt::format("{}: cannot write", path.string()));
  });
}

}  // namespace

void write_panel_table(const PanelTable& t, const std::filesystem::path& csv, const std::filesystem::path& json) {
  std::string c;
  c += fmt::format("# hopperflow movie panels: scene {}, run {}\n", t.scene, t.run);
  c += fmt::format("# disk colours: collision frequency (collisions per disk per unit time) over {:g} time units, {}\n",
                   t.collision_window, describe(t.colors.disks));
  for (const auto& f : t.colors.fields)
    c += fmt::format("# field colours: {} ({}) mean over {:g} time units, {}{}\n", f.field->name, f.field->unit,
                     t.field_window, describe(f.scale), f.diverging ? " (diverging, symmetric about 0)" : "");
  c += fmt::format("# live panels: windows from t = {:g} (analysis discard) to live_t_end; beta = {:g}\n", t.discard,
                   t.beta);
  c += "time,shown_time,outflow_per_time,v_flow_now,live_t_end,live_frames,flux_per_time,flux_err_per_time,"
       "v_flow,v_flow_err,lambda_vy_d,lambda_vy_err_d,lambda_syy_d,lambda_syy_err_d,tau_sxy,tau_sxy_err\n";
  for (const PanelRow& r : t.rows)
    c += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", num(r.time), num(r.shown_time), num(r.outflow),
                     num(r.v_flow_now), num(r.live_t_end), r.live_frames, num(r.flux.value), num(r.flux.error),
                     num(r.v_flow.value), num(r.v_flow.error), num(r.lambda_vy.value), num(r.lambda_vy.error),
                     num(r.lambda_syy.value), num(r.lambda_syy.error), num(r.tau_sxy.value), num(r.tau_sxy.error));

  nlohmann::json j;
  j["scene"] = t.scene;
  j["run"] = t.run;
  j["units"] = {{"time", "sqrt(d/g)"}, {"length", "d"}, {"velocity", "sqrt(g d)"}, {"outflow", "disks per unit time"},
                {"collision_frequency", "collisions per disk per unit time"}, {"stress", "m g / d"}};
  j["colors"]["disks"] = scale_json(t.colors.disks);
  j["colors"]["disks"]["window"] = t.collision_window;
  j["colors"]["disks"]["rule"] = t.colors.disks_fixed ? "given" : "run";
  for (const auto& f : t.colors.fields) {
    auto& e = j["colors"]["fields"][std::string(f.field->name)];
    e = scale_json(f.scale);
    e["diverging"] = f.diverging;
    e["window"] = t.field_window;
    e["rule"] = f.fixed ? "given" : "run";
  }
  j["live"] = {{"discard", t.discard}, {"beta", t.beta}, {"series_smoothing", t.series_smooth}};
  for (const auto& [k, v] : t.options) j["options"][k] = v;
  auto value = [](const analysis::Value& v) { return nlohmann::json{{"value", jnum(v.value)}, {"error", jnum(v.error)}}; };
  j["frames"] = nlohmann::json::array();
  for (const PanelRow& r : t.rows)
    j["frames"].push_back({{"time", r.time},
                           {"shown_time", r.shown_time},
                           {"outflow", jnum(r.outflow)},
                           {"v_flow_now", jnum(r.v_flow_now)},
                           {"live_t_end", r.live_t_end},
                           {"live_frames", r.live_frames},
                           {"flux", value(r.flux)},
                           {"v_flow", value(r.v_flow)},
                           {"lambda_vy", value(r.lambda_vy)},
                           {"lambda_syy", value(r.lambda_syy)},
                           {"tau_sxy", value(r.tau_sxy)}});
  write_text(csv, c);
  write_text(json, j.dump(1) + "\n");
}

}  // namespace hopperflow::render
