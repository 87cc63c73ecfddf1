#include "render/movie/dashboard.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "core/error.h"
#include "render/draw.h"
#include "render/plot/plot_render.h"

namespace hopperflow::render {

namespace {

const Color kInk{0.1f, 0.1f, 0.1f, 1};

std::string value_text(const analysis::Value& v, const char* unit, int digits = 2) {
  if (!v.available()) return "n/a";
  std::string s = fmt::format("{:.{}f}", v.value, digits);
  if (std::isfinite(v.error)) s += fmt::format(" ± {:.{}f}", v.error, digits);
  if (unit && *unit) s += fmt::format(" {}", unit);
  return s;
}

plot::Axes axes(const std::string& title, const std::string& x, const std::string& y, double x0, double x1, double y0,
                double y1) {
  plot::Axes ax;
  ax.title = title;
  ax.x = {.label = x, .scale = plot::Scale::Linear, .min = x0, .max = x1};
  ax.y = {.label = y, .scale = plot::Scale::Linear, .min = y0, .max = y1};
  return ax;
}

}  // namespace

struct Dashboard::Impl {
  GlContext* gl;
  Canvas canvas;
  SceneDesc scene;
  DashboardConfig cfg;
  plot::FontMeasure measure;
  DashboardLayout lay;
  std::vector<HopperView> views;
  std::vector<double> aspect;  // per plot panel: plot-box aspect that fills its cell (found once)

  Impl(GlContext& g, const SceneDesc& sc, DashboardConfig c) : gl(&g), canvas(g), scene(sc), cfg(std::move(c)) {
    cfg.spec.width = g.width();
    cfg.spec.height = g.height();
    cfg.spec.hopper_aspect = scene.height / scene.width;
    if (cfg.views.size() != cfg.spec.hoppers.size()) throw Error("dashboard: one view style per hopper panel");
    lay = layout_dashboard(cfg.spec, measure);
    for (std::size_t k = 0; k < cfg.views.size(); ++k) {
      HopperView v(scene, cfg.views[k]);
      const Rect& r = lay.hoppers[k].hopper;
      v.place({r.x, r.y}, {r.w, r.h});
      views.push_back(std::move(v));
    }
    aspect.assign(lay.plots.size(), 0.0);
  }

  void text(const TextItem& t) { plot::draw_text(canvas, measure, t); }

  void colorbar(const HopperPanelPlacement& p, const HopperPanelSpec& spec) {
    const ColorbarPlacement& cb = p.bar;
    const ColorScale& s = spec.bar.scale;
    const Colormap& map = colormap(s.colormap);
    const double x0 = cb.bar.x, x1 = cb.bar.right();
    if (spec.bar.band_edges.size() >= 2) {
      // Bands exactly as the field map colours them (HopperView's band colours).
      const auto& e = spec.bar.band_edges;
      for (std::size_t b = 0; b + 1 < e.size(); ++b) {
        const double ya = cb.to_y(std::max(e[b], s.lo)), yb = cb.to_y(std::min(e[b + 1], s.hi));
        const Rgb c = map(0.5 * (s.position(e[b]) + s.position(e[b + 1])));
        canvas.rect({x0, yb}, {x1, ya}, {c.r, c.g, c.b, 1});
      }
    } else {
      const int steps = 96;
      for (int k = 0; k < steps; ++k) {
        const double ya = cb.bar.bottom() - cb.bar.h * k / steps, yb = cb.bar.bottom() - cb.bar.h * (k + 1) / steps;
        const Rgb a = map(static_cast<double>(k) / steps), b = map(static_cast<double>(k + 1) / steps);
        const Color ca{a.r, a.g, a.b, 1}, cc{b.r, b.g, b.b, 1};
        canvas.triangle({x0, ya}, {x1, ya}, {x1, yb}, ca, ca, cc);
        canvas.triangle({x0, ya}, {x1, yb}, {x0, yb}, ca, cc, cc);
      }
    }
    const double lw = std::max(1.0, 0.07 * lay.font_px);
    canvas.rect_outline({x0, cb.bar.y}, {x1, cb.bar.bottom()}, lw, kInk);
    for (double v : cb.ticks) canvas.line({x1, cb.to_y(v)}, {x1 + 0.3 * cb.bar.w, cb.to_y(v)}, lw, kInk);
    for (double v : cb.minor) canvas.line({x1, cb.to_y(v)}, {x1 + 0.16 * cb.bar.w, cb.to_y(v)}, lw, kInk);
    for (const auto& t : cb.tick_labels) text(t);
    text(cb.label);
  }

