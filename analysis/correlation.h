#pragma once
// Correlation functions of box series (paper Eqs. auto, autosum, space) on
// plain Eigen matrices, so they can be tested on synthetic data. A series
// matrix has one row per frame and one column per region box; region box b
// is (column b % columns, row b / columns), row 0 lowest.
//
// Everything is accumulated per contiguous time block so that a block
// bootstrap (resample blocks with replacement, recompute) costs only sums.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "analysis/results.h"

namespace hopperflow::analysis {

// Frame ranges [begin, end) of `blocks` contiguous blocks of (nearly) equal length.
std::vector<std::pair<Eigen::Index, Eigen::Index>> time_blocks(Eigen::Index frames, int blocks);

// Subtracts each column's mean (fluctuation about the box's time mean).
Eigen::MatrixXd fluctuations(const Eigen::MatrixXd& series);

// Lagged products of one block: S(k, box) = Σ_{t, t+k in block} Δ(t)Δ(t+k)
// and n(k) = block length - k, for k = 0..max_lag.
struct LaggedSums {
  Eigen::MatrixXd S;
  Eigen::VectorXd n;
};
enum class LagMethod { fft, direct };

// Lagged sums of every block of the fluctuation matrix (FFT: zero-padded
// real transforms via Eigen's kissfft; direct: plain double loop).
//
//   auto sums = lagged_sums(fluctuations(x), time_blocks(x.rows(), 10), 200, LagMethod::fft);
std::vector<LaggedSums> lagged_sums(const Eigen::MatrixXd& fluct,
                                    const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks, int max_lag,
                                    LagMethod method = LagMethod::fft);

// Eqs. (auto)/(autosum) over the blocks in `pick` (indices, repeats allowed):
// C(k) = mean over boxes of [ΣS(k)/Σn(k)] / [ΣS(0)/Σn(0)]. Boxes with no
// variance are skipped; all NaN if none is left.
std::vector<double> autocorrelation(const std::vector<LaggedSums>& sums, std::span<const int> pick);

// Per-block Gram matrices G_b = X_bᵀ X_b of the fluctuations (box × box).
std::vector<Eigen::MatrixXd> block_gram(const Eigen::MatrixXd& fluct,
                                        const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks);

// Eq. (space) along `axis` in box steps s = 0..(rows-1 | columns-1), over
// region box pairs (r, r+s) with G summed over the picked blocks:
//  * SpatialNorm::start_box (the paper's Eq. space, the default): mean over
//    pairs of G(r, r+s) / G(r, r) — each pair divided by Σ_t Δ² of its
//    starting box r, the box at the lower coordinate (below, or left of,
//    its partner);
//  * SpatialNorm::start_box_downward: the same with the upper box as the
//    start (separations counted down from the top); along x as start_box;
//  * SpatialNorm::geometric: mean of G(r, r+s) / sqrt(G(r,r) G(r+s,r+s)).
// Pairs whose normalising box has no variance are skipped.
std::vector<double> spatial_correlation(const std::vector<Eigen::MatrixXd>& gram, std::span<const int> pick,
                                        int columns, int rows, Axis axis, SpatialNorm norm = SpatialNorm::start_box);

// First x where y drops to `level` or below, linearly interpolated between
// the samples around the crossing; nullopt if y never reaches it.
//
//   first_crossing(lag, C, 0.1)  // τ_0.1
std::optional<double> first_crossing(std::span<const double> x, std::span<const double> y, double level);

// Deterministic block-bootstrap resamples: `resamples` lists of `blocks`
// block indices drawn with replacement.
std::vector<std::vector<int>> bootstrap_samples(int blocks, int resamples, std::uint64_t seed);
// All blocks once: 0..blocks-1.
std::vector<int> all_blocks(int blocks);

// Standard deviation of the finite replicates; NaN if fewer than half are finite.
double replicate_std(std::span<const double> replicates);

}  // namespace hopperflow::analysis
