#pragma once
// analysis results — plain data holding everything `hopper analyze`, the CSV
// tables, summary.json and the figures need (paper §III). No behaviour here
// beyond small lookups; the numbers are made by analyze_run / analyze_sweep
// (declared at the end of this file, defined in analysis/run_analysis.cpp and
// analysis/sweep.cpp).
//
// Conventions used throughout:
//  * times in simulation units sqrt(d/g), lengths in small-disk diameters d,
//    velocities in d/sqrt(d/g), stresses in the box-stress units of
//    core/frame.h (m g / d, collisional, compressive > 0).
//  * A `Value` whose `value` is NaN is "not available" (e.g. a correlation
//    that never crossed the threshold, or a fit that did not converge);
//    `note` then says why. Errors are one standard deviation; NaN = unknown.
//  * Correlation quantities are the five of the paper: vx, vy, sxx, sxy, syy.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/field_grid.h"
#include "core/fields.h"

namespace hopperflow::io {
class RunReader;
}

namespace hopperflow::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A measured number with its one-sigma uncertainty.
struct Value {
  double value = kNaN;
  double error = kNaN;
  std::string note;  // why value is NaN (empty when available)
  bool available() const { return std::isfinite(value); }
};

// Result of one least-squares fit (linear or Levenberg–Marquardt).
// When !converged the parameters are NaN and `message` says what happened;
// callers must never report them as numbers.
struct Fit {
  std::vector<std::string> names;  // parameter names, e.g. {"lambda", "beta"}
  std::vector<double> params;      // best-fit values (NaN if !converged)
  std::vector<double> errors;      // one-sigma uncertainties (bootstrap or covariance)
  bool converged = false;
  std::string message;     // solver status / reason for failure
  double residual = kNaN;  // sum of squared (weighted) residuals at the optimum
  int points = 0;          // data points used
  Value param(std::string_view name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return converged ? Value{params[i], errors[i], {}} : Value{kNaN, kNaN, message};
    return Value{kNaN, kNaN, "no parameter '" + std::string(name) + "'"};
  }
};

// The five correlation quantities, in table order.
enum class Quantity { vx, vy, sxx, sxy, syy };
inline constexpr std::array<Quantity, 5> kQuantities = {Quantity::vx, Quantity::vy, Quantity::sxx, Quantity::sxy,
                                                        Quantity::syy};
// The box field (core/fields.h) each quantity is measured on.
inline constexpr FieldId field_id(Quantity q) {
  constexpr FieldId f[] = {FieldId::vx, FieldId::vy, FieldId::sxx, FieldId::sxy, FieldId::syy};
  return f[static_cast<int>(q)];
}
inline constexpr std::string_view name(Quantity q) { return field_info(field_id(q)).name; }

// The analysis region as box indices: rows [iy0, iy1] and columns [ix0, ix1]
// inclusive. A box is in the region when its centre has y in [y0, y1] and the
// whole box lies at least wall_margin away from both side walls.
struct Region {
  double y0 = 35.0, y1 = 70.0, wall_margin = 2.0;
  bool from_top = false;  // y0, y1 came from AnalysisOptions::region_from_top
  int ix0 = 0, ix1 = -1, iy0 = 0, iy1 = -1;
  int columns() const { return ix1 - ix0 + 1; }
  int rows() const { return iy1 - iy0 + 1; }
  int boxes() const { return columns() * rows(); }
};

// Time-averaged box fields over the whole hopper (paper Figs. 1–2), each
// grid.size() long, row-major [iy][ix] like core/frame.h. Averaged over the
// frames after the discarded transient.
struct FieldMaps {
  FieldGrid grid;
  std::vector<double> count, vx, vy, sxx, sxy, syx, syy, phi, ncoll;
  std::int64_t frames = 0;  // frames averaged
};

// Momentum balance in the region (paper Eq. after Fig. 2, Fig. 3): centred
// finite differences of the time-averaged fields, averaged over region boxes.
// Sign convention: collisional stress is compressive-positive, so in steady
// state -(dx_sxy + dy_syy) ≈ weight_density (minus wall support not captured).
struct MomentumBalance {
  Value dx_sxy;                 // ∂σ_xy/∂x  [stress / d]
  Value dx_syx;                 // ∂σ_yx/∂x  (same, other index order; equal on average)
  Value dy_syy;                 // ∂σ_yy/∂y  [stress / d]
  Value weight_density;         // ρ g with ρ = φ · (mean disk mass per disk area) [m g / d^2]
  double mass_per_area = kNaN;  // mean disk mass / mean disk area [m / d^2]
  double phi = kNaN;            // mean area fraction in the region
};

