#pragma once
// EventQueue — an indexed 4-ary min-heap holding exactly one time per key
// (key = disk id, plus a few extra keys for frame ticks). `update` moves a
// key's time up or down in O(log n); there is no separate "invalidate":
// an event that became stale because its *partner* changed is detected on
// pop through the per-disk event counters (lazy invalidation, see
// simulation.cpp), and a disk's own re-prediction simply overwrites its entry.
//
//   EventQueue q(3);
//   q.update(0, 2.5); q.update(1, 1.0); q.update(2, kNever);
//   q.top_key();   // -> 1
//   q.update(1, 3.0);
//   q.top_key();   // -> 0
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/aligned_allocator.h"

namespace hopperflow::engine {

class EventQueue {
 public:
  explicit EventQueue(std::uint32_t keys = 0) { reset(keys); }

  // All keys present with time +infinity.
  void reset(std::uint32_t keys) {
    heap_.resize(keys);
    pos_.resize(keys);
    for (std::uint32_t k = 0; k < keys; ++k) {
      heap_[k] = {std::numeric_limits<double>::infinity(), k};
      pos_[k] = k;
    }
  }

  std::uint32_t size() const { return static_cast<std::uint32_t>(heap_.size()); }
  double top_time() const { return heap_[0].time; }
  std::uint32_t top_key() const { return heap_[0].key; }
  double time_of(std::uint32_t key) const { return heap_[pos_[key]].time; }
  // The key of the root's earliest child: the next event after the top one
  // unless what the top one schedules comes first (a prefetch hint).
  std::uint32_t runner_up_key() const {
    const std::uint32_t n = size();
    if (n < 2) return top_key();
    std::uint32_t best = 1;
    for (std::uint32_t c = 2; c <= kArity && c < n; ++c) best = heap_[c].time < heap_[best].time ? c : best;
    return heap_[best].key;
  }

  // Sets the time of `key` (any direction).
  void update(std::uint32_t key, double time) {
    std::uint32_t i = pos_[key];
    const double old = heap_[i].time;
    heap_[i].time = time;
    if (time < old) {
      sift_up(i);
    } else if (time > old) {
      sift_down(i);
    }
  }

 private:
  struct Entry {
    double time;
    std::uint32_t key;
  };
  static constexpr std::uint32_t kArity = 4;
  static constexpr std::uint32_t kPrefetchFrom = 1u << 14;  // entries: 256 KiB of heap

  void place(std::uint32_t i, Entry e) {
    heap_[i] = e;
    pos_[e.key] = i;
  }
  void sift_up(std::uint32_t i) {
    const Entry e = heap_[i];
    while (i > 0) {
      const std::uint32_t parent = (i - 1) / kArity;
      if (!(e.time < heap_[parent].time)) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, e);
  }
  void sift_down(std::uint32_t i) {
    const Entry e = heap_[i];
    const std::uint32_t n = size();
    for (;;) {
      const std::uint32_t first = kArity * i + 1;
      if (first >= n) break;
      const std::uint32_t last = first + kArity < n ? first + kArity : n;
      // In a heap larger than the L2 cache each level is a cache miss: the
      // grandchildren (16 entries, 256 bytes) are fetched while this level
      // is compared. (In a small heap the extra work costs ~3 %.)
      const std::uint32_t grand = kArity * first + 1;
      if (n >= kPrefetchFrom && grand < n)
        for (std::uint32_t g = 0; g < kArity * kArity; g += 4) __builtin_prefetch(&heap_[std::min(grand + g, n - 1)]);
      // Branch-free minimum of the children (conditional moves): the
      // comparisons are data-random, and mispredicted branches cost more
      // than the whole sift otherwise.
      std::uint32_t best = first;
      double best_time = heap_[first].time;
      for (std::uint32_t c = first + 1; c < last; ++c) {
        const double t = heap_[c].time;
        const bool less = t < best_time;
        best = less ? c : best;
        best_time = less ? t : best_time;
      }
      if (!(best_time < e.time)) break;
      place(i, heap_[best]);
      i = best;
    }
    place(i, e);
  }

  std::vector<Entry, AlignedAllocator<Entry>> heap_;  // large heaps on huge pages (aligned_allocator.h)
  std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>> pos_;
};

}  // namespace hopperflow::engine
