// Unit tests of the event-time predictors, the event queue and the collision rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "engine/aligned_allocator.h"
#include "engine/collision_rules.h"
#include "engine/event_queue.h"
#include "engine/predictors.h"
#include "engine/rng.h"

using namespace hopperflow;
using namespace hopperflow::engine;

// ---------- disk–disk

TEST(DiskDiskTime, HeadOn) { EXPECT_DOUBLE_EQ(disk_disk_time({3, 0}, {-2, 0}, 1.0), 1.0); }

TEST(DiskDiskTime, Grazing) {
  // Impact parameter just below sigma hits at the analytic time; just above misses.
  const double b = 1.0 - 1e-6;
  EXPECT_NEAR(disk_disk_time({5, b}, {-1, 0}, 1.0), 5.0 - std::sqrt(1.0 - b * b), 1e-12);
  EXPECT_EQ(disk_disk_time({5, 1.0 + 1e-9}, {-1, 0}, 1.0), kNever);
}

TEST(DiskDiskTime, Receding) {
  EXPECT_EQ(disk_disk_time({2, 0}, {1, 0}, 1.0), kNever);
  EXPECT_EQ(disk_disk_time({2, 0}, {0, 1}, 1.0), kNever);  // sliding past
  EXPECT_EQ(disk_disk_time({1, 0}, {1e-12, 0}, 1.0), kNever);  // touching, separating
  EXPECT_EQ(disk_disk_time({0.999, 0}, {1, 0}, 1.0), kNever);  // overlapping but separating
}

TEST(DiskDiskTime, Touching) {
  EXPECT_EQ(disk_disk_time({1, 0}, {-1, 0}, 1.0), 0.0);
  EXPECT_EQ(disk_disk_time({1.0 - 1e-13, 0}, {-1, 0.3}, 1.0), 0.0);  // round-off overlap, approaching
}

TEST(DiskDiskTime, RandomAgainstBruteForce) {
  Rng rng(3);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 dr{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const Vec2 dv{rng.uniform(-2, 2), rng.uniform(-2, 2)};
    const double sigma = rng.uniform(0.5, 1.5);
    if (norm(dr) <= sigma) continue;
    const double t = disk_disk_time(dr, dv, sigma);
    if (t < kNever) {
      EXPECT_NEAR(norm(dr + t * dv), sigma, 1e-9);
      EXPECT_LT(dot(dr + t * dv, dv), 0.0);  // approaching at contact
    }
    // No contact before t (and none at all if never), sampled.
    const double tmax = std::min(t, 10.0);
    for (int s = 0; s < 200; ++s) EXPECT_GE(norm(dr + (tmax * s / 200) * dv), sigma - 1e-9);
  }
}

// ---------- quadratic crossings (walls, floor, lid, neighbour-box edges)

TEST(FirstDownwardCrossing, FreeFall) {
  EXPECT_NEAR(first_downward_crossing(1.0, 0.0, -1.0), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(first_downward_crossing(1.0, 1.0, -1.0), 1.0 + std::sqrt(3.0), 1e-14);  // up, then down
  EXPECT_NEAR(first_downward_crossing(0.0, 1.0, -1.0), 2.0, 1e-15);  // bounce return
}

TEST(FirstDownwardCrossing, Linear) {
  EXPECT_DOUBLE_EQ(first_downward_crossing(2.0, -4.0, 0.0), 0.5);
  EXPECT_EQ(first_downward_crossing(2.0, 4.0, 0.0), kNever);
  EXPECT_EQ(first_downward_crossing(2.0, 0.0, 0.0), kNever);
}

// The gravity-free predictor (engine/simulation.cpp uses it for gravity-free
// scenes) must give the very same doubles as the general one with a = ±0,
// or a gas would run differently from the same gas through the general path.
TEST(FirstDownwardCrossing, LinearCrossingIsTheZeroAccelerationCaseBitForBit) {
  EXPECT_DOUBLE_EQ(linear_crossing(2.0, -0.5), 4.0);
  EXPECT_EQ(linear_crossing(-1e-17, -1.0), 0.0);  // overlapping by round-off, moving in
  EXPECT_EQ(linear_crossing(-1e-17, 1.0), kNever);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 100000; ++k) {
    const double h0 = k % 7 == 0 ? 0.0 : u(rng) * 0.3, v = k % 11 == 0 ? -0.0 : u(rng);
    for (double a : {0.0, -0.0}) {
      const double t = first_downward_crossing(h0, v, a), l = linear_crossing(h0, v);
      ASSERT_EQ(std::memcmp(&t, &l, sizeof t), 0) << "h0 = " << h0 << ", v = " << v;
    }
  }
}


