#pragma once
// CellGrid — the cell list: nx * ny cells at least `min_size` wide, so points
// closer than that are in the same or one of the 8 neighbouring cells. The
// engine files neighbour-box centres here (min_size = dmax + 2h) and scans it
// only to rebuild a neighbour list, to re-insert a disk or to check overlaps.
// Each cell holds disk ids in a fixed-capacity slot array (no pointer chasing);
// the capacity is the packing bound for the cell size and grows if ever
// exceeded (e.g. many disks above an open lid share the unbounded top row).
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
#include "engine/aligned_allocator.h"

namespace hopperflow::engine {

class CellGrid {
 public:
  CellGrid() = default;
  CellGrid(double width, double height, double min_size, bool periodic_x, bool periodic_y,
           std::size_t disks, double smallest_diameter = 0.0)
      : width_(width), height_(height), periodic_x_(periodic_x), periodic_y_(periodic_y) {
    nx_ = std::max(1, static_cast<int>(std::floor(width / min_size)));
    ny_ = std::max(1, static_cast<int>(std::floor(height / min_size)));
    cw_ = width / nx_;
    ch_ = height / ny_;
    // Packing bound: a k x k sub-grid of squares with diagonal < smallest
    // diameter holds at most one centre each (+2 for round-off at the borders).
    const double dmin = smallest_diameter > 0 ? smallest_diameter : min_size;
    const int k = static_cast<int>(std::floor(std::max(cw_, ch_) * std::sqrt(2.0) / dmin)) + 1;
    capacity_ = k * k + 2;
    count_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
    slots_.assign(count_.size() * capacity_, 0);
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

  std::uint32_t count(int cell) const { return count_[cell]; }
  const std::uint32_t* begin(int cell) const { return &slots_[static_cast<std::size_t>(cell) * capacity_]; }

  void insert(std::uint32_t disk, int cell) {
    if (count_[cell] == static_cast<std::uint32_t>(capacity_)) grow();
    const std::size_t base = static_cast<std::size_t>(cell) * capacity_;
    slot_of_[disk] = count_[cell];
    slots_[base + count_[cell]++] = disk;
  }
  void remove(std::uint32_t disk, int cell) {
    const std::size_t base = static_cast<std::size_t>(cell) * capacity_;
    const std::uint32_t s = slot_of_[disk];
    const std::uint32_t last = slots_[base + --count_[cell]];
    slots_[base + s] = last;
    slot_of_[last] = s;
  }

  std::size_t bytes() const {
    return count_.capacity() * sizeof(std::uint32_t) + slots_.capacity() * sizeof(std::uint32_t) +
           slot_of_.capacity() * sizeof(std::uint32_t);
  }

 private:
  void grow() {
    const int old = capacity_;
    capacity_ *= 2;
    Slots slots(count_.size() * capacity_, 0);
    for (std::size_t c = 0; c < count_.size(); ++c)
      for (std::uint32_t k = 0; k < count_[c]; ++k) slots[c * capacity_ + k] = slots_[c * old + k];
    slots_.swap(slots);
  }

  double width_ = 0, height_ = 0;
  bool periodic_x_ = false, periodic_y_ = false;
  int nx_ = 1, ny_ = 1;
  double cw_ = 1, ch_ = 1;
  int capacity_ = 1;
  std::vector<std::uint32_t> count_;
  using Slots = std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>>;
  Slots slots_;
  Slots slot_of_;
};

}  // namespace hopperflow::engine
