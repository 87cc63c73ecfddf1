#include "render/plot/layout.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "core/error.h"
#include "render/plot/rich_text.h"

namespace hopperflow::render::plot {
namespace {


// Font sizes and gaps relative to the tick-label font size F.
struct Sizes {
  double F;
  double label() const { return 1.08 * F; }
  double legend() const { return 0.86 * F; }
  double pad() const { return 0.45 * F; }
  double gap() const { return 0.35 * F; }
};

bool usable(Scale s, double v) { return std::isfinite(v) && (s == Scale::Linear || v > 0); }

std::string with_multiplier(const std::string& label, const std::string& multiplier) {
  if (multiplier.empty()) return label;
  return label.empty() ? multiplier : label + "  (" + multiplier + ")";
}

// Ticks for an axis of `length` px; fewer majors until labels keep a gap.
Ticks fitted_ticks(const TextMeasure& m, const AxisSpec& spec, double lo, double hi, double length, double F,
                   bool horizontal) {
  double per_tick = horizontal ? 3.0 * F : 2.2 * F;
  int target = std::clamp(static_cast<int>(length / per_tick), 2, 8);
  Ticks best;
  for (int n = target; n >= 2; --n) {
    Ticks t = make_ticks(spec.scale, lo, hi, n);
    AxisMap map{spec.scale, lo, hi, 0, length};
    bool fits = true;
    for (std::size_t i = 1; i < t.major.size() && fits; ++i) {
      double spacing = std::abs(map.to_px(t.major[i]) - map.to_px(t.major[i - 1]));
      double need = horizontal ? (measure_text(m, t.labels[i], F).width + measure_text(m, t.labels[i - 1], F).width) / 2 +
                                     0.8 * F
                               : 1.5 * F;
      fits = spacing >= need;
    }
    best = t;
    if (fits) break;
  }
  return best;
}

double max_label_width(const TextMeasure& m, const Ticks& t, double F) {
  double w = 0;
  for (const auto& l : t.labels) w = std::max(w, measure_text(m, l, F).width);
  return w;
}

double text_height(const TextMeasure& m, const std::string& markup, double px) {
  if (markup.empty()) return 0;
  auto e = measure_text(m, markup, px);
  return e.ascent + e.descent;
}

// What a legend must not cover, in pixels: every data point with its marker
// and error bar (or error band), and points along the lines.
struct Ink {
  std::vector<Rect> data;                        // markers and error bars
  std::vector<std::pair<double, double>> lines;  // samples along lines
};

Ink panel_ink(const Axes& ax, const AxisMap& x, const AxisMap& y, double marker_r) {
  Ink ink;
  for (const auto& s : ax.series) {
    std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!x.in_range(s.x[i]) || !y.in_range(s.y[i])) continue;
      double px = x.to_px(s.x[i]), py = y.to_px(s.y[i]);
      double e = i < s.yerr.size() && s.yerr[i] > 0 ? s.yerr[i] : 0.0;
      if (e > 0) {
        double top = y.to_px(std::min(s.y[i] + e, y.hi));
        double lo = s.y[i] - e;
        double bottom = y.scale == Scale::Log && lo <= 0 ? y.p0 : y.to_px(std::max(lo, y.lo));
        double half = s.error_band ? 0.5 : marker_r * 0.45;  // the caps
        ink.data.push_back({px - half, std::min(top, bottom), 2 * half, std::abs(bottom - top)});
      }
      if (s.style.marker != Marker::None) ink.data.push_back({px - marker_r, py - marker_r, 2 * marker_r, 2 * marker_r});
      else ink.lines.emplace_back(px, py);
      if (s.style.line != Line::None && i + 1 < n && x.in_range(s.x[i + 1]) && y.in_range(s.y[i + 1])) {
        double qx = x.to_px(s.x[i + 1]), qy = y.to_px(s.y[i + 1]);
        for (int k = 1; k < 8; ++k) ink.lines.emplace_back(px + (qx - px) * k / 8, py + (qy - py) * k / 8);
      }
    }
  }
  return ink;
}

