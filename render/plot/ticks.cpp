#include "render/plot/ticks.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace hopperflow::render::plot {
namespace {

constexpr double kEps = 1e-9;
constexpr double kDecadeMode = 2.5;  // decades from which log axes label only powers of ten

// Mantissa m ∈ {1, 2, 5} and exponent e with step = m·10^e.
struct Step {
  int mantissa;
  int exponent;
  double value() const { return mantissa * std::pow(10.0, exponent); }
};

Step nice_step_parts(double lo, double hi, int target) {
  double raw = (hi - lo) / std::max(target, 1);
  if (!(raw > 0) || !std::isfinite(raw)) return {1, 0};
  int e = static_cast<int>(std::floor(std::log10(raw)));
  double f = raw / std::pow(10.0, e);
  // Thresholds are the geometric means of neighbouring candidates.
  if (f < std::sqrt(2.0)) return {1, e};
  if (f < std::sqrt(10.0)) return {2, e};
  if (f < std::sqrt(50.0)) return {5, e};
  return {1, e + 1};
}

// ASCII hyphens become the typographic minus sign U+2212.
std::string minus_sign(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '-' ? std::string("\u2212") : std::string(1, c);
  return out;
}

// Values m·10^k inside [lo, hi] for the given mantissas, ascending.
std::vector<double> mantissa_values(double lo, double hi, const std::vector<int>& mantissas) {
  std::vector<double> out;
  int k0 = static_cast<int>(std::floor(std::log10(lo))) - 1;
  int k1 = static_cast<int>(std::ceil(std::log10(hi))) + 1;
  for (int k = k0; k <= k1; ++k)
    for (int m : mantissas) {
      double v = m * std::pow(10.0, k);
      if (v >= lo * (1 - kEps) && v <= hi * (1 + kEps)) out.push_back(v);
    }
  return out;
}

bool contains_close(const std::vector<double>& values, double v) {
  return std::any_of(values.begin(), values.end(),
                     [&](double u) { return std::abs(u - v) <= 1e-9 * std::max(std::abs(u), std::abs(v)); });
}

int decimals_for(double value) {
  // Digits needed to print value = m·10^k exactly: max(0, -k).
  int k = static_cast<int>(std::floor(std::log10(value) + kEps));
  return std::max(0, -k);
}

}  // namespace

double nice_step(double lo, double hi, int target) { return nice_step_parts(lo, hi, target).value(); }

std::pair<double, double> nice_limits(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    double pad = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  double step = nice_step(lo, hi, target);
  return {std::floor(lo / step + kEps) * step, std::ceil(hi / step - kEps) * step};
}

std::pair<double, double> nice_log_limits(double lo, double hi) {
  if (!(lo > 0) || !(hi > 0) || !std::isfinite(lo) || !std::isfinite(hi)) return {1.0, 10.0};
  if (lo > hi) std::swap(lo, hi);
  if (hi / lo < 1 + 1e-9) {
    lo /= 1.5;
    hi *= 1.5;
  }
  if (std::log10(hi / lo) >= kDecadeMode)
    return {std::pow(10.0, std::floor(std::log10(lo) + kEps)), std::pow(10.0, std::ceil(std::log10(hi) - kEps))};
  // Round outward to 1-2-5 mantissas.
  auto below = mantissa_values(lo / 10.1, lo, {1, 2, 5});
  auto above = mantissa_values(hi, hi * 10.1, {1, 2, 5});
  return {below.empty() ? lo : below.back(), above.empty() ? hi : above.front()};
}

std::string format_tick(double value, int decimals) {
  std::string s = fmt::format("{:.{}f}", value, std::max(0, decimals));
  bool all_zero = std::all_of(s.begin(), s.end(), [](char c) { return c == '-' || c == '0' || c == '.'; });
  if (all_zero && !s.empty() && s[0] == '-') s.erase(0, 1);
  return minus_sign(s);
}

Ticks linear_ticks(double lo, double hi, int target) {
  Ticks t;
  if (lo > hi) std::swap(lo, hi);
  Step step = nice_step_parts(lo, hi, target);
  double dv = step.value();
  auto k_first = static_cast<long long>(std::ceil(lo / dv - kEps));
  auto k_last = static_cast<long long>(std::floor(hi / dv + kEps));
  for (long long k = k_first; k <= k_last; ++k) t.major.push_back(static_cast<double>(k) * dv);

  // Minor ticks split a 1 or 5 step in five, a 2 step in four.
  int parts = step.mantissa == 2 ? 4 : 5;
  double dm = dv / parts;
  auto m_first = static_cast<long long>(std::ceil(lo / dm - kEps));
  auto m_last = static_cast<long long>(std::floor(hi / dm + kEps));
  for (long long k = m_first; k <= m_last; ++k)
    if (k % parts != 0) t.minor.push_back(static_cast<double>(k) * dm);

  double biggest = 0;
  for (double v : t.major) biggest = std::max(biggest, std::abs(v));
  int exponent = 0;
  if (biggest >= 1e5 || (biggest > 0 && biggest < 1e-2)) {
    exponent = static_cast<int>(std::floor(std::log10(biggest) + kEps));
    t.multiplier = minus_sign(fmt::format("×10^{{{}}}", exponent));
  }
  double scale = std::pow(10.0, -exponent);
  int decimals = std::max(0, -(step.exponent - exponent));
  for (double v : t.major) t.labels.push_back(format_tick(v * scale, decimals));
  return t;
}

Ticks log_ticks(double lo, double hi, int max_major) {
  Ticks t;
  if (lo > hi) std::swap(lo, hi);
  if (!(lo > 0)) return linear_ticks(lo, hi, max_major);
  int k0 = static_cast<int>(std::ceil(std::log10(lo) - kEps));
  int k1 = static_cast<int>(std::floor(std::log10(hi) + kEps));
  int decades_inside = k1 - k0 + 1;

  // Decade majors for wide ranges (or when 1-2-5 labels would be too many);
  // 1-2-5 mantissas as plain numbers inside about two decades.
  std::vector<double> major = mantissa_values(lo, hi, {1, 2, 5});
  if (decades_inside >= 2 && (std::log10(hi / lo) >= kDecadeMode || static_cast<int>(major.size()) > max_major)) {
    int every = std::max(1, (decades_inside + max_major - 1) / std::max(1, max_major));
    for (int k = k0; k <= k1; ++k) {
      double v = std::pow(10.0, k);
      if (((k % every) + every) % every == 0) {
        t.major.push_back(v);
        t.labels.push_back(minus_sign(fmt::format("10^{{{}}}", k)));
      } else {
        t.minor.push_back(v);
      }
    }
    if (every == 1)
      for (double v : mantissa_values(lo, hi, {2, 3, 4, 5, 6, 7, 8, 9})) t.minor.push_back(v);
    std::sort(t.minor.begin(), t.minor.end());
    return t;
  }

  // Short range: 1-2-5 mantissas, or all of 1..9, as plain numbers.
  const std::vector<int> all = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  if (major.size() < 3) major = mantissa_values(lo, hi, all);
  if (major.size() < 2) return linear_ticks(lo, hi, max_major);
  t.major = major;
  for (double v : t.major) t.labels.push_back(format_tick(v, decimals_for(v)));
  for (double v : mantissa_values(lo, hi, all))
    if (!contains_close(t.major, v)) t.minor.push_back(v);
  return t;
}

Ticks make_ticks(Scale scale, double lo, double hi, int target) {
  return scale == Scale::Log ? log_ticks(lo, hi, std::max(target, 2)) : linear_ticks(lo, hi, target);
}

}  // namespace hopperflow::render::plot