  plot::RenderOptions plot_options(std::size_t k) const {
    plot::RenderOptions opt;
    opt.width = static_cast<int>(std::floor(lay.plots[k].w));
    opt.font_px = lay.plot_font_px;
    opt.line_px = std::max(1.5, lay.plot_font_px / 7);
    opt.marker_px = std::max(4.0, 0.55 * lay.plot_font_px);
    return opt;
  }

  // Lays out `fig` to fill plot cell k (the plot box's aspect is found on the
  // first frame and kept, so panels do not breathe). nullopt if it does not fit.
  std::optional<plot::FigureLayout> plot_layout(const plot::Figure& fig, std::size_t k) {
    const Rect& cell = lay.plots[k];
    plot::RenderOptions opt = plot_options(k);
    try {
      if (aspect[k] <= 0) {
        opt.aspect = 0.6;
        for (int it = 0; it < 3; ++it) {
          plot::FigureLayout l = plot::layout_figure(fig, opt, measure);
          const double plot_h = l.panels[0].plot.h, extra = l.height - plot_h;
          opt.aspect = std::max(0.1, (cell.h - extra - 1) / l.panels[0].plot.w);
        }
        aspect[k] = opt.aspect;
      }
      opt.aspect = aspect[k];
      plot::FigureLayout l = plot::layout_figure(fig, opt, measure);
      if (l.height > cell.h + 1 || l.width > cell.w + 1) return std::nullopt;
      for (const auto& p : l.panels)  // a legend wider than its plot would cover the neighbour
        if (p.has_legend && (p.legend.x < p.plot.x - 0.5 || p.legend.right() > p.plot.right() + 0.5 ||
                             p.legend.bottom() > p.plot.bottom() + 0.5))
          return std::nullopt;
      plot::translate_layout(l, cell.x, cell.y + std::max(0.0, (cell.h - l.height) / 2));
      return l;
    } catch (const Error&) {
      return std::nullopt;  // too small for its labels at this size: the panel stays empty
    }
  }

  void draw_plot(const plot::Figure& fig, std::size_t k) {
    if (auto l = plot_layout(fig, k)) plot::draw_figure(canvas, fig, *l, plot_options(k), measure);
  }