void layout_legend(const Axes& ax, const TextMeasure& m, const Sizes& sz, double marker_r, PanelLayout& p) {
  if (ax.legend == LegendPlace::Hidden) return;
  std::vector<int> entries;
  for (std::size_t i = 0; i < ax.series.size(); ++i)
    if (!ax.series[i].label.empty()) entries.push_back(static_cast<int>(i));
  if (entries.empty() && ax.legend_title.empty()) return;  // a title alone says why a panel is empty
  double lf = sz.legend();
  double row = 1.32 * lf, sample_w = 2.3 * sz.F, pad = 0.4 * sz.F;
  double label_w = 0;
  for (int i : entries) label_w = std::max(label_w, measure_text(m, ax.series[i].label, lf).width);
  double title_h = ax.legend_title.empty() ? 0 : row;
  if (!ax.legend_title.empty()) label_w = std::max(label_w, measure_text(m, ax.legend_title, lf).width - sample_w - pad);
  double w = pad + sample_w + pad + label_w + pad;
  double h = pad + title_h + row * entries.size() + pad * 0.6;

  double inset = 0.3 * sz.F;
  const Rect& b = p.plot;
  double left = b.x + inset, right = b.right() - inset - w, top = b.y + inset, bottom = b.bottom() - inset - h;
  double cx = b.x + (b.w - w) / 2, cy = b.y + (b.h - h) / 2;
  // Corners first, then the middles of the edges, then a grid over the whole
  // box; the first spot that covers no data (and the fewest lines) wins.
  std::vector<Rect> spots = {{right, top, w, h},  {left, top, w, h},  {right, bottom, w, h}, {left, bottom, w, h},
                             {cx, top, w, h},     {cx, bottom, w, h}, {right, cy, w, h},     {left, cy, w, h}};
  constexpr int kGrid = 6;
  for (int iy = 0; iy <= kGrid; ++iy)
    for (int ix = 0; ix <= kGrid; ++ix)
      spots.push_back({left + (right - left) * ix / kGrid, top + (bottom - top) * iy / kGrid, w, h});
  int choice = 0;
  switch (ax.legend) {
    case LegendPlace::TopRight: choice = 0; break;
    case LegendPlace::TopLeft: choice = 1; break;
    case LegendPlace::BottomRight: choice = 2; break;
    case LegendPlace::BottomLeft: choice = 3; break;
    default: {
      Ink ink = panel_ink(ax, p.x, p.y, marker_r);
      std::size_t best = std::numeric_limits<std::size_t>::max();
      for (int c = 0; c < static_cast<int>(spots.size()); ++c) {
        Rect r = spots[c];
        r.x -= 0.15 * sz.F, r.y -= 0.15 * sz.F, r.w += 0.3 * sz.F, r.h += 0.3 * sz.F;  // a little air
        std::size_t data = std::count_if(ink.data.begin(), ink.data.end(), [&](const Rect& q) { return r.overlaps(q); });
        std::size_t lines = std::count_if(ink.lines.begin(), ink.lines.end(),
                                          [&](auto q) { return r.contains(q.first, q.second); });
        std::size_t cost = 1000 * data + lines;  // covering a point is worse than crossing a line
        if (cost < best) best = cost, choice = c, p.legend_hits = data;
      }
    }
  }
  p.legend = spots[choice];
  p.has_legend = true;
  double y = p.legend.y + pad;
  if (!ax.legend_title.empty()) {
    p.texts.push_back(place_text(m, ax.legend_title, lf, p.legend.x + pad, y + row / 2, HAlign::Left, VAlign::Middle));
    y += title_h;
  }
  for (int i : entries) {
    LegendEntry e;
    e.series = i;
    e.sample = {p.legend.x + pad, y, sample_w, row};
    e.label = place_text(m, ax.series[i].label, lf, p.legend.x + pad + sample_w + pad, y + row / 2, HAlign::Left,
                         VAlign::Middle);
    p.legend_entries.push_back(e);
    y += row;
  }
}

// Horizontal extents of one panel before its plot box is fixed.
struct Margins {
  double left = 0, right = 0, top = 0, bottom = 0;
};

struct PanelPlan {
  double lo_x, hi_x, lo_y, hi_y;
  Ticks yticks;
  std::vector<double> edges;
  Ticks cticks;
  Margins margin;
};

}  // namespace

TextExtent measure_text(const TextMeasure& m, std::string_view markup, double px) {
  TextExtent e;
  for (const auto& run : parse_rich_text(markup)) {
    double rpx = px * run_scale(run.level), rise = run_rise(run.level) * px;
    TextExtent r = m.extent(run.text, rpx);
    e.width += r.width;
    if (r.ascent + r.descent <= 0) continue;  // blanks have no ink
    e.ascent = std::max(e.ascent, r.ascent + rise);
    e.descent = std::max(e.descent, r.descent - rise);
  }
  return e;
}

