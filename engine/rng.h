#pragma once
// Rng — the engine's one source of randomness: std::mt19937_64 (its output
// sequence is fixed by the standard) with hand-written conversions, because
// std::uniform_real_distribution / normal_distribution differ between
// standard libraries and would break bit-identical runs across platforms.
//
//   Rng rng(42);
//   double u = rng.uniform();        // [0, 1)
//   double z = rng.normal();         // N(0, 1)
//   std::uint64_t k = rng.below(6);  // 0..5
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

namespace hopperflow::engine {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : gen_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n), n > 0 (rejection: no modulo bias).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x;
    do x = gen_();
    while (x >= limit);
    return x % n;
  }

  // Standard normal deviate (Box–Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

  // The generator's whole state in the standard's text form (checkpoints),
  // and back; set_state returns false on text that is not such a state.
  std::string state() const {
    std::ostringstream out;
    out << gen_;
    return out.str();
  }
  bool set_state(const std::string& text) {
    std::istringstream in(text);
    std::mt19937_64 g;
    if (!(in >> g)) return false;
    gen_ = g;
    return true;
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace hopperflow::engine