// Normalised autocorrelation, Eqs. (auto)/(autosum): per box fluctuation
// about that box's time mean, normalised per box, averaged over region boxes.
struct Autocorrelation {
  Quantity quantity = Quantity::vx;
  std::vector<double> lag;    // lag times [time], lag[0] = 0
  std::vector<double> C;      // C(lag), C[0] = 1
  std::vector<double> C_err;  // block-bootstrap std error (same length, NaN if unknown)
  Value tau_01;               // first time C drops to 0.1 (linear interpolation) [time]
};

// Stretched-exponential fit C(s) = exp[-(s/λ)^β] of a spatial correlation.
struct StretchedExpFit {
  bool beta_fixed = true;  // true: β held at AnalysisOptions::beta, λ free
  Value lambda;            // [d]; NaN when the fit did not converge
  Value beta;              // fixed value (error 0) or fitted
  bool converged = false;
  std::string message;
  int points = 0;
  double residual = kNaN;
};

enum class Axis { y, x };
inline constexpr std::string_view name(Axis a) { return a == Axis::y ? "y" : "x"; }

// Normalisation of the equal-time spatial correlation (correlation.h).
// start_box is the paper's Eq. (space); geometric is symmetric in the pair
// and bounded by 1 (Cauchy–Schwarz), so a pair whose boxes fluctuate by
// different amounts (v_y fluctuates more low in the column) is not weighted
// by the start box's variance.
enum class SpatialNorm { start_box, start_box_downward, geometric };
inline constexpr std::string_view name(SpatialNorm n) {
  constexpr std::string_view s[] = {"paper", "paper-downward", "geometric"};
  return s[static_cast<int>(n)];
}

// Equal-time spatial correlation, Eq. (space), along one axis: box pairs
// (r, r + s·ê) with both boxes in the region, C(s) the mean over such pairs of
// Σ_t Δ(r)Δ(r+s) / Σ_t Δ(r)² (the paper's, SpatialNorm::start_box) or of
// Σ_t Δ(r)Δ(r+s) / sqrt(Σ_t Δ(r)² Σ_t Δ(r+s)²) (SpatialNorm::geometric).
struct SpatialCorrelation {
  Quantity quantity = Quantity::vy;
  Axis axis = Axis::y;
  std::vector<double> separation;  // [d], separation[0] = 0
  std::vector<double> C;           // C[0] = 1
  std::vector<double> C_err;       // block-bootstrap std error
  StretchedExpFit fixed_beta;      // β = options.beta, λ fitted
  StretchedExpFit free_beta;       // λ and β fitted
  Value lambda_04;                 // first separation where C drops to 0.4 (interpolated) [d]
  Value y_1e;                      // first separation where C drops to 1/e [d] (scaling length y_s)
};

// Chains of frequent colliders (paper §II, refs ally_epl04/ally_pre).
struct ChainStats {
  std::int64_t windows = 0;                 // windows analysed (frames with stored pairs)
  std::int64_t windows_with_positions = 0;  // of those, with stored positions (orientation)
  double top_fraction = 0.1;
  std::vector<std::int64_t>
      size_histogram;             // size_histogram[s] = number of chains of s disks (s>=1), summed over windows
  double mean_size = kNaN;        // mean over chains of size >= 2
  Value largest;                  // mean over windows of the largest chain size (error: std err)
  std::int64_t largest_ever = 0;  // largest chain seen in any window
  Value stress_fraction;          // fraction of the collisional stress trace carried by chain pairs (docs/analysis.md, Chains)
  Value collision_fraction;       // fraction of all disk–disk collisions that are between chain pairs
  Value orientation_deg;          // mean angle between chain axis and the compressive principal axis of the
                                  // window's system stress [deg]; 45 = random, 0 = aligned
  std::vector<double> orientation_histogram;  // normalised, 9 bins of 10 deg on [0, 90]
  Value overlap;                              // mean Jaccard overlap of chain membership between consecutive windows
  Value lifetime;                             // mean length of uninterrupted chain membership of a disk [time]
};

