#include "analysis/correlation.h"

#include <cmath>
#include <complex>
#include <random>
#include <unsupported/Eigen/FFT>

namespace hopperflow::analysis {

std::vector<std::pair<Eigen::Index, Eigen::Index>> time_blocks(Eigen::Index frames, int blocks) {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> out;
  for (int b = 0; b < blocks; ++b) out.emplace_back(frames * b / blocks, frames * (b + 1) / blocks);
  return out;
}

Eigen::MatrixXd fluctuations(const Eigen::MatrixXd& series) { return series.rowwise() - series.colwise().mean(); }

namespace {

Eigen::Index fft_size(Eigen::Index n) {
  Eigen::Index m = 1;
  while (m < n) m *= 2;
  return m;
}

}  // namespace

std::vector<LaggedSums> lagged_sums(const Eigen::MatrixXd& fluct,
                                    const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks, int max_lag,
                                    LagMethod method) {
  std::vector<LaggedSums> out;
  const Eigen::Index boxes = fluct.cols();
  Eigen::FFT<double> fft;
  std::vector<double> padded, back;
  std::vector<std::complex<double>> spectrum;
  for (auto [begin, end] : blocks) {
    const Eigen::Index len = end - begin;
    LaggedSums s;
    s.S = Eigen::MatrixXd::Zero(max_lag + 1, boxes);
    s.n.resize(max_lag + 1);
    for (int k = 0; k <= max_lag; ++k) s.n(k) = static_cast<double>(std::max<Eigen::Index>(len - k, 0));
    if (method == LagMethod::fft) {
      const Eigen::Index nfft = fft_size(len + max_lag + 1);
      for (Eigen::Index b = 0; b < boxes; ++b) {
        padded.assign(nfft, 0.0);
        for (Eigen::Index t = 0; t < len; ++t) padded[t] = fluct(begin + t, b);
        fft.fwd(spectrum, padded);
        for (auto& c : spectrum) c = std::norm(c);
        fft.inv(back, spectrum);
        for (int k = 0; k <= max_lag && k < len; ++k) s.S(k, b) = back[k];
      }
    } else {
      for (Eigen::Index b = 0; b < boxes; ++b) {
        const double* x = fluct.col(b).data() + begin;
        for (int k = 0; k <= max_lag && k < len; ++k) {
          double acc = 0.0;
          for (Eigen::Index t = 0; t + k < len; ++t) acc += x[t] * x[t + k];
          s.S(k, b) = acc;
        }
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<double> autocorrelation(const std::vector<LaggedSums>& sums, std::span<const int> pick) {
  if (sums.empty()) return {};
  const Eigen::Index lags = sums[0].S.rows(), boxes = sums[0].S.cols();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(lags, boxes);
  Eigen::VectorXd n = Eigen::VectorXd::Zero(lags);
  for (int b : pick) {
    S += sums[b].S;
    n += sums[b].n;
  }
  std::vector<double> C(lags, 0.0);
  int used = 0;
  for (Eigen::Index box = 0; box < boxes; ++box) {
    const double var = S(0, box) / n(0);
    if (!(var > 0)) continue;
    ++used;
    for (Eigen::Index k = 0; k < lags; ++k) C[k] += n(k) > 0 ? S(k, box) / n(k) / var : kNaN;
  }
  for (auto& c : C) c = used ? c / used : kNaN;
  return C;
}

std::vector<Eigen::MatrixXd> block_gram(const Eigen::MatrixXd& fluct,
                                        const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks) {
  std::vector<Eigen::MatrixXd> out;
  for (auto [begin, end] : blocks) {
    const auto X = fluct.middleRows(begin, end - begin);
    Eigen::MatrixXd G(fluct.cols(), fluct.cols());
    G.setZero();
    G.selfadjointView<Eigen::Lower>().rankUpdate(X.transpose());
    out.push_back(G.selfadjointView<Eigen::Lower>());
  }
  return out;
}

std::vector<double> spatial_correlation(const std::vector<Eigen::MatrixXd>& gram, std::span<const int> pick,
                                        int columns, int rows, Axis axis, SpatialNorm norm) {
  if (gram.empty()) return {};
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(gram[0].rows(), gram[0].cols());
  for (int b : pick) G += gram[b];
  const int steps = axis == Axis::y ? rows : columns;
  const bool downward = norm == SpatialNorm::start_box_downward && axis == Axis::y;
  std::vector<double> C(steps, kNaN);
  for (int s = 0; s < steps; ++s) {
    double acc = 0.0;
    int pairs = 0;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c) {
        const int r2 = axis == Axis::y ? r + s : r, c2 = axis == Axis::x ? c + s : c;
        if (r2 >= rows || c2 >= columns) continue;
        const int a = r * columns + c, b = r2 * columns + c2;
        const double denom = norm == SpatialNorm::geometric ? std::sqrt(G(a, a) * G(b, b)) : downward ? G(b, b) : G(a, a);
        if (!(denom > 0)) continue;
        acc += G(a, b) / denom;
        ++pairs;
      }
    if (pairs) C[s] = acc / pairs;
  }
  return C;
}

std::optional<double> first_crossing(std::span<const double> x, std::span<const double> y, double level) {
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(y[i] <= level)) continue;
    if (i == 0) return x[0];
    const double f = (y[i - 1] - level) / (y[i - 1] - y[i]);
    return x[i - 1] + f * (x[i] - x[i - 1]);
  }
  return std::nullopt;
}

std::vector<std::vector<int>> bootstrap_samples(int blocks, int resamples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<int>> out(resamples, std::vector<int>(blocks));
  for (auto& sample : out)
    for (auto& b : sample) b = static_cast<int>(rng() % static_cast<std::uint64_t>(blocks));
  return out;
}

std::vector<int> all_blocks(int blocks) {
  std::vector<int> out(blocks);
  for (int b = 0; b < blocks; ++b) out[b] = b;
  return out;
}

double replicate_std(std::span<const double> replicates) {
  double sum = 0;
  std::size_t n = 0;
  for (double r : replicates)
    if (std::isfinite(r)) {
      sum += r;
      ++n;
    }
  if (n < 2 || 2 * n < replicates.size()) return kNaN;
  const double mean = sum / n;
  double s2 = 0;
  for (double r : replicates)
    if (std::isfinite(r)) s2 += (r - mean) * (r - mean);
  return std::sqrt(s2 / (n - 1));
}

}  // namespace hopperflow::analysis