TextItem place_text(const TextMeasure& m, std::string markup, double px, double x, double y, HAlign h, VAlign v,
                    bool vertical) {
  TextExtent e = measure_text(m, markup, px);
  TextItem t;
  t.markup = std::move(markup);
  t.px = px;
  t.vertical = vertical;
  double bw = vertical ? e.ascent + e.descent : e.width;
  double bh = vertical ? e.width : e.ascent + e.descent;
  double left = h == HAlign::Left ? x : h == HAlign::Center ? x - bw / 2 : x - bw;
  double top = 0;
  switch (v) {
    case VAlign::Top: top = y; break;
    case VAlign::Middle: top = y - bh / 2; break;
    case VAlign::Baseline: top = vertical ? y - bh / 2 : y - e.ascent; break;
    case VAlign::Bottom: top = y - bh; break;
  }
  t.box = {left, top, bw, bh};
  if (vertical) {
    t.baseline_x = left + e.ascent;  // glyph tops point to -x
    t.baseline_y = top + bh;         // the pen runs upward from the bottom
  } else {
    t.baseline_x = left;
    t.baseline_y = top + e.ascent;
  }
  return t;
}

double AxisMap::to_px(double v) const {
  double t = scale == Scale::Log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                                 : (v - lo) / (hi - lo);
  return p0 + t * (p1 - p0);
}

double AxisMap::from_px(double p) const {
  double t = (p - p0) / (p1 - p0);
  return scale == Scale::Log ? std::pow(10.0, std::log10(lo) + t * (std::log10(hi) - std::log10(lo)))
                             : lo + t * (hi - lo);
}

bool AxisMap::in_range(double v) const {
  if (!usable(scale, v)) return false;
  double slack = 1e-9 * std::max(std::abs(lo), std::abs(hi));
  return v >= lo - slack && v <= hi + slack;
}

std::pair<double, double> axis_limits(const Axes& ax, bool x_axis) {
  const AxisSpec& spec = x_axis ? ax.x : ax.y;
  if (ax.map) return x_axis ? std::pair{ax.map->x0, ax.map->x1} : std::pair{ax.map->y0, ax.map->y1};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    if (usable(spec.scale, v)) lo = std::min(lo, v), hi = std::max(hi, v);
  };
  for (const auto& s : ax.series) {
    std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (x_axis) {
        take(s.x[i]);
      } else {
        double e = i < s.yerr.size() && std::isfinite(s.yerr[i]) ? s.yerr[i] : 0.0;
        take(s.y[i] - e);
        take(s.y[i] + e);
        if (spec.scale == Scale::Log) take(s.y[i]);
      }
    }
  }
  if (spec.min) lo = *spec.min;
  if (spec.max) hi = *spec.max;
  if (!(lo <= hi)) throw Error(fmt::format("plot: no plottable {} values for axis '{}'", x_axis ? "x" : "y",
                                           plain_text(spec.label)));
  if (spec.min && spec.max) return {lo, hi};
  // Free limits leave a margin of kMargin of the span on each side, so no
  // marker or error bar sits on the frame; linear ones are then rounded out to
  // a fine step (about a fortieth of the span) to end on a round number.
  constexpr double kMargin = 0.04;
  std::pair<double, double> padded;
  if (spec.scale == Scale::Log) {
    double span = std::max(std::log10(hi / lo), 0.1);
    padded = {lo / std::pow(10.0, kMargin * span), hi * std::pow(10.0, kMargin * span)};
  } else {
    double span = hi - lo > 0 ? hi - lo : std::max(1.0, std::abs(hi));
    padded = nice_limits(lo - kMargin * span, hi + kMargin * span, 40);
  }
  return {spec.min.value_or(padded.first), spec.max.value_or(padded.second)};
}

