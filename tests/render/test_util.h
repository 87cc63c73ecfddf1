#pragma once
// Small functions shared by the renderer tests.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>
#include <string>

namespace hopperflow::testing {

// A per-process scratch directory under the system temp dir, e.g.
// /tmp/hopper_<tag>_<pid>, removed when the test program exits.
inline std::filesystem::path temp_dir(const std::string& tag) {
  struct Remover {
    std::filesystem::path dir;
    ~Remover() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  auto d = std::filesystem::temp_directory_path() / ("hopper_" + tag + "_" + std::to_string(::getpid()));
  static thread_local std::vector<std::unique_ptr<Remover>> removers;
  if (!std::filesystem::exists(d)) removers.push_back(std::make_unique<Remover>(Remover{d}));
  std::filesystem::create_directories(d);
  return d;
}

// How far an image is from its golden copy: mean |difference| per colour
// channel and the fraction of pixels off by more than 48 in some channel.
struct GoldenDifference {
  double mean = 0, off_fraction = 0;
};
template <class Image>
GoldenDifference golden_difference(const Image& img, const Image& want) {
  double sum = 0;
  std::size_t off = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(img.pixels[i + c]) - int(want.pixels[i + c]));
      sum += d;
      worst = std::max(worst, d);
    }
    off += worst > 48;
  }
  const double pixels = static_cast<double>(img.pixels.size() / 4);
  return {sum / (3 * pixels), static_cast<double>(off) / pixels};
}

}  // namespace hopperflow::testing
