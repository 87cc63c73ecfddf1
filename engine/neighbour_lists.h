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

#include "engine/counted_blocks.h"

namespace hopperflow::engine {

class NeighbourLists {
 public:
  static constexpr std::uint32_t kIdBits = 28;
  static constexpr std::uint32_t kIdMask = (1u << kIdBits) - 1;
  static constexpr std::uint32_t kMaxDisks = kIdMask;

  static constexpr std::uint32_t code(int sx, int sy) { return static_cast<std::uint32_t>((sx + 1) * 3 + (sy + 1)); }
  static constexpr std::uint32_t id(std::uint32_t entry) { return entry & kIdMask; }
  static constexpr std::uint32_t image(std::uint32_t entry) { return entry >> kIdBits; }
  static constexpr std::uint32_t entry(std::uint32_t j, std::uint32_t c) { return j | (c << kIdBits); }

  NeighbourLists() = default;
  // `block` words per disk (count + block - 1 entries); a power of two >= 2.
  explicit NeighbourLists(std::size_t disks, std::uint32_t block = 16)
      : block_(block), disks_(disks), words_(disks * block, 0) {}

  std::uint32_t count(std::uint32_t i) const { return words_[base(i)]; }
  const std::uint32_t* begin(std::uint32_t i) const { return &words_[base(i) + 1]; }

  // j joins i's list as image `c` of j seen from i; i joins j's list as the opposite image.
  void add_pair(std::uint32_t i, std::uint32_t j, std::uint32_t c) {
    append(i, entry(j, c));
    append(j, entry(i, 8u - c));  // code(-sx, -sy) = 8 - code(sx, sy)
  }

  // Removes i from every partner's list and empties i's own.
  void unlink(std::uint32_t i) {
    const std::size_t bi = base(i);
    for (std::uint32_t k = 1; k <= words_[bi]; ++k)
      remove_if_first(id(words_[bi + k]), [i](std::uint32_t e) { return id(e) == i; });
    words_[bi] = 0;
  }
  // i's list becomes `fresh` (n entries, `entry(j, c)` each, as add_pair
  // would make them). Partners that stay keep their entry for i; only the
  // lists of departed and new partners change, so a rebuild touches the
  // partners' lists for the changes alone.
  void relink(std::uint32_t i, const std::uint32_t* fresh, std::uint32_t n) {
    constexpr std::uint32_t kMaxOld = 32;  // bits of `kept`; longer lists take the plain path
    const std::uint32_t n_old = count(i);
    if (n_old > kMaxOld) {
      unlink(i);
      for (std::uint32_t k = 0; k < n; ++k) add_pair(i, id(fresh[k]), image(fresh[k]));
      return;
    }
    std::uint32_t old[kMaxOld];
    std::copy(begin(i), begin(i) + n_old, old);
    std::uint32_t kept = 0;
    words_[base(i)] = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t m = 0;
      while (m < n_old && old[m] != fresh[k]) ++m;
      if (m < n_old) {
        kept |= 1u << m;
        append(i, fresh[k]);
      } else {
        add_pair(i, id(fresh[k]), image(fresh[k]));
      }
    }
    for (std::uint32_t m = 0; m < n_old; ++m)
      if (!(kept & (1u << m))) {
        const std::uint32_t mirror = entry(i, 8u - image(old[m]));
        remove_if_first(id(old[m]), [mirror](std::uint32_t e) { return e == mirror; });
      }
  }
  // Every entry of i's list has its mirror in the partner's list, once (a debug check).
  bool symmetric_at(std::uint32_t i) const {
    for (std::uint32_t k = 0; k < count(i); ++k) {
      const std::uint32_t e = begin(i)[k], mirror = entry(i, 8u - image(e));
      const std::uint32_t* p = begin(id(e));
      if (std::count(p, p + count(id(e)), mirror) != 1) return false;
    }
    return true;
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
  // Removes the first entry of j's list for which match(entry) holds.
  template <class Match>
  void remove_if_first(std::uint32_t j, Match&& match) {
    const std::size_t bj = base(j);
    std::uint32_t& n = words_[bj];
    for (std::uint32_t m = 1; m <= n; ++m)
      if (match(words_[bj + m])) {
        words_[bj + m] = words_[bj + n];
        --n;
        break;
      }
  }

  void append(std::uint32_t i, std::uint32_t e) {
    if (words_[base(i)] == block_ - 1) grow();
    std::uint32_t& n = words_[base(i)];
    words_[base(i) + ++n] = e;
  }
  // Rare (the block starts above the packing bound for a thin box): double it.
  void grow() { double_blocks(words_, block_); }

  std::uint32_t block_ = 16;
  std::size_t disks_ = 0;
  CountedWords words_;
};

}  // namespace hopperflow::engine
