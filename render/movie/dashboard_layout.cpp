#include "render/movie/dashboard_layout.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "core/error.h"
#include "render/plot/ticks.h"

namespace hopperflow::render {

namespace {


double text_w(const plot::TextMeasure& m, const std::string& s, double px) { return plot::measure_text(m, s, px).width; }
double text_h(const plot::TextMeasure& m, const std::string& s, double px) {
  const auto e = plot::measure_text(m, s, px);
  return e.ascent + e.descent;
}

// The largest size <= px at which `s` fits in `width`.
double fitted_px(const plot::TextMeasure& m, const std::string& s, double px, double width) {
  // Hinted glyph widths do not scale exactly with the size: shrink until it fits.
  for (int it = 0; it < 12; ++it) {
    const double w = text_w(m, s, px);
    if (w <= width || w <= 0 || px <= 1) break;
    px = std::max(1.0, px * std::min(0.97, width / w));
  }
  return px;
}

std::string log_label(double v) {
  const int k = static_cast<int>(std::lround(std::log10(v)));
  if (std::abs(v - std::pow(10.0, k)) < 1e-9 * v && (k < -2 || k > 4)) return fmt::format("10^{{{}}}", k);
  return plot::format_tick(v, std::max(0, -static_cast<int>(std::floor(std::log10(v)))));
}

// Width the colorbar block needs right of the hopper: gap, bar, tick labels, rotated label.
struct BarSize {
  double gap, bar, tick_gap, labels, label_gap, label;
  double total() const { return gap + bar + tick_gap + labels + label_gap + label; }
};

BarSize bar_size(const plot::TextMeasure& m, const HopperPanelSpec& p, double F, double length) {
  if (!p.show_bar) return {0.3 * F, 0, 0, 0, 0, 0};
  const ColorbarSpec& b = p.bar;
  std::vector<double> major, minor;
  std::vector<std::string> labels;
  colorbar_ticks(b.scale, length, F, major, minor, labels);
  double lw = 0;
  for (const auto& l : labels) lw = std::max(lw, text_w(m, l, F));
  return {0.7 * F, 0.9 * F, 0.45 * F, lw, 0.5 * F, text_h(m, b.label.empty() ? "x" : b.label, 1.0 * F) + 0.3 * F};
}

}  // namespace

void colorbar_ticks(const ColorScale& s, double length_px, double font_px, std::vector<double>& major,
                    std::vector<double>& minor, std::vector<std::string>& labels) {
  major.clear(), minor.clear(), labels.clear();
  if (!s.log) {
    int target = std::clamp(static_cast<int>(length_px / (2.2 * font_px)), 2, 8);
    plot::Ticks t = plot::linear_ticks(s.lo, s.hi, target);
    while (t.major.size() < 2 && target < 12) t = plot::linear_ticks(s.lo, s.hi, ++target);  // a bar needs two labels
    // Without a pulled-out multiplier: each label says its value.
    const double step = t.major.size() > 1 ? t.major[1] - t.major[0] : s.hi - s.lo;
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    for (double v : t.major) {
      major.push_back(v);
      labels.push_back(plot::format_tick(v, decimals));
    }
    return;
  }
  const int k0 = static_cast<int>(std::floor(std::log10(s.lo))), k1 = static_cast<int>(std::ceil(std::log10(s.hi)));
  auto inside = [&](double v) { return v >= s.lo * (1 - 1e-9) && v <= s.hi * (1 + 1e-9); };
  for (int k = k0; k <= k1; ++k)
    if (inside(std::pow(10.0, k))) major.push_back(std::pow(10.0, k));
  const bool few = major.size() < 2;
  for (int k = k0; k <= k1; ++k)
    for (int mant = 2; mant <= 9; ++mant) {
      const double v = mant * std::pow(10.0, k);
      if (!inside(v)) continue;
      if (few && (mant == 2 || mant == 5)) major.push_back(v);
      else minor.push_back(v);
    }
  std::sort(major.begin(), major.end());
  for (double v : major) labels.push_back(log_label(v));
}

double ColorbarPlacement::to_y(double v) const {
  double t = 0;
  if (log) t = (std::log10(std::max(v, lo)) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
  else t = (v - lo) / (hi - lo);
  return bar.bottom() - std::clamp(t, 0.0, 1.0) * bar.h;
}

std::vector<std::pair<std::string, Rect>> DashboardLayout::boxes() const {
  std::vector<std::pair<std::string, Rect>> out;
  out.emplace_back("title " + title.markup, title.box);
  out.emplace_back("time stamp", time_box);
  for (std::size_t k = 0; k < hoppers.size(); ++k) {
    const auto& h = hoppers[k];
    const std::string p = fmt::format("panel {} ", k);
    out.emplace_back(p + "hopper", h.hopper);
    if (!h.title.markup.empty()) out.emplace_back(p + "title", h.title.box);
    if (!h.caption.markup.empty()) out.emplace_back(p + "caption", h.caption.box);
    if (h.chain_sample.w > 0) out.emplace_back(p + "chain sample", h.chain_sample);
    if (!h.has_bar) continue;
    out.emplace_back(p + "colorbar", h.bar.bar);
    for (const auto& t : h.bar.tick_labels) out.emplace_back(p + "tick " + t.markup, t.box);
    out.emplace_back(p + "colorbar label", h.bar.label.box);
  }
  for (std::size_t k = 0; k < plots.size(); ++k) out.emplace_back(fmt::format("plot {}", k), plots[k]);
  return out;
}

DashboardLayout layout_dashboard(const DashboardSpec& spec, const plot::TextMeasure& m) {
  const double W = spec.width, H = spec.height;
  if (spec.width < 64 || spec.height < 64) throw Error(fmt::format("--size {}x{} is too small", spec.width, spec.height));
  if (spec.hoppers.empty()) throw Error("a movie frame needs at least one hopper panel");
  DashboardLayout lay;
  lay.width = spec.width, lay.height = spec.height;
  lay.landscape = W >= H;
  const double F = std::clamp(0.021 * std::min(W, H), 9.0, 64.0);
  lay.font_px = F;
  lay.plot_font_px = 0.8 * F;
  const double pad = 0.7 * F;

  // Header: title left, time stamp right, on one baseline.
  lay.time_px = 1.35 * F;
  const double time_w = text_w(m, spec.time_sample, lay.time_px);
  const double head_h = 1.25 * text_h(m, "t = 0123456789 (√)", lay.time_px);
  const double title_px = fitted_px(m, spec.title, 1.05 * F, W - 3 * pad - time_w);
  lay.time_box = {W - pad - time_w, pad, time_w, head_h};
  lay.title = plot::place_text(m, spec.title, title_px, pad, pad + head_h / 2, plot::HAlign::Left, plot::VAlign::Middle);
  const double body_top = pad + head_h + 0.5 * pad, body_bottom = H - pad;
  const double body_h = body_bottom - body_top;

  const int n = static_cast<int>(spec.hoppers.size());
  const double title_row = 1.5 * F, caption_row = 1.5 * F;
  const double aspect = spec.hopper_aspect;
  // Colorbar blocks measured for a bar of about the hopper's height.
  auto blocks_width = [&](double hopper_h) {
    double w = 0;
    for (const auto& h : spec.hoppers) w += bar_size(m, h, F, hopper_h).total();
    return w;
  };
  const bool plots_wanted = spec.plots > 0;
  double hopper_h = body_h - title_row - caption_row;
  double share = 1.0;  // of the body width (landscape) or height (portrait) the hoppers may take
  if (plots_wanted) share = lay.landscape ? 0.56 : 0.62;
  if (!lay.landscape && plots_wanted) hopper_h = share * body_h - title_row - caption_row;
  const double avail_w = (lay.landscape ? share : 1.0) * (W - 2 * pad) - (n - 1) * pad;
  for (int it = 0; it < 3; ++it) {
    const double w_each = (avail_w - blocks_width(hopper_h)) / n;
    hopper_h = std::min(hopper_h, w_each * aspect);
  }
  hopper_h = std::max(hopper_h, 8.0);
  const double hopper_w = hopper_h / aspect;
  // Panels side by side; without plots (or in portrait) centred in the width.
  std::vector<BarSize> bars;
  double row_w = 0;
  for (const auto& h : spec.hoppers) {
    bars.push_back(bar_size(m, h, F, hopper_h));
    row_w += hopper_w + bars.back().total();
  }
  row_w += (n - 1) * pad;
  const bool centred = !plots_wanted || !lay.landscape;
  double x = centred ? std::max(pad, (W - row_w) / 2) : pad;
  const double panel_h = title_row + hopper_h + caption_row;
  const double y0 = centred && !plots_wanted ? body_top + std::max(0.0, (body_h - panel_h) / 2) : body_top;
  for (int k = 0; k < n; ++k) {
    const HopperPanelSpec& hs = spec.hoppers[k];
    HopperPanelPlacement p;
    const BarSize& b = bars[k];
    const double pw = hopper_w + b.total();
    p.panel = {x, y0, pw, panel_h};
    p.hopper = {x, y0 + title_row, hopper_w, hopper_h};
    if (!hs.title.empty()) {
      const double px = fitted_px(m, hs.title, 1.0 * F, pw);
      p.title = plot::place_text(m, hs.title, px, x + hopper_w / 2,
                                 y0 + title_row / 2, plot::HAlign::Center, plot::VAlign::Middle);
      // Keep the title inside the panel.
      const double shift = std::max(0.0, x - p.title.box.x) - std::max(0.0, p.title.box.right() - (x + pw));
      p.title.box.x += shift, p.title.baseline_x += shift;
    }
    const double cy = y0 + title_row + hopper_h + caption_row / 2;
    double cx = x;
    if (hs.chain_legend) {
      p.chain_sample = {x, cy - 0.25 * F, 1.6 * F, 0.5 * F};
      cx += 2.0 * F;
    }
    if (!hs.caption.empty()) {
      const double px = fitted_px(m, hs.caption, 0.9 * F, x + pw - cx);
      p.caption = plot::place_text(m, hs.caption, px, cx, cy, plot::HAlign::Left, plot::VAlign::Middle);
    }
    // Colorbar over the hopper's height, values increasing upwards.
    p.has_bar = hs.show_bar;
    ColorbarPlacement& cb = p.bar;
    cb.bar = {x + hopper_w + b.gap, p.hopper.y, b.bar, hopper_h};
    cb.log = hs.bar.scale.log;
    cb.lo = hs.bar.scale.lo, cb.hi = hs.bar.scale.hi;
    std::vector<std::string> labels;
    colorbar_ticks(hs.bar.scale, hopper_h, F, cb.ticks, cb.minor, labels);
    for (std::size_t i = 0; i < cb.ticks.size(); ++i)
      cb.tick_labels.push_back(plot::place_text(m, labels[i], F, cb.bar.right() + b.tick_gap, cb.to_y(cb.ticks[i]),
                                                plot::HAlign::Left, plot::VAlign::Middle));
    // Tick labels at the ends stay inside the bar's height band.
    for (auto& t : cb.tick_labels) {
      const double dy = std::max(0.0, cb.bar.y - 0.5 * F - t.box.y) - std::max(0.0, t.box.bottom() - cb.bar.bottom() - 0.5 * F);
      t.box.y += dy, t.baseline_y += dy;
    }
    const double label_px = fitted_px(m, hs.bar.label, 1.0 * F, hopper_h);
    cb.label = plot::place_text(m, hs.bar.label, label_px, cb.bar.right() + b.tick_gap + b.labels + b.label_gap,
                                cb.bar.y + hopper_h / 2, plot::HAlign::Left, plot::VAlign::Middle, true);
    lay.hoppers.push_back(std::move(p));
    x += pw + pad;
  }

  // Plot panels in the remaining rectangle.
  if (plots_wanted) {
    Rect region;
    if (lay.landscape) {
      const double left = x + 0.5 * pad;
      region = {left, body_top, W - pad - left, body_h};
    } else {
      const double top = y0 + panel_h + pad;
      region = {pad, top, W - 2 * pad, body_bottom - top};
    }
    const double PF = lay.plot_font_px, gap = 0.6 * F;
    for (int want = spec.plots; want > 0 && lay.plots.empty(); --want) {
      double best = 1e300;
      int best_c = 0, best_r = 0;
      for (int c = 1; c <= want; ++c) {
        const int r = (want + c - 1) / c;
        if (c * r - want >= c) continue;
        const double cw = (region.w - (c - 1) * gap) / c, ch = (region.h - (r - 1) * gap) / r;
        if (cw < 24 * PF || ch < 16 * PF) continue;
        const double badness = std::abs(std::log((ch / cw) / 0.62));
        if (badness < best) best = badness, best_c = c, best_r = r;
      }
      if (!best_c) continue;
      const double cw = (region.w - (best_c - 1) * gap) / best_c, ch = (region.h - (best_r - 1) * gap) / best_r;
      for (int k = 0; k < want; ++k)
        lay.plots.push_back({region.x + (k % best_c) * (cw + gap), region.y + (k / best_c) * (ch + gap), cw, ch});
    }
  }
  if (plots_wanted && lay.plots.empty()) {  // no room for readable plots: the hoppers take the frame
    DashboardSpec alone = spec;
    alone.plots = 0;
    return layout_dashboard(alone, m);
  }
  return lay;
}

}  // namespace hopperflow::render
