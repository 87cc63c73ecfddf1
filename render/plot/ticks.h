#pragma once
// Tick placement for plot axes: "nice" 1-2-5 steps on linear axes, decades
// (or 1-2-5 mantissas inside a short range) on log axes, minor ticks, and tick
// labels as rich text (see rich_text.h: "10^{-2}", "−0.5").
#include <string>
#include <vector>

namespace hopperflow::render::plot {

enum class Scale { Linear, Log };

struct Ticks {
  std::vector<double> major;        // tick values inside [lo, hi]
  std::vector<double> minor;        // minor tick values inside [lo, hi], not on a major
  std::vector<std::string> labels;  // one rich-text label per major tick
  std::string multiplier;           // "" or a factor pulled out of the labels, e.g. "×10^{-3}"
};

// A step from the 1-2-5 family close to (hi - lo) / target.
//
//   nice_step(0, 10, 5) == 2;  nice_step(0, 1, 5) == 0.2
double nice_step(double lo, double hi, int target);

// Widens [lo, hi] outward to multiples of the nice step for `target` ticks
// (for axes without explicit limits). Degenerate ranges get a unit width.
//
//   auto [a, b] = nice_limits(0.13, 9.7, 5);  // a == 0, b == 10
std::pair<double, double> nice_limits(double lo, double hi, int target);
// The log-axis analogue: widens to whole decades if the range spans ≥ 2.5 of them,
// otherwise to 1-2-5 mantissas.
std::pair<double, double> nice_log_limits(double lo, double hi);

// Ticks for a linear axis over [lo, hi] with about `target` majors.
//
//   auto t = linear_ticks(0, 1, 5);  // majors 0, 0.2, ..., 1; labels "0", "0.2", ...
Ticks linear_ticks(double lo, double hi, int target);

// Ticks for a log axis over [lo, hi] (0 < lo < hi). Wide ranges get decade
// majors labelled "10^{k}" (every m-th decade if there are more than `max_major`)
// and minors at 2..9 × 10^k; ranges under 2.5 decades get majors at 1-2-5 (or
// 1..9) mantissas labelled as plain numbers, unless those are more than `max_major`.
//
//   auto t = log_ticks(0.01, 100, 6);  // majors 0.01 ... 100 as 10^{-2} ... 10^{2}
Ticks log_ticks(double lo, double hi, int max_major);

Ticks make_ticks(Scale scale, double lo, double hi, int target);

// A number as a compact tick label with `decimals` digits after the point,
// using U+2212 for the minus sign and never printing "-0".
//
//   format_tick(-0.5, 1) == "−0.5"
std::string format_tick(double value, int decimals);

}  // namespace hopperflow::render::plot
