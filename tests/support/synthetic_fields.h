#pragma once
// Synthetic box series with known correlations for the analysis tests.
#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace hopperflow::testdata {

// frames x boxes matrix of independent AR(1) series x_t = φ x_{t-1} + ε_t,
// stationary start; C(k) = φ^k exactly in expectation.
inline Eigen::MatrixXd ar1_series(Eigen::Index frames, Eigen::Index boxes, double phi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::MatrixXd x(frames, boxes);
  const double innovation = std::sqrt(1 - phi * phi);
  for (Eigen::Index b = 0; b < boxes; ++b) {
    double v = n01(rng);
    for (Eigen::Index t = 0; t < frames; ++t) {
      x(t, b) = v;
      v = phi * v + innovation * n01(rng);
    }
  }
  return x;
}

// frames x (columns*rows) matrix, each frame and column an independent
// Gaussian vector along the rows with covariance exp[-(s/λ)^β] at row
// separation s (in units of `box`); box b = row * columns + column.
inline Eigen::MatrixXd stretched_field(Eigen::Index frames, int columns, int rows, double box, double lambda,
                                       double beta, std::uint64_t seed) {
  Eigen::MatrixXd K(rows, rows);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < rows; ++j) K(i, j) = std::exp(-std::pow(std::abs(i - j) * box / lambda, beta));
  const Eigen::MatrixXd L = K.llt().matrixL();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::MatrixXd x(frames, columns * rows);
  Eigen::VectorXd e(rows);
  for (Eigen::Index t = 0; t < frames; ++t)
    for (int c = 0; c < columns; ++c) {
      for (auto& v : e) v = n01(rng);
      const Eigen::VectorXd y = L * e;
      for (int r = 0; r < rows; ++r) x(t, r * columns + c) = y(r);
    }
  return x;
}

}  // namespace hopperflow::testdata
