#include "render/movie/run_colors.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "core/error.h"

namespace hopperflow::render {

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(p * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::vector<double> sample_times(const MovieData& d, int samples) {
  const double a = d.first_time(), b = d.last_time();
  const int n = std::max(1, samples);
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(n == 1 ? a : a + (b - a) * k / (n - 1));
  return t;
}

}  // namespace

ColorScaleKind parse_color_scale(const std::string& s) {
  if (s == "auto") return ColorScaleKind::Auto;
  if (s == "linear") return ColorScaleKind::Linear;
  if (s == "log") return ColorScaleKind::Log;
  throw Error(fmt::format("--color-scale '{}' is not auto, linear or log", s));
}

std::string describe(const ColorScale& s) {
  return fmt::format("{} {} {:.4g} .. {:.4g}", s.colormap, s.log ? "log" : "linear", s.lo, s.hi);
}

RunColors run_colors(const MovieData& data, const RunColorOptions& opt) {
  RunColors out;
  const io::RunReader& run = data.run();
  const std::vector<double> times = sample_times(data, opt.samples);
  std::vector<std::int64_t> frames;
  for (double t : times) {
    const std::int64_t f = data.frame_at(t);
    if (frames.empty() || frames.back() != f) frames.push_back(f);
  }

  // Disks.
  out.disks.colormap = opt.disk_colormap;
  std::vector<double> freq;
  std::vector<double> weights;
  if (opt.disk_range) {
    out.disks.lo = opt.disk_range->first;
    out.disks.hi = opt.disk_range->second;
    out.disks.log = opt.disk_scale == ColorScaleKind::Log;
    out.disks_fixed = true;
  }
  const bool need_freq = !opt.disk_range;
  const SceneDesc& scene = run.scene();
  const double margin = scene.periodic_x ? 0.0 : scene.wall_margin;
  for (std::int64_t f : frames) {
    if (!need_freq && !data.options().chains) break;
    const auto counts = data.collisions(f);
    if (need_freq) {
      const auto pos = run.read_positions(f);
      const auto v = data.frequency(counts, f);
      for (std::size_t i = 0; i < v.size() && i < pos.size(); ++i)
        if (pos[i].x > margin && pos[i].x < scene.width - margin) freq.push_back(v[i]);
    }
    if (data.options().chains)
      for (const ChainLink& l : data.chains(counts, f)) weights.push_back(l.weight);
  }
  if (need_freq) {
    if (freq.empty()) throw Error(fmt::format("{}: no disk away from the side walls to set the colour range",
                                              run.path().string()));
    const double lo = percentile(freq, 0.02), hi = percentile(freq, 0.98);
    std::vector<double> nonzero;
    for (double v : freq)
      if (v > 0) nonzero.push_back(v);
    const double lo_pos = percentile(nonzero, 0.02);
    const bool wide = std::isfinite(lo_pos) && lo_pos > 0 && hi > 10 * lo_pos;
    out.disks.log = opt.disk_scale == ColorScaleKind::Log || (opt.disk_scale == ColorScaleKind::Auto && wide);
    if (out.disks.log) {
      out.disks.lo = std::isfinite(lo_pos) ? lo_pos : 1;
      out.disks.hi = hi > out.disks.lo ? hi : 10 * out.disks.lo;
    } else {
      out.disks.lo = lo;
      out.disks.hi = hi > lo ? hi : lo + 1;
    }
  }
  out.disks.check("disk colours");
  if (!weights.empty()) {
    const double p = percentile(weights, 0.95);
    out.chain_max_weight = p > 0 ? p : 1;
  }

  // Fields.
  for (std::size_t k = 0; k < data.fields().size(); ++k) {
    const FieldInfo& info = *data.fields()[k];
    FieldColors fc;
    fc.field = &info;
    if (auto it = opt.field_range.find(std::string(info.name)); it != opt.field_range.end()) {
      fc.fixed = true;
      fc.scale = {.colormap = "", .lo = it->second.first, .hi = it->second.second, .log = false};
      fc.diverging = info.can_be_negative && fc.scale.lo < 0 && fc.scale.hi > 0;
    } else {
      std::vector<double> all, counts;
      for (double t : times) {
        const auto v = data.field_mean(k, t, &counts);
        std::vector<double> occupied;
        for (double c : counts)
          if (c > 0) occupied.push_back(c);
        const double dense = 0.5 * percentile(occupied, 0.5);
        for (std::size_t i = 0; i < v.size(); ++i)
          if (std::isfinite(v[i]) && counts[i] >= dense) all.push_back(v[i]);
      }
      if (all.empty())
        throw Error(fmt::format("{}: field '{}': no box held a disk in the run", run.path().string(), info.name));
      const double lo = percentile(all, 0.02), hi = percentile(all, 0.98);
      fc.diverging = info.can_be_negative && lo < 0 && hi > 0 && std::min(-lo, hi) >= 0.2 * std::max(-lo, hi);
      if (fc.diverging) {
        for (double& v : all) v = std::abs(v);
        const double m = percentile(all, 0.98);
        fc.scale.lo = -(m > 0 ? m : 1);
        fc.scale.hi = m > 0 ? m : 1;
      } else {
        fc.scale.lo = lo;
        fc.scale.hi = hi > lo ? hi : lo + 1;
      }
    }
    fc.scale.colormap = fc.diverging ? opt.diverging_colormap : opt.sequential_colormap;
    fc.scale.check(fmt::format("field '{}'", info.name));
    out.fields.push_back(fc);
  }
  return out;
}

}  // namespace hopperflow::render