std::vector<double> map_levels(const Map& map) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : map.values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) lo = 0, hi = 1;
  int levels = std::max(2, map.levels);
  std::vector<double> edges;
  if (map.diverging) {
    double vmax = std::max(std::abs(lo), std::abs(hi));
    if (vmax <= 0) vmax = 1;
    double step = nice_step(-vmax, vmax, levels);
    auto n = static_cast<long long>(std::ceil(vmax / step - 1e-9));
    for (long long k = -n; k <= n; ++k) edges.push_back(static_cast<double>(k) * step);
    return edges;
  }
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) std::tie(lo, hi) = nice_limits(lo, hi, 2);
  double step = nice_step(lo, hi, levels);
  auto k0 = static_cast<long long>(std::floor(lo / step + 1e-9));
  auto k1 = static_cast<long long>(std::ceil(hi / step - 1e-9));
  if (k1 <= k0) k1 = k0 + 1;
  for (long long k = k0; k <= k1; ++k) edges.push_back(static_cast<double>(k) * step);
  return edges;
}

namespace {
FigureLayout layout_once(const Figure& fig, const RenderOptions& opt, const TextMeasure& m);
}

FigureLayout layout_figure(const Figure& fig, const RenderOptions& opt, const TextMeasure& m) {
  // A legend with no free spot gets room: the y axis is extended upward by
  // the legend's height (only for axes without a fixed maximum).
  Figure f = fig;
  std::vector<bool> free_top(f.panels.size());
  for (std::size_t i = 0; i < f.panels.size(); ++i) free_top[i] = !f.panels[i].y.max;
  for (int attempt = 0;; ++attempt) {
    FigureLayout lay = layout_once(f, opt, m);
    bool changed = false;
    for (std::size_t i = 0; i < f.panels.size() && attempt < 2; ++i) {
      Axes& ax = f.panels[i];
      const PanelLayout& p = lay.panels[i];
      if (!p.has_legend || p.legend_hits == 0 || ax.legend != LegendPlace::Best) continue;
      if (!free_top[i]) continue;
      double frac = std::min(0.45, (p.legend.h + 0.6 * lay.font_px) / p.plot.h);
      if (ax.y.scale == Scale::Log) {
        double llo = std::log10(p.y.lo), lhi = std::log10(p.y.hi);
        ax.y.max = std::pow(10.0, llo + (lhi - llo) / (1 - frac));
      } else {
        ax.y.max = p.y.lo + (p.y.hi - p.y.lo) / (1 - frac);
      }
      if (!ax.y.min) ax.y.min = p.y.lo;
      changed = true;
    }
    if (!changed) return lay;
  }
}