// The branch-free exit time of an interval (the gas's neighbour-box exits)
// must be the earlier of the two linear crossings, bit for bit, for every
// sign of v (±0 included) and gaps at, below and above zero.
TEST(IntervalExitTime, IsTheEarlierLinearCrossingBitForBit) {
  EXPECT_DOUBLE_EQ(interval_exit_time(1.0, 3.0, 0.5), 6.0);
  EXPECT_DOUBLE_EQ(interval_exit_time(1.0, 3.0, -0.5), 2.0);
  EXPECT_EQ(interval_exit_time(1.0, 3.0, 0.0), kNever);
  EXPECT_EQ(interval_exit_time(1.0, 3.0, -0.0), kNever);
  EXPECT_EQ(interval_exit_time(-1e-17, 3.0, -1.0), 0.0);  // past the lower end by round-off, moving out
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 100000; ++k) {
    const double lo = k % 5 == 0 ? (k % 2 ? 0.0 : -0.0) : u(rng) * 0.3, hi = k % 13 == 0 ? -1e-17 : u(rng) * 0.3;
    const double v = k % 11 == 0 ? (k % 2 ? 0.0 : -0.0) : u(rng);
    const double t = interval_exit_time(lo, hi, v), ref = std::min(linear_crossing(lo, v), linear_crossing(hi, -v));
    ASSERT_EQ(std::memcmp(&t, &ref, sizeof t), 0) << "lo = " << lo << ", hi = " << hi << ", v = " << v;
  }
}
TEST(FirstDownwardCrossing, PushedAwayNeverArrives) {
  EXPECT_EQ(first_downward_crossing(1.0, -1.0, 10.0), kNever);  // decelerated before reaching 0
  EXPECT_NEAR(first_downward_crossing(1.0, -10.0, 10.0), (10.0 - std::sqrt(80.0)) / 10.0, 1e-15);
}

TEST(FirstDownwardCrossing, TouchingOrOverlapping) {
  EXPECT_EQ(first_downward_crossing(0.0, -1.0, 0.0), 0.0);
  EXPECT_EQ(first_downward_crossing(-1e-15, 0.0, -1.0), 0.0);
  EXPECT_EQ(first_downward_crossing(-1e-15, 0.0, 1.0), kNever);
  EXPECT_EQ(first_downward_crossing(-1e-15, 1.0, 0.0), kNever);
  // Overlapping by round-off, receding slowly, gravity pulls it back before it is out: apex.
  EXPECT_NEAR(first_downward_crossing(-1e-12, 1e-8, -1.0), 1e-8, 1e-20);
}

// ---------- corners (quartic)

namespace {
double gap(Vec2 d, Vec2 v, Vec2 g, double r, double t) {
  const Vec2 p = d + t * v + (0.5 * t * t) * g;
  return norm2(p) - r * r;
}
}  // namespace

TEST(CornerTime, StraightLine) {
  EXPECT_NEAR(corner_time({0.5, 3}, {0, -1}, {0, 0}, 1.0, 10.0), 3.0 - std::sqrt(0.75), 1e-12);
}

TEST(CornerTime, FreeFallOntoCorner) {
  const double h = 3.0 - std::sqrt(0.75);
  EXPECT_NEAR(corner_time({0.5, 3}, {0, 0}, {0, -1}, 1.0, 10.0), std::sqrt(2 * h), 1e-12);
}

