#pragma once
// The measured correlation curves of one quantity with block-bootstrap
// errors: autocorrelation + τ_0.1, spatial correlation + fits + λ_0.4 + y_1/e.
#include <Eigen/Dense>
#include <vector>

#include "analysis/correlation.h"
#include "analysis/results.h"

namespace hopperflow::analysis {

// Autocorrelation of a fluctuation matrix (frames x boxes, column means
// removed) for lags 0..max_lag frames of length `tau`; C_err and τ_0.1's
// error are the standard deviation over the bootstrap `samples`.
//
//   auto a = measure_autocorrelation(Quantity::vy, X, time_blocks(X.rows(), 10), 200, 0.05,
//                                    bootstrap_samples(10, 200, 1));
Autocorrelation measure_autocorrelation(Quantity q, const Eigen::MatrixXd& fluct,
                                        const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks, int max_lag,
                                        double tau, const std::vector<std::vector<int>>& samples);

// Spatial correlation along `axis` from per-block Gram matrices of a
// columns x rows region with boxes of side `box`; both stretched-exponential
// fits (β fixed at `beta`, β free), λ_0.4 and the 1/e length, each with a
// bootstrap error (every resample is refitted).
SpatialCorrelation measure_spatial(Quantity q, Axis axis, const std::vector<Eigen::MatrixXd>& gram, int columns,
                                   int rows, double box, double beta, const std::vector<std::vector<int>>& samples,
                                   SpatialNorm norm = SpatialNorm::start_box);

// A whole-run value with the standard error of its per-block values (v_flow, flux).
Value block_value(double full, const std::vector<double>& per_block);

}  // namespace hopperflow::analysis