  std::vector<plot::Figure> figures(const DashboardFrame& f) const {
    std::vector<plot::Figure> out;
    const LiveState* s = f.live;
    const bool ready = s && s->ready;
    const std::string since = fmt::format("t = {:g} – {:.1f}", cfg.discard, s ? s->t_end : cfg.discard);
    // Before the analysis window opens the correlation panels say when it does.
    const std::string waiting = cfg.discard < cfg.t_last
                                    ? fmt::format("accumulates from t = {:g}", cfg.discard)
                                    : fmt::format("none: the run ends before t = {:g} (--discard)", cfg.discard);
    {  // Spatial correlations along y with the fixed-β fits.
      plot::Figure fig;
      fig.name = "spatial_correlation";
      plot::Axes ax = axes("spatial correlation along y", "Δy  (d)", "C(Δy)", 0, cfg.max_separation, -0.2, 1.05);
      ax.legend = plot::LegendPlace::TopRight;
      ax.legend_title = ready ? since + fmt::format(", β = {:g}", cfg.beta) : waiting;
      if (ready) {
        int i = 0;
        for (const auto* sc : {&s->vy, &s->syy}) {
          const char* sym = i == 0 ? "v_y" : "σ_{yy}";
          plot::Series d{.label = fmt::format("{}: λ = {}", sym, value_text(sc->fixed_beta.lambda, "")),
                         .csv_name = i == 0 ? "vy" : "syy", .x = sc->separation, .y = sc->C, .yerr = sc->C_err,
                         .style = plot::marker_style(i)};
          ax.series.push_back(d);
          if (sc->fixed_beta.lambda.available()) {
            plot::Series fit{.label = "", .csv_name = d.csv_name + "_fit", .x = {}, .y = {}, .yerr = {},
                             .style = plot::line_style(i), .kind = plot::SeriesKind::Fit};
            const double lam = sc->fixed_beta.lambda.value, beta = sc->fixed_beta.beta.value;
            for (int k = 0; k <= 60; ++k) {
              const double x = cfg.max_separation * k / 60;
              fit.x.push_back(x);
              fit.y.push_back(std::exp(-std::pow(x / lam, beta)));
            }
            ax.series.push_back(fit);
          }
          ++i;
        }
      }
      fig.panels.push_back(std::move(ax));
      out.push_back(std::move(fig));
    }
    {  // σ_xy autocorrelation.
      plot::Figure fig;
      fig.name = "sxy_autocorrelation";
      plot::Axes ax = axes("σ_{xy} autocorrelation", "t  (√(d/g))", "C(t)", 0, cfg.max_lag, -0.3, 1.05);
      ax.legend = plot::LegendPlace::TopRight;
      ax.legend_title = ready ? since : waiting;
      if (ready) {
        plot::Series d{.label = "τ_{0.1} = " + value_text(s->sxy.tau_01, ""), .csv_name = "sxy",
                       .x = s->sxy.lag, .y = s->sxy.C, .yerr = {}, .style = plot::line_style(2)};
        // Error bars on every few points: the curve stays readable.
        d.yerr.assign(d.y.size(), std::nan(""));
        const std::size_t every = std::max<std::size_t>(1, d.y.size() / 12);
        for (std::size_t k = 0; k < d.y.size() && k < s->sxy.C_err.size(); k += every) d.yerr[k] = s->sxy.C_err[k];
        ax.series.push_back(d);
      }
      fig.panels.push_back(std::move(ax));
      out.push_back(std::move(fig));
    }
    auto series_panel = [&](const char* name, const std::string& title, const std::string& ylabel, double ymax,
                            const std::vector<double>* y, const std::string& current, int colour) {
      plot::Figure fig;
      fig.name = name;
      plot::Axes ax = axes(title, "t  (√(d/g))", ylabel, cfg.t_first, cfg.t_last, 0, ymax);
      ax.legend = plot::LegendPlace::TopLeft;
      if (ready) ax.legend_title = since;
      if (f.series && y) {
        plot::Series d{.label = current, .csv_name = name, .x = {}, .y = {}, .yerr = {}, .style = plot::line_style(colour)};
        for (std::size_t k = 0; k < f.series->t.size() && f.series->t[k] <= f.time + 1e-9; ++k) {
          d.x.push_back(f.series->t[k]);
          d.y.push_back((*y)[k]);
        }
        ax.series.push_back(d);
      }
      if (cfg.discard > cfg.t_first && cfg.discard < cfg.t_last)
        ax.series.push_back({.label = "", .csv_name = "discard", .x = {cfg.discard, cfg.discard}, .y = {0, ymax},
                             .yerr = {}, .style = {Color{0.55f, 0.55f, 0.55f, 1}, plot::Line::Dashed, plot::Marker::None, true},
                             .kind = plot::SeriesKind::Fit});
      fig.panels.push_back(std::move(ax));
      out.push_back(std::move(fig));
    };
    const std::string smooth = fmt::format(", last {:g}", f.series ? f.series->smooth : 1.0);
    series_panel("outflow", "outflow" + smooth, "Q  (1/√(d/g))", cfg.outflow_max, f.series ? &f.series->outflow : nullptr,
                 ready ? "Q = " + value_text(s->flux, "") : "Q", 3);
    series_panel("v_flow", "flow speed" + smooth, "v_{flow}  (√(gd))", cfg.v_flow_max,
                 f.series ? &f.series->v_flow : nullptr, ready ? "v_{flow} = " + value_text(s->v_flow, "", 3) : "v_{flow}", 4);
    return out;
  }

