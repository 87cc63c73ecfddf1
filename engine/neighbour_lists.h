#pragma once
// NeighbourLists — for every disk, the disks it could touch before either of
// the two leaves its neighbour box (the neighbour-list scheme of Donev,
// Torquato & Stillinger, J. Comput. Phys. 202, 737 (2005), with square boxes).
// A prediction then scans ~5 list entries instead of the ~8-13 disks of a
// 3 x 3 cell neighbourhood. The lists are symmetric: j is in i's list iff i
// is in j's, so whichever of the two predicts last sees the pair.
// An entry packs the partner id (low 28 bits) and which periodic image of the
// partner is the near one (high 4 bits, `code(sx, sy)`, sx, sy in -1, 0, +1).
// Each disk's list is one 64-byte-aligned block: word 0 is the count, then up
// to 15 entries (the block doubles if a list ever needs more), so reading a
// list costs one cache line even when N disks do not fit in the cache.
//
//   NeighbourLists nl(3);
//   nl.add_pair(0, 2, NeighbourLists::code(1, 0));   // 2 is one period to the right of 0
//   nl.count(2);                                     // -> 1, entry 0 with code(-1, 0)
//   nl.unlink(0);                                    // 0 leaves every list
#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/aligned_allocator.h"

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
  // `block` words per disk (count + block - 1 entries); a power of two >= 2.
  explicit NeighbourLists(std::size_t disks, std::uint32_t block = 16)
      : block_(block), disks_(disks), words_(disks * block, 0) {}

  std::uint32_t count(std::uint32_t i) const { return words_[base(i)]; }
  const std::uint32_t* begin(std::uint32_t i) const { return &words_[base(i) + 1]; }

  // j joins i's list as image `c` of j seen from i; i joins j's list as the opposite image.
  void add_pair(std::uint32_t i, std::uint32_t j, std::uint32_t c) {
    append(i, j | (c << kIdBits));
    append(j, i | ((8u - c) << kIdBits));  // code(-sx, -sy) = 8 - code(sx, sy)
  }

  // Removes i from every partner's list and empties i's own.
  void unlink(std::uint32_t i) {
    const std::size_t bi = base(i);
    for (std::uint32_t k = 1; k <= words_[bi]; ++k) {
      const std::uint32_t j = id(words_[bi + k]);
      const std::size_t bj = base(j);
      std::uint32_t& n = words_[bj];
      for (std::uint32_t m = 1; m <= n; ++m)
        if (id(words_[bj + m]) == i) {
          words_[bj + m] = words_[bj + n];
          --n;
          break;
        }
    }
    words_[bi] = 0;
  }

  // Calls f() while i's list holds only the entries for which keep(entry)
  // is true (in their order), then restores the list exactly. Rare paths only: it copies the list.
  template <class Keep, class F>
  void with_only(std::uint32_t i, Keep&& keep, F&& f) {
    const std::size_t bi = base(i);
    const std::vector<std::uint32_t> saved(&words_[bi], &words_[bi] + 1 + words_[bi]);
    std::uint32_t n = 0;
    for (std::uint32_t k = 1; k < saved.size(); ++k)
      if (keep(saved[k])) words_[bi + ++n] = saved[k];
    words_[bi] = n;
    f();
    std::copy(saved.begin(), saved.end(), &words_[bi]);
  }

  void clear() {
    for (std::size_t i = 0; i < disks_; ++i) words_[base(i)] = 0;
  }

  std::size_t bytes() const { return words_.capacity() * sizeof(std::uint32_t); }

 private:
  std::size_t base(std::uint32_t i) const { return static_cast<std::size_t>(i) * block_; }
  void append(std::uint32_t i, std::uint32_t entry) {
    if (words_[base(i)] == block_ - 1) grow();
    std::uint32_t& n = words_[base(i)];
    words_[base(i) + ++n] = entry;
  }
  // Rare (the block starts above the packing bound for a thin box): double it.
  void grow() {
    const std::uint32_t old = block_;
    block_ *= 2;
    Words w(disks_ * block_, 0);
    for (std::size_t i = 0; i < disks_; ++i)
      for (std::uint32_t k = 0; k <= words_[i * old]; ++k) w[i * block_ + k] = words_[i * old + k];
    words_.swap(w);
  }

  using Words = std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>>;
  std::uint32_t block_ = 16;
  std::size_t disks_ = 0;
  Words words_;
};

}  // namespace hopperflow::engine