TEST(CornerTime, NearTangent) {
  // Falling past the corner at horizontal offset 1 - 1e-7 (hits, barely).
  const double off = 1.0 - 1e-7;
  const double yc = std::sqrt(1.0 - off * off);
  EXPECT_NEAR(corner_time({off, 3}, {0, 0}, {0, -1}, 1.0, 10.0), std::sqrt(2 * (3 - yc)), 1e-9);
  EXPECT_EQ(corner_time({1.0 + 1e-9, 3}, {0, 0}, {0, -1}, 1.0, 10.0), kNever);
  // A parabola whose apex (t = 3, centre (0, 1 - 1e-10)) sits 1e-10 inside the
  // contact circle: a fourth-order near-tangency, gap > 0 except for |t - 3| < 0.006.
  const Vec2 dip{-3, -3.5 - 1e-10};
  const double t = corner_time(dip, {1, 3}, {0, -1}, 1.0, 10.0);
  ASSERT_LT(t, kNever);
  EXPECT_NEAR(t, 3.0, 1e-2);
  EXPECT_LE(gap(dip, {1, 3}, {0, -1}, 1.0, t), 1e-12);
  // Same parabola 1e-10 outside the contact circle: misses.
  EXPECT_EQ(corner_time({-3, -3.5 + 1e-10}, {1, 3}, {0, -1}, 1.0, 10.0), kNever);
}

TEST(CornerTime, Receding) {
  EXPECT_EQ(corner_time({0.6, 0.8}, {0.6, 0.8}, {0, 0}, 1.0, 10.0), kNever);  // touching, leaving
  EXPECT_EQ(corner_time({0.5, 0.9}, {0, 1}, {0, 0}, 1.0, 10.0), kNever);
  // Leaving upwards, gravity brings it back: contact on the way down only.
  const double y0 = std::sqrt(0.75) + 0.1;
  EXPECT_NEAR(corner_time({0.5, y0}, {0, 1}, {0, -1}, 1.0, 10.0), 1.0 + std::sqrt(1.2), 1e-10);
  // Just after a bounce (touching, moving out), falling back later.
  EXPECT_NEAR(corner_time({0.6, 0.8}, {0.0, 1.0}, {0, -1}, 1.0, 10.0), 2.0, 1e-9);
}

TEST(CornerTime, TouchingApproaching) {
  EXPECT_EQ(corner_time({0.6, 0.8}, {-0.6, -0.8}, {0, 0}, 1.0, 10.0), 0.0);
}

TEST(CornerTime, WindowLimit) {
  EXPECT_EQ(corner_time({0.5, 3}, {0, -1}, {0, 0}, 1.0, 1.0), kNever);  // contact after the window
}

