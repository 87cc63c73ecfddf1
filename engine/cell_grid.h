#pragma once
// CellGrid — the cell list: nx * ny cells at least `min_size` wide, so points
// closer than that are in the same or one of the 8 neighbouring cells. The
// engine files neighbour-box centres here (min_size = dmax + 2h) and scans it
// only to rebuild a neighbour list, to re-insert a disk or to check overlaps.
// Each cell is one block of words, its count followed by its disk ids (no
// pointer chasing). Blocks are sized for the mean occupancy, not for the
// packing bound, and all double if a cell ever fills (e.g. many disks above
// an open lid share the unbounded top row): at N = 1e5 the grid is then
// 1.6 MB instead of 5.6, which leaves the L3 cache to the event data.
// Along a wall-bounded direction cell_of clamps, so the first and last cells
// take every point beyond them; along a periodic one points wrap.
//
//   CellGrid g(20.0, 76.5, 1.2, false, false, 1000);
//   int c = g.cell_of(3.0, 4.0);
//   g.insert(7, c);
//   g.remove(7, c);
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "engine/counted_blocks.h"

namespace hopperflow::engine {

class CellGrid {
 public:
  CellGrid() = default;
  CellGrid(double width, double height, double min_size, bool periodic_x, bool periodic_y, std::size_t disks)
      : width_(width), height_(height), periodic_x_(periodic_x), periodic_y_(periodic_y) {
    nx_ = std::max(1, static_cast<int>(std::floor(width / min_size)));
    ny_ = std::max(1, static_cast<int>(std::floor(height / min_size)));
    cw_ = width / nx_;
    ch_ = height / ny_;
    // A block holds the count and at least the mean occupancy + 4 members
    // (8 words, 7 members, for the gas and the hopper, where no cell was
    // seen to outgrow them); growing keeps every cell's order, so when
    // it happens changes nothing but memory.
    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
    const double mean = static_cast<double>(disks) / static_cast<double>(cells);
    block_ = 8;
    while (block_ < mean + 5.0) block_ *= 2;
    words_.assign(cells * block_, 0);
    slot_of_.assign(disks, 0);
  }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int cells() const { return nx_ * ny_; }
  int ix(int cell) const { return cell % nx_; }
  int iy(int cell) const { return cell / nx_; }

  // Cell of a point. Along a periodic direction the point is first wrapped
  // into [0, L); the index is then clamped, never wrapped, so a point at
  // L - ulp (x / cw rounding up to nx) lands in the last cell, next to where
  // it is, not in the first one (whose neighbour images would be a period off).
  int cell_of(double x, double y) const {
    if (periodic_x_) x -= width_ * std::floor(x / width_);
    if (periodic_y_) y -= height_ * std::floor(y / height_);
    const int i = std::clamp(static_cast<int>(std::floor(x / cw_)), 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y / ch_)), 0, ny_ - 1);
    return j * nx_ + i;
  }

  std::uint32_t count(int cell) const { return words_[base(cell)]; }
  const std::uint32_t* begin(int cell) const { return &words_[base(cell) + 1]; }

  void insert(std::uint32_t disk, int cell) {
    if (words_[base(cell)] == block_ - 1) grow();
    std::uint32_t& n = words_[base(cell)];
    slot_of_[disk] = n;
    words_[base(cell) + 1 + n++] = disk;
  }
  void remove(std::uint32_t disk, int cell) {
    const std::size_t b = base(cell);
    const std::uint32_t s = slot_of_[disk];
    const std::uint32_t last = words_[b + words_[b]--];
    words_[b + 1 + s] = last;
    slot_of_[last] = s;
  }

  std::size_t bytes() const { return (words_.capacity() + slot_of_.capacity()) * sizeof(std::uint32_t); }

 private:
  std::size_t base(int cell) const { return static_cast<std::size_t>(cell) * block_; }
  void grow() { double_blocks(words_, block_); }

  double width_ = 0, height_ = 0;
  bool periodic_x_ = false, periodic_y_ = false;
  int nx_ = 1, ny_ = 1;
  double cw_ = 1, ch_ = 1;
  std::uint32_t block_ = 8;
  CountedWords words_;  // one counted block per cell (counted_blocks.h)
  std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>> slot_of_;  // a disk's place in its cell
};

}  // namespace hopperflow::engine