  void draw(const DashboardFrame& f) {
    canvas.clear({1, 1, 1, 1});
    for (std::size_t k = 0; k < views.size(); ++k) {
      HopperFrame hf = f.disks;
      if (k > 0 && k - 1 < f.fields.size()) hf.field = f.fields[k - 1];
      else if (k == 0) hf.field = f.overlay;
      views[k].draw(canvas, hf);
    }
    decorations(f.time, {});
    if (!lay.plots.empty()) {
      const auto figs = figures(f);
      for (std::size_t k = 0; k < lay.plots.size() && k < figs.size(); ++k) draw_plot(figs[k], k);
    }
  }

  void draw_panels(double time, const std::function<HopperFrame(std::size_t)>& frame_of,
                   const std::function<std::string(std::size_t)>& caption_of) {
    canvas.clear({1, 1, 1, 1});
    for (std::size_t k = 0; k < views.size(); ++k) views[k].draw(canvas, frame_of(k));
    decorations(time, caption_of);
  }

  // Titles, captions, chain legend, colorbars, header and time stamp.
  void decorations(double time, const std::function<std::string(std::size_t)>& caption_of) {
    for (std::size_t k = 0; k < lay.hoppers.size(); ++k) {
      const auto& p = lay.hoppers[k];
      const auto& spec = cfg.spec.hoppers[k];
      if (!p.title.markup.empty()) text(p.title);
      if (caption_of) {
        const std::string c = caption_of(k);
        text(plot::place_text(measure, c, p.caption.px > 0 ? p.caption.px : 0.9 * lay.font_px, p.caption.box.x,
                              p.caption.box.y + p.caption.box.h / 2, plot::HAlign::Left, plot::VAlign::Middle));
      } else if (!p.caption.markup.empty()) {
        text(p.caption);
      }
      if (p.chain_sample.w > 0) {
        const double y = p.chain_sample.y + p.chain_sample.h / 2;
        canvas.line({p.chain_sample.x, y}, {p.chain_sample.right(), y}, std::max(1.5, 0.3 * lay.font_px),
                    {0.05f, 0.05f, 0.05f, 0.85f});
      }
      if (p.has_bar) colorbar(p, spec);
    }
    text(lay.title);
    const std::string stamp = fmt::format("t = {:.2f}  √(d/g)", time);
    text(plot::place_text(measure, stamp, lay.time_px, lay.time_box.right(), lay.time_box.y + lay.time_box.h / 2,
                          plot::HAlign::Right, plot::VAlign::Middle));
  }
};

Dashboard::Dashboard(GlContext& gl, const SceneDesc& scene, DashboardConfig config)
    : impl_(std::make_unique<Impl>(gl, scene, std::move(config))) {}
Dashboard::~Dashboard() = default;

void Dashboard::render(const DashboardFrame& frame, Image& into) {
  impl_->draw(frame);
  impl_->canvas.read(into);
}
void Dashboard::render_panels(double time, const std::function<HopperFrame(std::size_t)>& frame_of,
                              const std::function<std::string(std::size_t)>& caption_of, Image& into) {
  impl_->draw_panels(time, frame_of, caption_of);
  impl_->canvas.read(into);
}
const DashboardLayout& Dashboard::layout() const { return impl_->lay; }
std::vector<plot::Figure> Dashboard::plot_figures(const DashboardFrame& frame) const { return impl_->figures(frame); }
std::optional<plot::FigureLayout> Dashboard::plot_layout(const plot::Figure& fig, std::size_t k) {
  return impl_->plot_layout(fig, k);
}

}  // namespace hopperflow::render
