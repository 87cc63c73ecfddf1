#include "render/yuv.h"

#include <vector>

namespace hopperflow::render {

namespace {

// BT.709 (Kr = 0.2126, Kb = 0.0722) scaled to limited range: Y' in 16..235
// (219/255 per unit), Cb, Cr in 16..240 (224/255), times 2^15. Each chroma
// row sums to 0 so grey maps to exactly 128; the luma row sums to 219/255.
constexpr int kShift = 15;
constexpr int kYr = 5983, kYg = 20127, kYb = 2032;
constexpr int kUr = -3298, kUg = -11094, kUb = 14392;
constexpr int kVr = 14392, kVg = -13073, kVb = -1319;
static_assert(kUr + kUg + kUb == 0 && kVr + kVg + kVb == 0);

// One pair of RGBA rows -> two luma rows and one chroma row. The loops are
// kept simple so that the compiler vectorises them.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void row_pair(const std::uint8_t* __restrict a, const std::uint8_t* __restrict b, int width, std::uint8_t* __restrict ya,
              std::uint8_t* __restrict yb, std::uint8_t* __restrict u, std::uint8_t* __restrict v,
              std::int16_t* __restrict sr, std::int16_t* __restrict sg, std::int16_t* __restrict sb) {
  constexpr int y_bias = (16 << kShift) + (1 << (kShift - 1));
  for (int x = 0; x < width; ++x) {
    const int ra = a[4 * x], ga = a[4 * x + 1], ba = a[4 * x + 2];
    const int rb = b[4 * x], gb = b[4 * x + 1], bb = b[4 * x + 2];
    ya[x] = static_cast<std::uint8_t>((kYr * ra + kYg * ga + kYb * ba + y_bias) >> kShift);
    yb[x] = static_cast<std::uint8_t>((kYr * rb + kYg * gb + kYb * bb + y_bias) >> kShift);
    sr[x] = static_cast<std::int16_t>(ra + rb);
    sg[x] = static_cast<std::int16_t>(ga + gb);
    sb[x] = static_cast<std::int16_t>(ba + bb);
  }
  // Weights (1 2 1) x (1 1) sum to 8: three more bits of shift.
  constexpr int c_shift = kShift + 3;
  constexpr int c_bias = (128 << c_shift) + (1 << (c_shift - 1));
  auto chroma = [&](int i, int r, int g, int bl) {
    u[i] = static_cast<std::uint8_t>((kUr * r + kUg * g + kUb * bl + c_bias) >> c_shift);
    v[i] = static_cast<std::uint8_t>((kVr * r + kVg * g + kVb * bl + c_bias) >> c_shift);
  };
  chroma(0, 3 * sr[0] + sr[1], 3 * sg[0] + sg[1], 3 * sb[0] + sb[1]);  // the left edge repeats column 0
  const int half = width / 2;
  for (int i = 1; i < half; ++i) {
    const int x = 2 * i;
    const int r = sr[x - 1] + 2 * sr[x] + sr[x + 1];
    const int g = sg[x - 1] + 2 * sg[x] + sg[x + 1];
    const int bl = sb[x - 1] + 2 * sb[x] + sb[x + 1];
    u[i] = static_cast<std::uint8_t>((kUr * r + kUg * g + kUb * bl + c_bias) >> c_shift);
    v[i] = static_cast<std::uint8_t>((kVr * r + kVg * g + kVb * bl + c_bias) >> c_shift);
  }
}

}  // namespace

void rgba_to_yuv420(const std::uint8_t* rgba, std::ptrdiff_t stride, int width, int height,
                    const std::array<std::uint8_t*, 3>& planes, const std::array<int, 3>& linesize) {
  thread_local std::vector<std::int16_t> sums;
  sums.resize(3 * static_cast<std::size_t>(width));
  std::int16_t* sr = sums.data();
  for (int y = 0; y + 1 < height; y += 2) {
    const std::uint8_t* a = rgba + y * stride;
    row_pair(a, a + stride, width, planes[0] + static_cast<std::ptrdiff_t>(y) * linesize[0],
             planes[0] + static_cast<std::ptrdiff_t>(y + 1) * linesize[0],
             planes[1] + static_cast<std::ptrdiff_t>(y / 2) * linesize[1],
             planes[2] + static_cast<std::ptrdiff_t>(y / 2) * linesize[2], sr, sr + width, sr + 2 * width);
  }
}

}  // namespace hopperflow::render
