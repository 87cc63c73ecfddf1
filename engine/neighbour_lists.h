#pragma once
// NeighbourLists — for every disk, the disks it could touch before either of
// the two leaves its neighbour box (the neighbour-list scheme of Donev,
// Torquato & Stillinger, J. Comput. Phys. 202, 737 (2005), with square boxes).
// A prediction then scans ~5 list entries instead of the ~8-13 disks of a
// 3 x 3 cell neighbourhood. The lists are symmetric: j is in i's list iff i
// is in j's, so whichever of the two predicts last sees the pair.
// An entry packs the partner id (low 28 bits) and which periodic image of the
// partner is the near one (high 4 bits, `code(sx, sy)`, sx, sy in -1, 0, +1).
//
//   NeighbourLists nl(3);
//   nl.add_pair(0, 2, NeighbourLists::code(1, 0));   // 2 is one period to the right of 0
//   nl.count(2);                                     // -> 1, entry 0 with code(-1, 0)
//   nl.unlink(0);                                    // 0 leaves every list
#include <algorithm>
#include <cstdint>
#include <vector>

namespace hopperflow::engine {

class NeighbourLists {
 public:
  static constexpr std::uint32_t kIdBits = 28;
  static constexpr std::uint32_t kIdMask = (1u << kIdBits) - 1;
  static constexpr std::uint32_t kMaxDisks = kIdMask;

  static constexpr std::uint32_t code(int sx, int sy) { return static_cast<std::uint32_t>((sx + 1) * 3 + (sy + 1)); }
  static constexpr std::uint32_t id(std::uint32_t entry) { return entry & kIdMask; }
  static constexpr std::uint32_t image(std::uint32_t entry) { return entry >> kIdBits; }

  NeighbourLists() = default;
  explicit NeighbourLists(std::size_t disks, std::uint32_t capacity = 16)
      : capacity_(capacity), count_(disks, 0), entries_(disks * capacity, 0) {}

  std::uint32_t count(std::uint32_t i) const { return count_[i]; }
  const std::uint32_t* begin(std::uint32_t i) const { return &entries_[static_cast<std::size_t>(i) * capacity_]; }

  // j joins i's list as image `c` of j seen from i; i joins j's list as the opposite image.
  void add_pair(std::uint32_t i, std::uint32_t j, std::uint32_t c) {
    append(i, j | (c << kIdBits));
    append(j, i | ((8u - c) << kIdBits));  // code(-sx, -sy) = 8 - code(sx, sy)
  }

  // Removes i from every partner's list and empties i's own.
  void unlink(std::uint32_t i) {
    const std::size_t base_i = static_cast<std::size_t>(i) * capacity_;
    for (std::uint32_t k = 0; k < count_[i]; ++k) {
      const std::uint32_t j = id(entries_[base_i + k]);
      std::uint32_t* list = &entries_[static_cast<std::size_t>(j) * capacity_];
      std::uint32_t& n = count_[j];
      for (std::uint32_t m = 0; m < n; ++m)
        if (id(list[m]) == i) {
          list[m] = list[--n];
          break;
        }
    }
    count_[i] = 0;
  }

  void clear() { std::fill(count_.begin(), count_.end(), 0u); }

  std::size_t bytes() const {
    return count_.capacity() * sizeof(std::uint32_t) + entries_.capacity() * sizeof(std::uint32_t);
  }

 private:
  void append(std::uint32_t i, std::uint32_t entry) {
    if (count_[i] == capacity_) grow();
    entries_[static_cast<std::size_t>(i) * capacity_ + count_[i]++] = entry;
  }
  // Rare (the capacity starts above the packing bound for a thin box): double it.
  void grow() {
    const std::uint32_t old = capacity_;
    capacity_ *= 2;
    std::vector<std::uint32_t> e(count_.size() * capacity_, 0);
    for (std::size_t i = 0; i < count_.size(); ++i)
      for (std::uint32_t k = 0; k < count_[i]; ++k) e[i * capacity_ + k] = entries_[i * old + k];
    entries_.swap(e);
  }

  std::uint32_t capacity_ = 16;
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> entries_;
};

}  // namespace hopperflow::engine