namespace {
FigureLayout layout_once(const Figure& fig, const RenderOptions& opt, const TextMeasure& m) {
  if (fig.panels.empty()) throw Error(fmt::format("plot: figure '{}' has no panels", fig.name));
  Sizes sz{opt.font_px};
  const double F = sz.F, LF = sz.label();
  FigureLayout lay;
  lay.font_px = F;
  bool maps = std::all_of(fig.panels.begin(), fig.panels.end(), [](const Axes& a) { return a.map.has_value(); });
  int n = static_cast<int>(fig.panels.size());
  double panel_w = maps ? opt.map_panel_width : static_cast<double>(opt.width) / n;
  const double xtick_gap = 0.5 * F;  // below the frame: clears the lowest y tick label

  // Pass 1: limits, y ticks and margins per panel; the plot boxes share one
  // width and height so panels line up.
  std::vector<PanelPlan> plans(n);
  double plot_w = std::numeric_limits<double>::infinity();
  double top = 0, bottom = 0;
  double aspect = opt.aspect;
  for (int i = 0; i < n; ++i) {
    const Axes& ax = fig.panels[i];
    PanelPlan& pl = plans[i];
    std::tie(pl.lo_x, pl.hi_x) = axis_limits(ax, true);
    std::tie(pl.lo_y, pl.hi_y) = axis_limits(ax, false);
    if (ax.map) aspect = (pl.hi_y - pl.lo_y) / (pl.hi_x - pl.lo_x);
  }
  for (int pass = 0; pass < 4; ++pass) {
    double est_w = std::isfinite(plot_w) ? plot_w : panel_w - 8 * F;
    double est_h = est_w * aspect;
    plot_w = std::numeric_limits<double>::infinity();
    top = bottom = 0;
    for (int i = 0; i < n; ++i) {
      const Axes& ax = fig.panels[i];
      PanelPlan& pl = plans[i];
      pl.yticks = fitted_ticks(m, ax.y, pl.lo_y, pl.hi_y, est_h, F, false);
      std::string ylabel = with_multiplier(ax.y.label, pl.yticks.multiplier);
      Margins& mg = pl.margin;
      mg.left = sz.pad() + (ylabel.empty() ? 0 : text_height(m, ylabel, LF) + sz.gap()) +
                max_label_width(m, pl.yticks, F) + sz.gap();
      if (ax.map) {
        pl.edges = map_levels(*ax.map);
        AxisSpec cspec{ax.map->colorbar_label, Scale::Linear, {}, {}};
        pl.cticks = fitted_ticks(m, cspec, pl.edges.front(), pl.edges.back(), est_h, F, false);
        std::string clabel = with_multiplier(ax.map->colorbar_label, pl.cticks.multiplier);
        mg.right = 0.7 * F + 0.9 * F + sz.gap() + max_label_width(m, pl.cticks, F) + sz.gap() +
                   text_height(m, clabel, LF) + sz.pad();
      } else {
        // The last x tick label may stick out half its width past the frame.
        Ticks xt = fitted_ticks(m, ax.x, pl.lo_x, pl.hi_x, est_w, F, true);
        double half = xt.labels.empty() ? 0 : measure_text(m, xt.labels.back(), F).width / 2;
        mg.right = std::max(0.6 * F, half + sz.pad());
      }
      double head = std::max(text_height(m, ax.title, LF), text_height(m, ax.tag, LF));
      mg.top = head > 0 ? sz.pad() + head + sz.gap() : 0.8 * F;
      std::string xlabel = ax.x.label;
      mg.bottom = xtick_gap + text_height(m, "0123456789", F) + sz.gap() + 0.3 * F +
                  (xlabel.empty() ? 0 : text_height(m, xlabel + "×10^{3}", LF)) + sz.pad();
      plot_w = std::min(plot_w, panel_w - mg.left - mg.right);
      top = std::max(top, mg.top);
      bottom = std::max(bottom, mg.bottom);
    }
    // Map panels are as wide as their labels need: widen rather than squeeze the map.
    if (maps && plot_w < 9 * F) panel_w += 9 * F - plot_w;
    else if (pass >= 1) break;
  }
  lay.width = static_cast<int>(std::lround(panel_w * n));
  if (!fig.title.empty()) {
    // Shrunk to fit if the figure is narrower than the title.
    double px = LF, room = lay.width - 2 * sz.pad();
    double w = measure_text(m, fig.title, px).width;
    if (w > room) px *= room / w;
    TextItem t = place_text(m, fig.title, px, lay.width / 2.0, sz.pad(), HAlign::Center, VAlign::Top);
    top += t.box.h + sz.gap();
    lay.texts.push_back(std::move(t));
  }
  if (plot_w < 4 * F) throw Error(fmt::format("plot: figure '{}' is too narrow for its labels ({} px panels)",
                                              fig.name, panel_w));
  double plot_h = plot_w * aspect;
  lay.height = static_cast<int>(std::ceil(top + plot_h + bottom));

  // Pass 2: place everything.
  for (int i = 0; i < n; ++i) {
    const Axes& ax = fig.panels[i];
    PanelPlan& pl = plans[i];
    PanelLayout p;
    p.tick_px = 0.36 * F;
    double ox = panel_w * i;
    p.plot = {ox + pl.margin.left, top, plot_w, plot_h};
    p.x = {ax.x.scale, pl.lo_x, pl.hi_x, p.plot.x, p.plot.right()};
    p.y = {ax.y.scale, pl.lo_y, pl.hi_y, p.plot.bottom(), p.plot.y};
    p.yticks = pl.yticks;  // the ticks the margins were measured with
    p.xticks = fitted_ticks(m, ax.x, pl.lo_x, pl.hi_x, plot_w, F, true);

    for (std::size_t k = 0; k < p.xticks.major.size(); ++k)
      p.texts.push_back(place_text(m, p.xticks.labels[k], F, p.x.to_px(p.xticks.major[k]), p.plot.bottom() + xtick_gap,
                                   HAlign::Center, VAlign::Top));
    for (std::size_t k = 0; k < p.yticks.major.size(); ++k)
      p.texts.push_back(place_text(m, p.yticks.labels[k], F, p.plot.x - sz.gap(), p.y.to_px(p.yticks.major[k]),
                                   HAlign::Right, VAlign::Middle));
    std::string xlabel = with_multiplier(ax.x.label, p.xticks.multiplier);
    std::string ylabel = with_multiplier(ax.y.label, p.yticks.multiplier);
    double xtick_h = text_height(m, "0123456789", F);
    if (!xlabel.empty())
      p.texts.push_back(place_text(m, xlabel, LF, p.plot.x + plot_w / 2,
                                   p.plot.bottom() + xtick_gap + xtick_h + sz.gap() + 0.3 * F, HAlign::Center,
                                   VAlign::Top));
    if (!ylabel.empty()) {
      double ytick_w = max_label_width(m, p.yticks, F);
      p.texts.push_back(place_text(m, ylabel, LF, p.plot.x - sz.gap() - ytick_w - sz.gap(), p.plot.y + plot_h / 2,
                                   HAlign::Right, VAlign::Middle, true));
    }
    if (!ax.tag.empty())
      p.texts.push_back(place_text(m, ax.tag, LF, ox + sz.pad(), top - sz.gap(), HAlign::Left, VAlign::Bottom));
    if (!ax.title.empty())
      p.texts.push_back(place_text(m, ax.title, LF, p.plot.x + plot_w / 2, top - sz.gap(), HAlign::Center,
                                   VAlign::Bottom));

    if (ax.map) {
      p.has_colorbar = true;
      ColorbarLayout& cb = p.colorbar;
      double bar_h = plot_h;
      cb.bar = {p.plot.right() + 0.7 * F, p.plot.y + (plot_h - bar_h) / 2, 0.9 * F, bar_h};
      cb.edges = pl.edges;
      cb.axis = {Scale::Linear, cb.edges.front(), cb.edges.back(), cb.bar.bottom(), cb.bar.y};
      AxisSpec cspec{ax.map->colorbar_label, Scale::Linear, {}, {}};
      cb.ticks = pl.cticks;
      for (std::size_t k = 0; k < cb.ticks.major.size(); ++k)
        p.texts.push_back(place_text(m, cb.ticks.labels[k], F, cb.bar.right() + sz.gap(),
                                     cb.axis.to_px(cb.ticks.major[k]), HAlign::Left, VAlign::Middle));
      std::string clabel = with_multiplier(ax.map->colorbar_label, cb.ticks.multiplier);
      double ctick_w = max_label_width(m, cb.ticks, F);
      if (!clabel.empty())
        p.texts.push_back(place_text(m, clabel, LF, cb.bar.right() + sz.gap() + ctick_w + sz.gap(),
                                     cb.bar.y + bar_h / 2, HAlign::Left, VAlign::Middle, true));
      for (const auto& o : ax.map->outlines) {
        if (o.label.empty()) continue;
        double cx = p.x.to_px((o.x0 + o.x1) / 2);
        p.texts.push_back(place_text(m, o.label, sz.legend(), cx, p.y.to_px(std::max(o.y0, o.y1)) + 0.3 * F,
                                     HAlign::Center, VAlign::Top));
      }
    }
    layout_legend(ax, m, sz, opt.marker_px / 2, p);
    lay.panels.push_back(std::move(p));
  }
  return lay;
}
}  // namespace