TEST(CornerTime, RandomAgainstDenseSampling) {
  Rng rng(11);
  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 d{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const Vec2 v{rng.uniform(-2, 2), rng.uniform(-2, 2)};
    const Vec2 g{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double r = rng.uniform(0.3, 1.0);
    if (norm(d) <= r * 1.001) continue;
    const double T = 4.0;
    const double t = corner_time(d, v, g, r, T);
    const double tmax = std::min(t, T);
    // Nothing before t.
    for (int s = 0; s < 4000; ++s) ASSERT_GT(gap(d, v, g, r, tmax * s / 4000.0), -1e-9) << k;
    if (t < kNever) {
      ++hits;
      EXPECT_NEAR(gap(d, v, g, r, t), 0.0, 1e-9);
      const Vec2 p = d + t * v + (0.5 * t * t) * g;
      EXPECT_LE(dot(p, v + t * g), 1e-9);  // approaching at contact
    }
  }
  EXPECT_GT(hits, 200);
}

// ---------- generic polynomial

TEST(FirstContactPolynomial, Quadratic) {
  const double c[3] = {1, 0, -1};
  EXPECT_NEAR(first_contact_polynomial(c, 2, 10.0), 1.0, 1e-15);
  const double up[3] = {1, 0, 1};
  EXPECT_EQ(first_contact_polynomial(up, 2, 10.0), kNever);
}

// ---------- event queue

TEST(EventQueue, MatchesSortingWithInvalidation) {
  Rng rng(5);
  const std::uint32_t n = 257;
  EventQueue q(n);
  std::vector<double> ref(n, kNever);
  for (int step = 0; step < 20000; ++step) {
    const std::uint32_t key = static_cast<std::uint32_t>(rng.below(n));
    const double t = rng.uniform() < 0.1 ? kNever : rng.uniform(0, 100);  // 10%: invalidate
    q.update(key, t);
    ref[key] = t;
    const auto it = std::min_element(ref.begin(), ref.end());
    ASSERT_EQ(q.top_time(), *it);
    if (*it < kNever) {
      ASSERT_EQ(ref[q.top_key()], *it);
    }
  }
  // Draining in order reproduces the sorted times.
  std::vector<double> sorted = ref;
  std::sort(sorted.begin(), sorted.end());
  for (double expected : sorted) {
    if (expected == kNever) break;
    ASSERT_EQ(q.top_time(), expected);
    ASSERT_EQ(ref[q.top_key()], expected);
    q.update(q.top_key(), kNever);
  }
}

// Gives every key of q a uniform time in [0, 1); returns the (time, key)
// pairs in sorted order, the order the queue must pop them in.
static std::vector<std::pair<double, std::uint32_t>> fill_uniform(EventQueue& q, Rng& rng) {
  std::vector<std::pair<double, std::uint32_t>> ev;
  for (std::uint32_t k = 0; k < q.size(); ++k) {
    const double t = rng.uniform(0, 1);
    q.update(k, t);
    ev.push_back({t, k});
  }
  std::sort(ev.begin(), ev.end());
  return ev;
}

TEST(EventQueue, PopOrderEqualsSortOrder) {
  Rng rng(9);
  const std::uint32_t n = 1000;
  EventQueue q(n);
  const auto ev = fill_uniform(q, rng);
  for (const auto& [t, k] : ev) {
    ASSERT_EQ(q.top_time(), t);
    ASSERT_EQ(q.top_key(), k);
    q.update(k, 2.0 + t);  // "pop": push far into the future
  }
}

// runner_up_key() names the second-earliest key (the engine prefetches its
// data one event ahead): checked against sorting at every pop.
TEST(EventQueue, RunnerUpIsTheSecondEarliest) {
  Rng rng(13);
  const std::uint32_t n = 3001;
  EventQueue q(n);
  const auto ev = fill_uniform(q, rng);
  for (std::size_t m = 0; m + 1 < ev.size(); ++m) {
    ASSERT_EQ(q.top_key(), ev[m].second);
    ASSERT_EQ(q.runner_up_key(), ev[m + 1].second) << "at pop " << m;
    q.update(ev[m].second, 2.0 + ev[m].first);  // "pop"
  }
  EventQueue one(1);
  one.update(0, 1.0);
  EXPECT_EQ(one.runner_up_key(), 0u);  // no second key: the top one
}

// A heap above EventQueue's prefetch threshold (2^14 keys) takes the
// sift-down path with prefetches: it must still give sorted order, under
// updates in both directions.
TEST(EventQueue, LargeHeapMatchesSortingUnderUpdates) {
  Rng rng(11);
  const std::uint32_t n = 70000;
  EventQueue q(n);
  std::vector<double> ref(n);
  for (std::uint32_t k = 0; k < n; ++k) q.update(k, ref[k] = rng.uniform(0, 100));
  for (int step = 0; step < 200000; ++step) {
    // Pop the earliest and push it later (as an executed event does), and
    // move one random key either way (as a re-prediction does).
    const std::uint32_t top = q.top_key();
    ASSERT_EQ(q.top_time(), ref[top]);
    q.update(top, ref[top] += rng.uniform(0, 50));
    const std::uint32_t k = static_cast<std::uint32_t>(rng.below(n));
    q.update(k, ref[k] = rng.uniform(0, 200));
  }
  std::vector<double> sorted = ref;
  std::sort(sorted.begin(), sorted.end());
  for (double expected : sorted) {
    ASSERT_EQ(q.top_time(), expected);
    ASSERT_EQ(ref[q.top_key()], expected);
    q.update(q.top_key(), kNever);
  }
}

// A queue driven together with a sorted reference of the same (time, key)
// pairs: `set` updates both, `check` asserts the queue's top is the
// reference's earliest.
struct QueueWithReference {
  EventQueue q;
  std::set<std::pair<double, std::uint32_t>> sorted;
  std::vector<double> ref;
  QueueWithReference(std::uint32_t n, std::uint32_t horizon_target) : q(n, horizon_target), ref(n, kNever) {}
  void set(std::uint32_t k, double t) {
    sorted.erase({ref[k], k});
    ref[k] = t;
    sorted.insert({t, k});
    q.update(k, t);
  }
  // The earliest time, after checking that the queue's top agrees with it.
  double check(int step) const {
    const double t = sorted.begin()->first;
    EXPECT_EQ(q.top_time(), t) << "step " << step;
    EXPECT_EQ(ref[q.top_key()], t) << "step " << step;
    return t;
  }
};

// Horizon mode (from 512 disks on): only the near future in the heap, later
// times in a ring of buckets and an overflow list. Driven like the engine
// (pop the earliest and push it later, move other keys either way, some to
// +inf) with a tiny target, so that buckets, the overflow, jumps over empty
// buckets and re-tuning of the width all happen; the top must be the
// earliest of a sorted reference after every step.
TEST(EventQueue, HorizonModeMatchesSortingUnderUpdates) {
  Rng rng(17);
  const std::uint32_t n = 3000;
  QueueWithReference w(n, 8);
  const EventQueue& q = w.q;
  for (std::uint32_t k = 0; k < n; ++k) w.set(k, rng.uniform(0, 1));
  double now = 0, scale = 1;
  for (int step = 0; step < 300000; ++step) {
    if (step == 100000) scale = 0.01;  // events 100x denser: the width must re-tune
    if (step == 200000) scale = 5.0;   // and sparser again
    const double t = w.check(step);
    if (::testing::Test::HasFailure()) return;
    ASSERT_GE(t, now);
    now = t;
    const std::uint32_t top = q.top_key();
    // The popped key: usually soon, sometimes far beyond the ring, sometimes never.
    const double u = rng.uniform();
    w.set(top, u < 0.02 ? kNever : now + scale * (u < 0.05 ? 50.0 * rng.uniform() : rng.uniform()));
    const auto other = static_cast<std::uint32_t>(rng.below(n));
    if (w.ref[other] < kNever || rng.uniform() < 0.5) w.set(other, now + scale * rng.uniform(0, 2));
    if (step % 1000 == 0) w.set(static_cast<std::uint32_t>(rng.below(n)), now);  // a tie with the top
  }
  EXPECT_TRUE(q.horizon_mode());
  EXPECT_GE(q.retunes(), 2u);
  // Draining in order reproduces the sorted times, then only +inf is left.
  for (const auto& [t, k] : std::vector<std::pair<double, std::uint32_t>>(w.sorted.begin(), w.sorted.end())) {
    if (t == kNever) break;
    ASSERT_EQ(q.top_time(), t);
    ASSERT_EQ(w.ref[q.top_key()], t);
    w.q.update(q.top_key(), kNever);
  }
  EXPECT_EQ(q.top_time(), kNever);
}

// A burst of updates (many keys re-timed per event, as while a hopper fills
// from rest) leaves superseded entries in the buckets and grows the chunk
// pool; once the burst is over and its buckets are drained, the queue must
// give the idle chunks back, and keep the exact order throughout.
TEST(EventQueue, HorizonModeReleasesTheChunksOfABurst) {
  Rng rng(23);
  const std::uint32_t n = 2000;
  QueueWithReference w(n, 32);
  const EventQueue& q = w.q;
  for (int pass = 0; pass < 2; ++pass)  // 2 N updates: calibrated
    for (std::uint32_t k = 0; k < n; ++k) w.set(k, rng.uniform(0, 1));
  ASSERT_TRUE(q.horizon_mode());
  const std::size_t calm = q.bytes();
  std::size_t peak = 0;
  for (int step = 0; step < 120000; ++step) {
    const bool burst = step < 20000;
    const double now = w.check(step);
    if (::testing::Test::HasFailure()) return;
    w.set(q.top_key(), now + rng.uniform(0, 2));
    for (int m = 0; m < (burst ? 40 : 1); ++m)
      w.set(static_cast<std::uint32_t>(rng.below(n)), now + rng.uniform(0, 2));
    if (burst) peak = std::max(peak, q.bytes());
  }
  // The burst's stale entries, ~20 per key, took 1.7 MB; the calm flow after
  // it needs ~0.3 MB (a chunk for each of the ~1/4 of the buckets in use).
  EXPECT_GT(peak, calm + 1'000'000u);
  EXPECT_GE(q.releases(), 1u);
  EXPECT_LT(q.bytes(), peak / 4) << "peak " << peak << " calm " << calm;
}

// Too few keys to calibrate buckets on (fewer than twice the target): the
// queue stays a plain heap and still sorts.
TEST(EventQueue, HorizonModeFallsBackToAPlainHeapForFewKeys) {
  Rng rng(19);
  EventQueue q(100, 64);
  const auto ev = fill_uniform(q, rng);
  for (std::uint32_t k = 0; k < 100; ++k) q.update(k, ev[k].first);  // 2 N updates
  EXPECT_FALSE(q.horizon_mode());
  std::vector<double> t;
  for (const auto& e : ev) t.push_back(e.first);
  std::sort(t.begin(), t.end());
  for (double expected : t) {
    ASSERT_EQ(q.top_time(), expected);
    q.update(q.top_key(), kNever);
  }
}

// Small blocks start on a cache line, blocks from 512 KiB on a 2 MiB (huge
// page) boundary; contents survive growing across that size.
TEST(AlignedAllocator, CacheLinesForSmallBlocksHugePagesForLarge) {
  std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>> v(16);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % 64, 0u);
  for (std::uint32_t k = 0; k < v.size(); ++k) v[k] = 3 * k + 1;
  v.resize(kHugeFrom / sizeof(std::uint32_t) + 7);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePage, 0u);
  for (std::uint32_t k = 0; k < 16; ++k) ASSERT_EQ(v[k], 3 * k + 1);
  v.back() = 42;  // the whole block is usable
  v.resize(8);
  v.shrink_to_fit();  // back to a small block
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % 64, 0u);
  for (std::uint32_t k = 0; k < 8; ++k) ASSERT_EQ(v[k], 3 * k + 1);
}

