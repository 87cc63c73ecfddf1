#pragma once
// PairCounter — counts collisions per disk pair within one window. Dense
// flow repeats the same pairs many times per window (frequent colliders), so
// an open-addressing hash table of the distinct pairs plus one sort of those
// at the end is much cheaper than logging and sorting every collision.
//
//   PairCounter pc;
//   pc.add(3, 1); pc.add(1, 3); pc.add(0, 2);
//   std::vector<PairCount> out;
//   pc.sorted(out);   // {0,2,1}, {1,3,2}
//   pc.clear();
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/frame.h"

namespace hopperflow::engine {

class PairCounter {
 public:
  PairCounter() { rehash(1024); }

  void add(std::uint32_t i, std::uint32_t j) {
    if (i > j) std::swap(i, j);
    const std::uint64_t key = (static_cast<std::uint64_t>(i) << 32 | j) + 1;  // 0 = empty
    std::size_t s = slot(key);
    while (keys_[s] != 0 && keys_[s] != key) s = (s + 1) & mask_;
    if (keys_[s] == 0) {
      keys_[s] = key;
      used_.push_back(static_cast<std::uint32_t>(s));
      if (used_.size() * 2 > keys_.size()) {
        ++counts_[s];
        rehash(keys_.size() * 2);
        return;
      }
    }
    ++counts_[s];
  }

  // Distinct pairs with their counts, sorted by (i, j).
  void sorted(std::vector<PairCount>& out) const {
    out.clear();
    out.reserve(used_.size());
    for (std::uint32_t s : used_) {
      const std::uint64_t key = keys_[s] - 1;
      out.push_back({static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key & 0xFFFFFFFFu), counts_[s]});
    }
    std::sort(out.begin(), out.end(),
              [](const PairCount& a, const PairCount& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  }

  void clear() {
    for (std::uint32_t s : used_) {
      keys_[s] = 0;
      counts_[s] = 0;
    }
    used_.clear();
  }

  std::size_t bytes() const {
    return keys_.capacity() * sizeof(std::uint64_t) + counts_.capacity() * sizeof(std::uint32_t) +
           used_.capacity() * sizeof(std::uint32_t);
  }

 private:
  std::size_t slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & mask_;
  }
  void rehash(std::size_t size) {
    std::vector<std::uint64_t> old_keys(size, 0);
    std::vector<std::uint32_t> old_counts(size, 0);
    old_keys.swap(keys_);
    old_counts.swap(counts_);
    mask_ = size - 1;
    std::vector<std::uint32_t> old_used;
    old_used.swap(used_);
    for (std::uint32_t s : old_used) {
      std::size_t t = slot(old_keys[s]);
      while (keys_[t] != 0) t = (t + 1) & mask_;
      keys_[t] = old_keys[s];
      counts_[t] = old_counts[s];
      used_.push_back(static_cast<std::uint32_t>(t));
    }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> counts_;
  std::vector<std::uint32_t> used_;
  std::size_t mask_ = 0;
};

}  // namespace hopperflow::engine