void translate_layout(FigureLayout& lay, double dx, double dy) {
  auto rect = [&](Rect& r) { r.x += dx, r.y += dy; };
  auto text = [&](TextItem& t) {
    rect(t.box);
    t.baseline_x += dx, t.baseline_y += dy;
  };
  for (auto& p : lay.panels) {
    rect(p.plot);
    p.x.p0 += dx, p.x.p1 += dx;
    p.y.p0 += dy, p.y.p1 += dy;
    rect(p.colorbar.bar);
    p.colorbar.axis.p0 += dy, p.colorbar.axis.p1 += dy;
    rect(p.legend);
    for (auto& e : p.legend_entries) {
      rect(e.sample);
      text(e.label);
    }
    for (auto& t : p.texts) text(t);
  }
  for (auto& t : lay.texts) text(t);
}

std::vector<std::pair<std::string, std::string>> overlapping_texts(const FigureLayout& lay) {
  std::vector<const TextItem*> all;
  for (const auto& p : lay.panels) {
    for (const auto& t : p.texts) all.push_back(&t);
    for (const auto& e : p.legend_entries) all.push_back(&e.label);
  }
  for (const auto& t : lay.texts) all.push_back(&t);
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j)
      if (all[i]->box.overlaps(all[j]->box)) out.emplace_back(all[i]->markup, all[j]->markup);
  return out;
}

}  // namespace hopperflow::render::plot