// Everything measured on one run.
struct RunAnalysis {
  std::string path;  // run file
  std::string scene_name;
  double opening = kNaN;  // scene hopper.opening A [d]
  double funnel_angle = 0;  // scene hopper.funnel_angle [deg], 0 = flat base
  std::uint64_t seed = 0;
  double tau = kNaN;                    // frame window [time]
  double t_begin = kNaN, t_end = kNaN;  // analysed time span (after discard) [time]
  double discard = kNaN;                // transient dropped [time]
  std::int64_t frames = 0;              // frames analysed
  Region region;

  FieldMaps fields;
  Value v_flow;  // flow speed = -(box mean of time-averaged v_y over region boxes) [d/time], > 0 downwards
  Value flux;    // outlet exits per unit time [1/time]
  // A clogged hopper (an arch over the opening, paper §III): no disk left for
  // at least AnalysisOptions::clog_time before the end of the run. Then the
  // time of the last exit (the start of the run if none ever left); NaN while
  // the hopper flows or has no outlet. Looked at over the whole run, not only
  // the analysed part: a pile that jammed during the transient is jammed too.
  double clogged_at = kNaN;
  bool clogged() const { return std::isfinite(clogged_at); }
  MomentumBalance momentum;
  std::vector<Autocorrelation> autocorrelation;  // one per kQuantities, in that order
  std::vector<SpatialCorrelation> spatial;       // for each axis (y, then x), one per kQuantities
  ChainStats chains;

  const Autocorrelation* autocorr(Quantity q) const {
    for (const auto& a : autocorrelation)
      if (a.quantity == q) return &a;
    return nullptr;
  }
  const SpatialCorrelation* space(Quantity q, Axis axis) const {
    for (const auto& s : spatial)
      if (s.quantity == q && s.axis == axis) return &s;
    return nullptr;
  }
};

// Runs with the same opening (differing only in seed) averaged: mean of the
// members, error = the larger of the members' standard error and the error
// their own errors give the mean (n >= 2), or the single run's own error (n = 1).
struct EnsemblePoint {
  double opening = kNaN;
  std::vector<std::size_t> members;  // indices into SweepAnalysis::runs
  std::vector<std::size_t> clogged;  // runs of this opening that clogged, left out of `members` (not with keep_clogged)
  Value v_flow, flux;
  Value inv_v_flow;                  // 1 / v_flow [time/d]
  std::array<Value, 5> tau_01;       // per kQuantities
  std::array<Value, 5> lambda_y;     // fixed-β λ along y per kQuantities
  std::array<Value, 5> lambda_04_y;  // λ_0.4 along y per kQuantities
  std::array<Value, 5> lambda_free_y;  // λ of the two-parameter fit along y per kQuantities
  std::array<Value, 5> beta_free_y;    // β of the two-parameter fit along y per kQuantities
  Value y_s;                         // scaling length of the v_y correlation along y [d]
  Value dx_sxy, dy_syy, weight_density;
};

// A power law q = c (A - A0)^p fitted in log–log (weighted by the relative
// errors; the A0 uncertainty is propagated into p's error).
struct PowerLawFit {
  std::string quantity;  // "lambda_vy", "lambda_syy", "tau_sxy"
  Fit fit;               // params {"prefactor", "exponent"}
};

// One power law of the side-by-side comparison (paper Fig. 13 and its
// alternatives): which length, which A0, which openings.
struct PowerLawVariant {
  std::string quantity;  // "lambda_vy", "lambda_syy", "tau_sxy"
  std::string method;    // fit_fixed_beta, fit_free_beta, crossing_0.4 (λ); crossing_0.1 (τ)
  std::string a0_mode;   // "fitted" (A0 of the same openings' v_flow line) or "fixed" (AnalysisOptions::fixed_a0)
  std::string window;    // "all" openings, or "paper": the slowest AnalysisOptions::window_count from window_v_min up
  Value a0;              // A0 used [d]
  std::vector<double> openings;  // openings that entered the fit [d]
  Fit fit;               // params {"prefactor", "exponent"}
};

// A quadratic τ = a + b x + c x² in x = 1/v_flow (paper Fig. 7).
struct QuadraticFit {
  Quantity quantity = Quantity::vx;
  Fit fit;  // params {"a", "b", "c"}
};