// ---------- collision rules

TEST(CollisionRules, DiskDiskConservesMomentumAndScalesNormalPart) {
  Rng rng(2);
  const ContactLaw law{0.8, 1e-3, 1.0, 0.0};
  for (int k = 0; k < 1000; ++k) {
    const double mi = rng.uniform(0.5, 2), mj = rng.uniform(0.5, 2);
    const double a = rng.uniform(0, 2 * M_PI);
    const Vec2 n{std::cos(a), std::sin(a)};
    const Vec2 dr = rng.uniform(0.5, 2) * n;  // the rule takes the centre line of any length
    Vec2 vi{rng.uniform(-1, 1), rng.uniform(-1, 1)}, vj{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double vn = dot(vj - vi, n);
    if (vn >= 0) continue;
    const Vec2 p0 = mi * vi + mj * vj;
    const double vt = cross(n, vj - vi);
    Vec2 ai = vi, aj = vj;
    const PairImpulse imp = collide_disks(ai, aj, mi, mj, dr, law);
    const Vec2 p1 = mi * ai + mj * aj;
    EXPECT_NEAR(p1.x, p0.x, 1e-14);
    EXPECT_NEAR(p1.y, p0.y, 1e-14);
    const double e = -vn < law.u_cut ? 1.0 : law.restitution;
    EXPECT_NEAR(dot(aj - ai, n), -e * vn, 1e-14);
    EXPECT_NEAR(cross(n, aj - ai), vt, 1e-14);  // tangential part untouched
    // The impulse on j, along * dr, is j's momentum change.
    EXPECT_NEAR(imp.along * dr.x, mj * (aj.x - vj.x), 1e-14);
    EXPECT_NEAR(imp.along * dr.y, mj * (aj.y - vj.y), 1e-14);
  }
}

TEST(CollisionRules, DiskDiskDoesNotDependOnTheLengthOfTheCentreLine) {
  const ContactLaw law{0.7, 1e-3, 1.0, 0.0};
  const Vec2 vi0{0.3, -0.2}, vj0{-0.9, 0.4};
  const Vec2 n{0.6, 0.8};
  Vec2 ai = vi0, aj = vj0, bi = vi0, bj = vj0;
  collide_disks(ai, aj, 1.0, 2.5, n, law);
  collide_disks(bi, bj, 1.0, 2.5, 1.7 * n, law);
  EXPECT_NEAR(ai.x, bi.x, 1e-15);
  EXPECT_NEAR(ai.y, bi.y, 1e-15);
  EXPECT_NEAR(aj.x, bj.x, 1e-15);
  EXPECT_NEAR(aj.y, bj.y, 1e-15);
  // Known answer: vn = (vj - vi).n = -0.24, impulse (1 + e) 0.24 mi mj / (mi + mj) along n.
  const double J = 1.7 * 0.24 * 2.5 / 3.5;
  EXPECT_NEAR(aj.x, vj0.x + J / 2.5 * n.x, 1e-15);
  EXPECT_NEAR(ai.y, vi0.y - J * n.y, 1e-15);
}

TEST(CollisionRules, UcutMakesSlowCollisionsElastic) {
  const ContactLaw law{0.5, 1e-3, 1.0, 0.0};
  Vec2 vi{0, 0}, vj{-5e-4, 0.3};
  const PairImpulse p = collide_disks(vi, vj, 1.0, 1.0, {3, 0}, law);
  EXPECT_TRUE(p.elastic);
  EXPECT_NEAR(vj.x - vi.x, 5e-4, 1e-18);
  EXPECT_EQ(vj.y, 0.3);
  Vec2 wi{0, 0}, wj{-2e-3, 0};
  EXPECT_FALSE(collide_disks(wi, wj, 1.0, 1.0, {0.5, 0}, law).elastic);
  EXPECT_NEAR(wj.x - wi.x, 1e-3, 1e-18);  // 0.5 * 2e-3
}

TEST(CollisionRules, RecedingPairUntouched) {
  Vec2 vi{0, 0}, vj{1, 0};
  const PairImpulse p = collide_disks(vi, vj, 1.0, 1.0, {1, 0}, {0.8, 1e-3, 1.0, 0.0});
  EXPECT_EQ(p.along, 0.0);
  EXPECT_EQ(vj.x, 1.0);
}

TEST(CollisionRules, WallNormalAndTangential) {
  const ContactLaw law{0.8, 1e-3, 0.5, 0.0};
  Vec2 v{1, -2};
  collide_wall(v, {0, 1}, law);
  EXPECT_DOUBLE_EQ(v.x, 0.5);  // tangential * mu_wall
  EXPECT_DOUBLE_EQ(v.y, 1.6);  // normal * e_w
  Vec2 slow{1, -5e-4};
  collide_wall(slow, {0, 1}, law);
  EXPECT_DOUBLE_EQ(slow.x, 0.5);   // tangential rule applies below u_cut too
  EXPECT_DOUBLE_EQ(slow.y, 5e-4);  // normal part elastic below u_cut
  Vec2 side{-3, 2};
  collide_wall(side, {1, 0}, law);
  EXPECT_DOUBLE_EQ(side.x, 2.4);
  EXPECT_DOUBLE_EQ(side.y, 1.0);
}

TEST(CollisionRules, WallMinimumBounce) {
  const ContactLaw law{0.8, 1e-3, 0.5, 1e-4};
  Vec2 v{0, -1e-9};
  collide_wall(v, {0, 1}, law);
  EXPECT_DOUBLE_EQ(v.y, 1e-4);
}

TEST(Rng, UniformRangeAndMoments) {
  Rng rng(1);
  double s = 0, s2 = 0, z2 = 0, z4 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
    s2 += u * u;
    const double z = rng.normal();
    z2 += z * z;
    z4 += z * z * z * z;
  }
  EXPECT_NEAR(s / n, 0.5, 0.005);
  EXPECT_NEAR(s2 / n, 1.0 / 3.0, 0.005);
  EXPECT_NEAR(z2 / n, 1.0, 0.01);
  EXPECT_NEAR(z4 / n, 3.0, 0.06);
}
