#pragma once
// EventQueue — exactly one time per key (key = disk id, plus a few extra
// keys for frame ticks), earliest first. `update` moves a key's time up or
// down; there is no separate "invalidate": an event that became stale
// because its *partner* changed is detected on pop through the per-disk
// event counters (lazy invalidation, see simulation.cpp), and a disk's own
// re-prediction simply overwrites its entry.
//
// Two modes, fixed by reset():
// - plain: an indexed 4-ary min-heap of all keys (the engine uses it below
//   512 disks, where the whole heap sits in L1; simulation.cpp).
// - horizon (`horizon_target` > 0): only the near future is in the heap —
//   the keys whose time falls before the horizon, a bucket boundary. Later
//   times go unsorted into a ring of time buckets (width w: bucket b holds
//   times t with trunc(t / w) = b) and an overflow list beyond the ring;
//   when the heap runs empty, the next bucket moves into it. The heap then
//   holds ~`horizon_target` keys instead of all N, so the root's sift-down
//   after every event is short and stays in L1/L2, and a far key costs an
//   append.
//   Superseded far entries are left where they are and dropped when their
//   bucket is reached (a far key's pos_ holds a stamp that only its latest
//   entry carries). The width is tuned after every full turn of the ring so
//   that a bucket brings ~horizon_target keys, and a chunk pool left mostly
//   idle by a burst of such entries is given back.
//   Exact order is kept: trunc(t / w) is monotone in t, so every heap time
//   is below every far time.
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
  explicit EventQueue(std::uint32_t keys = 0, std::uint32_t horizon_target = 0) { reset(keys, horizon_target); }

  // All keys present with time +infinity; horizon mode if horizon_target > 0.
  void reset(std::uint32_t keys, std::uint32_t horizon_target = 0) {
    keys_ = keys;
    heap_.assign(std::max<std::uint32_t>(keys, 1), Entry{kInf, 0});
    pos_.resize(keys);
    for (std::uint32_t k = 0; k < keys; ++k) place(k, {kInf, k});
    n_ = keys;
    target_ = horizon_target;
    chunk_ = horizon_target <= 4 * kSmallChunk ? kSmallChunk : kChunk;
    horizon_ = horizon_target > 0;
    calibrated_ = false;
    updates_ = migrated_ = turn_advances_ = 0;
    next_ = kFarBucket;  // everything counts as near until calibrate()
    ring_.clear();
    pool_.clear();
    chunk_next_.clear();
    free_.clear();
    overflow_.clear();
    ring_entries_ = 0;
  }

  std::uint32_t size() const { return keys_; }
  double top_time() const { return heap_[0].time; }  // +inf if nothing is scheduled
  std::uint32_t top_key() const { return heap_[0].key; }
  // The key of the root's earliest child: the next event after the top one
  // unless what the top one schedules comes first (a prefetch hint).
  std::uint32_t runner_up_key() const {
    if (n_ < 2) return top_key();
    std::uint32_t best = 1;
    for (std::uint32_t c = 2; c <= kArity && c < n_; ++c) best = heap_[c].time < heap_[best].time ? c : best;
    return heap_[best].key;
  }

  // Sets the time of `key` (any direction).
  void update(std::uint32_t key, double time) {
    if (!horizon_) [[likely]] {
      change(pos_[key], time);
      return;
    }
    update_horizon(key, time);
  }

  bool horizon_mode() const { return horizon_; }
  std::uint64_t retunes() const { return retunes_; }    // width changes so far (tests)
  std::uint64_t releases() const { return releases_; }  // pool shrinks so far (tests)
  std::size_t bytes() const {
    return heap_.capacity() * sizeof(Entry) + pos_.capacity() * sizeof(std::uint32_t) +
           (pool_.capacity() + overflow_.capacity()) * sizeof(Far) +
           (chunk_next_.capacity() + free_.capacity()) * sizeof(std::uint32_t) + ring_.capacity() * sizeof(Bucket);
  }

 private:
  struct Entry {
    double time;
    std::uint32_t key;
  };
  struct Far {
    double time;
    std::uint32_t key, stamp;
  };
  // Entries per bucket chunk: 64 (1 KiB) for buckets of ~1000 keys, 32 (512
  // bytes) for targets up to 128 keys, where 1 KiB per bucket would be
  // mostly empty (the N = 1000 hopper: 671 -> 635 bytes per disk).
  static constexpr std::uint32_t kChunk = 64, kSmallChunk = 32;
  static constexpr std::uint32_t kNoChunk = 0xFFFFFFFFu;
  struct Bucket {
    std::uint32_t head = kNoChunk, tail = kNoChunk, fill = 0;  // fill: entries in the tail chunk
  };
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr std::uint32_t kArity = 4;
  static constexpr std::uint32_t kPrefetchFrom = 1u << 14;  // entries: 256 KiB of heap
  static constexpr std::uint32_t kFarBit = 1u << 31;        // pos_ of a far key: kFarBit | stamp
  static constexpr std::int64_t kFarBucket = std::numeric_limits<std::int64_t>::max() / 2;  // +inf and beyond

  // --- the heap
  void place(std::uint32_t i, Entry e) {
    heap_[i] = e;
    pos_[e.key] = i;
  }
  [[gnu::always_inline]] void change(std::uint32_t i, double time) {
    const double old = heap_[i].time;
    heap_[i].time = time;
    if (time < old) {
      sift_up(i);
    } else if (time > old) {
      sift_down(i);
    }
  }
  // always_inline: with the horizon functions as more callers GCC stopped
  // inlining the sifts into predict(), at a measurable cost.
  [[gnu::always_inline]] void sift_up(std::uint32_t i) {
    const Entry e = heap_[i];
    while (i > 0) {
      const std::uint32_t parent = (i - 1) / kArity;
      if (!(e.time < heap_[parent].time)) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, e);
  }
  [[gnu::always_inline]] void sift_down(std::uint32_t i) {
    const Entry e = heap_[i];
    const std::uint32_t n = n_;
    for (;;) {
      const std::uint32_t first = kArity * i + 1;
      if (first >= n) break;
      const std::uint32_t last = first + kArity < n ? first + kArity : n;
      // In a heap larger than the L2 cache each level is a cache miss: the
      // grandchildren (16 entries, 256 bytes) are fetched while this level
      // is compared (in a small heap the extra work only costs).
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
  void heap_push(std::uint32_t key, double time) {
    const std::uint32_t i = n_++;
    place(i, {time, key});
    sift_up(i);
  }
  void heap_remove(std::uint32_t i) {
    const double old = heap_[i].time;
    const Entry last = heap_[--n_];
    heap_[n_].time = kInf;  // an empty heap's top reads +inf
    if (i == n_) return;
    place(i, last);
    if (last.time < old) {
      sift_up(i);
    } else if (last.time > old) {
      sift_down(i);
    }
  }

  // --- the horizon
  // The bucket of time t: truncation is monotone, which is all the order needs.
  std::int64_t bucket(double t) const {
    const double q = t * inv_width_;
    return q < 4e18 && q > -4e18 ? static_cast<std::int64_t>(q) : (q > 0 ? kFarBucket : -kFarBucket);
  }
  std::int64_t ring_end() const { return next_ + static_cast<std::int64_t>(ring_.size()); }
  bool valid(const Far& f) const { return pos_[f.key] == (kFarBit | f.stamp); }

  [[gnu::noinline]] void update_horizon(std::uint32_t key, double time) {
    if (!calibrated_) {
      change(pos_[key], time);
      if (++updates_ >= 2ull * keys_) calibrate();
      return;
    }
    const std::uint32_t loc = pos_[key];
    const bool near = bucket(time) < next_;
    if (loc < kFarBit) {
      if (near) {
        change(loc, time);
      } else {
        heap_remove(loc);
        far_push(key, time);
        if (n_ == 0) refill();
      }
    } else if (near) {
      heap_push(key, time);  // its far entry is now stale
    } else {
      far_push(key, time);
    }
  }

  // (The 31-bit stamp wraps, which is safe: a superseded entry is dropped
  // within one turn of the ring, ~8 N pushes, far fewer than 2^31.)
  void far_push(std::uint32_t key, double time) {
    const std::int64_t b = bucket(time);
    stamp_ = (stamp_ + 1) & (kFarBit - 1);
    pos_[key] = kFarBit | stamp_;
    const Far f{time, key, stamp_};
    if (!into_ring(f, b)) overflow_.push_back(f);
  }
  // Files f (in bucket b) into the ring if the ring reaches that far; false if not.
  bool into_ring(const Far& f, std::int64_t b) {
    if (b >= ring_end()) return false;
    append(ring_[static_cast<std::size_t>(b) & (ring_.size() - 1)], f);
    return true;
  }

  // A bucket is a chain of chunks from one pool. A migrated bucket's chunks
  // go back on a stack and are the next ones filled, while still in the
  // cache; per-bucket vectors kept the largest size each bucket ever had
  // (~20 N entries at N = 1e5) and were cold when appended to.
  void append(Bucket& b, const Far& f) {
    if (b.tail == kNoChunk || b.fill == chunk_) {
      std::uint32_t c;
      if (!free_.empty()) {
        c = free_.back();
        free_.pop_back();
      } else {
        c = static_cast<std::uint32_t>(chunk_next_.size());
        chunk_next_.push_back(kNoChunk);
        pool_.resize(pool_.size() + chunk_);
      }
      chunk_next_[c] = kNoChunk;
      (b.tail == kNoChunk ? b.head : chunk_next_[b.tail]) = c;
      b.tail = c;
      b.fill = 0;
    }
    pool_[static_cast<std::size_t>(b.tail) * chunk_ + b.fill++] = f;
    ++ring_entries_;
  }
  // Calls f(entry) for every entry of b, then empties b (its chunks back on the stack).
  template <class F>
  void drain(Bucket& b, F&& f) {
    for (std::uint32_t c = b.head; c != kNoChunk;) {
      const std::uint32_t n = c == b.tail ? b.fill : chunk_;
      const Far* e = &pool_[static_cast<std::size_t>(c) * chunk_];
      for (std::uint32_t k = 0; k < n; ++k) f(e[k]);
      ring_entries_ -= n;
      migrated_ += n;
      const std::uint32_t next = chunk_next_[c];
      free_.push_back(c);
      c = next;
    }
    b = Bucket{};
  }

  // Overflow entries that now fall within the ring move into it; stale ones
  // are dropped. Done whenever next_ crosses a multiple of the ring size, so
  // an overflow entry (bucket >= ring_end() when pushed) is in the ring
  // before its bucket is reached.
  void redistribute() {
    std::size_t kept = 0;
    for (const Far& f : overflow_) {
      if (valid(f) && !into_ring(f, bucket(f.time))) overflow_[kept++] = f;
    }
    overflow_.resize(kept);
    // A burst of far times (a hopper filling from rest) must not pin its
    // peak for the rest of the run.
    if (overflow_.capacity() > 1024 && overflow_.capacity() > 8 * kept) overflow_.shrink_to_fit();
  }

  // The heap ran empty: move buckets into it until it holds something.
  void refill() {
    const auto mask = static_cast<std::int64_t>(ring_.size() - 1);
    while (n_ == 0) {
      if (ring_entries_ == 0) {
        // Jump to the earliest overflow bucket (nothing in between).
        std::int64_t lo = kFarBucket;
        for (const Far& f : overflow_)
          if (valid(f)) lo = std::min(lo, bucket(f.time));
        if (lo >= kFarBucket) return;  // only +inf left
        next_ = lo;
        redistribute();
      } else if ((next_ & mask) == 0) {
        if (turn_advances_ >= ring_.size() && retune()) continue;
        if (mostly_idle_chunks()) {
          refile(true);
          continue;
        }
        redistribute();
      }
      drain(ring_[static_cast<std::size_t>(next_ & mask)], [this](const Far& f) {
        if (valid(f)) heap_push(f.key, f.time);
      });
      ++turn_advances_;
      ++next_;
    }
  }

  // Over two thirds of the chunks on the free stack (checked once per turn
  // of the ring): a burst of stale entries, e.g. while a hopper fills from
  // rest, left a pool far larger than the buckets now need.
  bool mostly_idle_chunks() const {
    const std::size_t idle = free_.size(), used = chunk_next_.size() - idle;
    return idle > 64 && idle > 2 * used;
  }

  // All valid keys re-filed from scratch with the current width: the
  // earliest bucket goes to the heap, the rest far. `release`: the chunk
  // pool and the overflow list are freed first and rebuilt at the size
  // they need now.
  void refile(bool release = false) {
    std::vector<Entry> all(heap_.begin(), heap_.begin() + n_);
    for (Bucket& b : ring_)
      drain(b, [&](const Far& f) {
        if (valid(f)) all.push_back({f.time, f.key});
      });
    for (const Far& f : overflow_)
      if (valid(f)) all.push_back({f.time, f.key});
    overflow_.clear();
    if (release) {
      for (auto* v : {&pool_, &overflow_}) std::vector<Far>().swap(*v);
      for (auto* v : {&chunk_next_, &free_}) std::vector<std::uint32_t>().swap(*v);
      ++releases_;
    }
    ring_entries_ = 0;
    while (n_ > 0) heap_remove(n_ - 1);
    double t0 = kInf;
    for (const Entry& e : all) t0 = std::min(t0, e.time);
    next_ = t0 < kInf ? bucket(t0) + 1 : 0;
    for (const Entry& e : all) {
      if (bucket(e.time) < next_) {
        heap_push(e.key, e.time);
      } else {
        far_push(e.key, e.time);
      }
    }
  }

  // After a full turn of the ring: if a bucket brought far from target_
  // keys on average, re-file with the width that would have given target_
  // (changed by at most 8x at once). Returns whether it re-filed.
  bool retune() {
    const double avg = static_cast<double>(migrated_) / static_cast<double>(turn_advances_);
    if (avg > 0.5 * target_ && avg < 2.0 * target_) {
      migrated_ = turn_advances_ = 0;
      return false;
    }
    const double factor = avg > 0 ? std::clamp(target_ / avg, 0.125, 8.0) : 8.0;
    inv_width_ /= factor;
    ++retunes_;
    refile();
    migrated_ = turn_advances_ = 0;  // refile's draining counts nothing
    return true;
  }

  // The first width, once every key has been predicted (2 N updates): the
  // spread of the target_ earliest times. The ring spans ~8 N keys' worth
  // of buckets, so that the overflow holds little but +inf.
  void calibrate() {
    calibrated_ = true;
    std::vector<double> t;
    for (std::uint32_t i = 0; i < n_; ++i)
      if (heap_[i].time < kInf) t.push_back(heap_[i].time);
    if (t.size() < 2 * static_cast<std::size_t>(target_)) {  // too few scheduled keys: stay a plain heap
      horizon_ = false;
      return;
    }
    std::nth_element(t.begin(), t.begin() + target_, t.end());
    const double t0 = *std::min_element(t.begin(), t.begin() + target_);
    const double width = t[target_] - t0;
    inv_width_ = width > 0 ? 1.0 / width : 1.0;
    std::size_t buckets = 8;
    while (buckets < 8ull * keys_ / target_) buckets *= 2;
    ring_.assign(buckets, Bucket{});
    refile();
    migrated_ = turn_advances_ = 0;
  }

  std::uint32_t keys_ = 0, n_ = 0;  // keys; entries in the heap (all keys in plain mode)
  std::uint32_t target_ = 0, chunk_ = kChunk;
  bool horizon_ = false, calibrated_ = false;
  std::uint64_t updates_ = 0, migrated_ = 0, turn_advances_ = 0, retunes_ = 0, releases_ = 0;
  double inv_width_ = 1.0;
  std::int64_t next_ = kFarBucket;  // the first bucket not yet in the heap: the horizon
  std::uint32_t stamp_ = 0;
  std::size_t ring_entries_ = 0;       // in the ring, stale ones included
  std::vector<Bucket> ring_;  // a power of two of buckets
  std::vector<Far> pool_;     // the buckets' chunks, chunk_ entries each
  std::vector<std::uint32_t> chunk_next_, free_;  // per chunk: the next in its bucket; chunks not in use
  std::vector<Far> overflow_;
  std::vector<Entry, AlignedAllocator<Entry>> heap_;  // large heaps on huge pages (aligned_allocator.h)
  std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>> pos_;  // heap index, or kFarBit | stamp
};

}  // namespace hopperflow::engine