struct SweepAnalysis {
  std::vector<RunAnalysis> runs;           // sorted by opening, then seed
  std::vector<EnsemblePoint> ensembles;    // one per distinct opening, ascending
  Fit v_flow_linear;                       // v_flow = c0 + c1 A, params {"c0", "c1"}
  Value A0;                                // -c0 / c1: opening where v_flow extrapolates to 0 [d]
  std::vector<QuadraticFit> tau_vs_inv_v;  // per kQuantities
  std::vector<PowerLawFit> power_laws;     // lambda_vy, lambda_syy, tau_sxy vs A - A0
  // Every length method × A0 (fitted, fixed) × window (all, paper), the
  // three of power_laws among them (fit_fixed_beta, fitted, all).
  std::vector<PowerLawVariant> power_law_variants;
  std::vector<double> window_openings;  // the openings of the paper's window (ascending)
  Value A0_window;                      // A0 from the window's openings only [d]
  // Where the shear-stress gradient overtakes the pressure gradient (paper
  // Fig. 3): the opening at which −∂xσxy = −∂yσyy, from a weighted line
  // through (∂yσyy − ∂xσxy)(A); the note says if it lies outside the openings.
  Value crossover_A;
  std::vector<std::string> warnings;       // e.g. ensemble members differing in more than the seed
};

// Settings of the analysis. Unset optionals take the run's own scene values
// ([analysis] keys stored with the run: region_y, wall_margin, discard).
struct AnalysisOptions {
  std::optional<double> region_y0, region_y1;  // analysis region in y [d]
  std::optional<double> wall_margin;           // width excluded at each side wall [d]
  std::optional<double> discard;               // transient dropped before analysis [time]
  std::optional<double> until;                 // analysed span ends here [time] (default: the run's end)
  double max_lag = 10.0;                       // largest autocorrelation lag [time]
  bool max_lag_auto = true;              // lower max_lag to half a block when the run is short (false: fail instead)
  double beta = 0.55;                    // fixed stretched-exponential exponent
  SpatialNorm spatial_norm = SpatialNorm::start_box;  // Eq. (space) as written; see SpatialNorm
  double top_fraction = 0.1;             // fraction of disks kept as frequent colliders
  int blocks = 10;                       // contiguous time blocks (block averages, bootstrap)
  int bootstrap = 200;                   // bootstrap resamples of the blocks
  std::uint64_t bootstrap_seed = 12345;  // deterministic resampling
  std::int64_t chain_windows = 4000;     // at most this many windows (after discard) for chains
  std::int64_t chunk_frames = 512;       // frames read per chunk (memory bound)
  double clog_time = 10.0;               // no exit for this long before the end: the run clogged [time]
  bool keep_clogged = false;             // average clogged runs into their ensembles anyway
  // The region counted down from the insertion line y = H (box.height), the
  // paper's "y = 35 to 70" read as depth below the top: y in [H - d1, H - d0].
  // Overrides region_y0/1 when set.
  std::optional<double> region_from_top0, region_from_top1;
  double fixed_a0 = 2.2;      // the paper's A0, for the fixed-A0 power laws [d]
  double window_v_min = 0.60; // the paper's slowest flow rate [d/time] ...
  int window_count = 5;       // ... and its number of rates: the paper's window
};

// Analyses one run (streams its fields in chunks). Throws hopperflow::Error
// naming the file and what is missing (too short for discard/region/lags).
//
//   io::RunReader run("runs/a.h5");
//   auto r = analysis::analyze_run(run, {});
//   fmt::print("v_flow = {} ± {}\n", r.v_flow.value, r.v_flow.error);
RunAnalysis analyze_run(const io::RunReader& run, const AnalysisOptions& options);

// Groups runs by opening (ensembles), fits v_flow(A), τ(1/v_flow), power laws.
// Works with one run (fits then report "not enough openings"). Clogged runs
// are left out of their ensemble, with a warning, unless `keep_clogged`: a
// jammed pile has no flow to measure and would bias every mean.
//
//   auto sweep = analysis::analyze_sweep(std::move(runs));
//   if (sweep.A0.available()) fmt::print("A0 = {}\n", sweep.A0.value);
SweepAnalysis analyze_sweep(std::vector<RunAnalysis> runs, bool keep_clogged = false);
// The same with the sweep settings of `options` (keep_clogged, fixed_a0, the window).
SweepAnalysis analyze_sweep(std::vector<RunAnalysis> runs, const AnalysisOptions& options);

}  // namespace hopperflow::analysis
