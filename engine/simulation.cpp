// engine::Simulation — how one step flows:
//   1. pop the earliest (time, key) from the EventQueue; key = disk id, or
//      the frame-tick key N;
//   2. a disk's event names what it hits (another disk, a wall, a corner,
//      the outlet, the edge of its neighbour box, or a pending re-insertion); a disk–disk
//      event carries the partner's event counter at prediction time — if the
//      partner has changed since (counter bumped), the event is stale: the
//      disk is re-predicted and nothing else happens (lazy invalidation);
//   3. otherwise the positions of the disks involved are evaluated at the
//      event time, the collision rule applied, counters bumped, and only those disks
//      re-predicted (one scheduled event per disk: its earliest). The only
//      disk–disk candidates are a disk's neighbour list
//      (engine/neighbour_lists.h); leaving its neighbour box rebuilds that list.
//      A contact later than the partner's own scheduled event is not
//      scheduled: the partner's event, whatever it is, ends in a re-prediction
//      of the partner, which scans the pair then (lists are symmetric);
//      scheduling it now would only make a stale event;
//   4. a frame tick closes the window [t, t + tau]: the Frame is filled and
//      handed to the sink, and the snapshot for the next window is taken.
// Time: trajectories are stored relative to a reference time t_ref that is
// moved to "now" at every frame tick (and at least every time unit), so the
// extrapolation interval s = t - t_ref stays <= max(tau, 1) and positions keep
// full double precision. Event times are absolute doubles: over 1000 time
// units their resolution is ulp(1000) = 1.1e-13, a position error of ~1e-13
// at unit speed, far below any physical scale, and it does not accumulate.
#include "engine/simulation.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "engine/aligned_allocator.h"
#include "engine/boundary.h"
#include "engine/cell_grid.h"
#include "engine/collision_rules.h"
#include "engine/event.h"
#include "engine/event_queue.h"
#include "engine/frame_accumulator.h"
#include "engine/initial_state.h"
#include "engine/neighbour_lists.h"
#include "engine/predictors.h"
#include "engine/rng.h"
#include "engine/watchdog.h"
#include "scene/scene_check.h"

namespace hopperflow::engine {

namespace {

// Hot per-disk state: one 64-byte cache line, which also holds the disk's
// scheduled event and its time, so popping an event and starting on it reads
// one line (the mass is computed from the radius, not stored), and a
// partner's prediction reads the time from the line it loads anyway (the
// grid cell lives in NeighbourBox to make room).
// The free-flight trajectory is stored as position and velocity extrapolated
// to the common reference time t_ref:
//   r(t) = (x, y) + (vx, vy) s + g s^2 / 2,   v(t) = (vx, vy) + g s,   s = t - t_ref,
// so a disk–disk prediction needs no per-partner time and gravity cancels
// exactly. t_ref is moved up to "now" at every frame tick (re-basing), so s
// stays small and no precision is lost over long runs.
// While waiting for re-insertion (cell = -1) x, y, vx, vy hold the parked
// position and the exit velocity as plain values.
struct alignas(64) Disk {
  double x, y, vx, vy;
  double r;               // the mass is mass_of(r), computed, not stored
  double time;            // when the scheduled event happens (the EventQueue's time for this disk)
  std::uint32_t counter;  // bumped whenever the trajectory jumps (collision, re-insertion)
  Event event;            // the disk's scheduled event
};
static_assert(sizeof(Disk) == 64);

// A disk's neighbour box: the square of half-width h around the position it
// had when its neighbour list was built. The disk stays inside until its
// box-exit event, which rebuilds the list around the new position. `near`
// says which walls and opening corners a disk inside the box can reach (NearBits).
struct NeighbourBox {
  double cx, cy;
  double r;  // the disk's radius, copied here so a list rebuild reads one record per candidate
  std::int32_t cell;  // grid cell of the box centre; -1 while waiting for re-insertion
  std::uint8_t near;
};
static_assert(sizeof(NeighbourBox) == 32);
enum BoxSide : std::uint8_t { kXLo, kXHi, kYLo, kYHi };

// The cells a disk in a given cell can touch, as offsets from its cell
// (own cell first), with the periodic image shift (in box lengths) to add to
// positions read from each. Cells share one of 16 stencils by which edges
// of the grid they lie on: a table per cell misses the cache at large N,
// computing the cells at every rebuild costs more at small N.
struct CellStencil {
  std::int32_t delta[9];
  std::int8_t sx[9], sy[9];  // image shift in periods: -1, 0, +1
  std::int8_t n = 0;
};
static_assert(sizeof(CellStencil) <= 64);

constexpr std::uint32_t kNoDisk = 0xFFFFFFFFu;

// Normal relative speeds below this fraction of the disks' speeds are
// round-off (doubles carry ~1e-16): treated as grazing, not as a collision.
constexpr double kGrazingSpeed = 1e-12;
// From this many disks on (~11 MB of disk records, boxes and lists, beyond a
// typical L3) the next event's data is prefetched a whole event ahead; below,
// where everything is cached, the prefetches only cost.
constexpr std::uint32_t kPipelineFrom = 1u << 16;
// How many keys the event queue keeps in its heap (EventQueue's horizon
// mode; 0: a plain heap of all N keys). Below ~500 disks the whole heap is
// in L1 and a plain heap is fastest; above, a small heap with the rest in
// time buckets saves the root's sift-down levels and their data-random
// branches (docs/performance.md has the measurements).
constexpr std::uint32_t kSmallHorizonFrom = 512, kSmallHorizonTarget = 32;
constexpr std::uint32_t kLargeHorizonFrom = 1u << 13, kLargeHorizonTarget = 1024;
constexpr std::uint32_t horizon_target(std::size_t n) {
  return n >= kLargeHorizonFrom ? kLargeHorizonTarget : (n >= kSmallHorizonFrom ? kSmallHorizonTarget : 0);
}
constexpr double kRebaseInterval = 1.0;  // longest s = t - t_ref between re-basings
constexpr double kReinsertRetry = 0.01;  // time until a blocked re-insertion is retried
constexpr int kReinsertAttempts = 100;
struct StormEvent {
  std::uint32_t key, partner;
  Kind kind;
  std::uint8_t aux;
};

}  // namespace

class SimulationImpl {
 public:
  explicit SimulationImpl(const SceneDesc& scene);
  RunStats run(double t_end, const Simulation::FrameSink& sink, const std::atomic<bool>* stop,
               const Simulation::ProgressSink& progress) {
    // The event loop compiled twice, so that cached systems run a loop
    // without the prefetch code at all (its code layout alone slowed them).
    return pipeline_prefetch_ ? run_loop<true>(t_end, sink, stop, progress) : run_loop<false>(t_end, sink, stop, progress);
  }
  template <bool kPipeline>
  RunStats run_loop(double t_end, const Simulation::FrameSink& sink, const std::atomic<bool>* stop,
                    const Simulation::ProgressSink& progress);
  double max_overlap() const;
  std::string describe_storm(const std::vector<StormEvent>& log) const;
  Diagnostics diagnostics() const;
  std::size_t bytes() const;
  WorkCounters work() const { return {collisions_, events_done_, stale_, box_exits_, predictions_}; }
  void set_state(const std::vector<Vec2>& position, const std::vector<Vec2>& velocity);
  // Checkpoints (core/checkpoint.h): the state at a frame tick (s_ = 0), and
  // a run continued from one.
  EngineState capture() const;
  void restore(const EngineState& st);
  Simulation::CheckpointSink checkpoint_sink_;

  SceneDesc scene_;
  std::vector<double> radius_;
  std::vector<int> species_;
  double now_ = 0.0;
  double t_ref_ = 0.0, s_ = 0.0;  // reference time of the stored trajectories, s_ = now_ - t_ref_

 private:
  // A disk's mass from its radius: disk_mass (mass ∝ d^2) with d = 2 r, the
  // very operations of the scene's definition, so the same double.
  double mass_of(double r) const { return disk_mass(scene_, 2.0 * r); }
  bool waiting(std::size_t i) const { return boxes_[i].cell < 0; }  // removed at the outlet, not yet re-inserted
  // A disk's event time goes into the queue and into its record, where a
  // partner's prediction reads it without another cache line.
  void schedule(std::uint32_t i, double t) {
    disks_[i].time = t;
    queue_.update(i, t);
  }
  // Adds an active disk's kinetic and potential (gravity) energy at position p, velocity v.
  void add_energies(const Disk& d, Vec2 p, Vec2 v, double& ke, double& pe) const {
    const double m = mass_of(d.r);
    ke += 0.5 * m * norm2(v);
    pe -= m * (gx() * p.x + gy() * p.y);
  }

  // --- trajectories
  double gx() const { return scene_.gravity.x; }
  double gy() const { return scene_.gravity.y; }
  // Position and velocity of an active disk now.
  Vec2 pos(const Disk& d) const { return {d.x + (d.vx + 0.5 * gx() * s_) * s_, d.y + (d.vy + 0.5 * gy() * s_) * s_}; }
  Vec2 vel(const Disk& d) const { return {d.vx + gx() * s_, d.vy + gy() * s_}; }
  // Sets the trajectory through position p with velocity v now.
  void set_motion(Disk& d, Vec2 p, Vec2 v) const {
    d.vx = v.x - gx() * s_;
    d.vy = v.y - gy() * s_;
    d.x = p.x - (d.vx + 0.5 * gx() * s_) * s_;
    d.y = p.y - (d.vy + 0.5 * gy() * s_) * s_;
  }
  void set_now(double t) {
    now_ = t;
    s_ = now_ - t_ref_;
  }
  void rebase();
  Vec2 min_image(Vec2 d) const { return boundary_.min_image(d); }

  // Calls f(j, disk j, image shift) for every disk in the 3 x 3 cells around `cell`.
  template <class F>
  void for_each_neighbour(int cell, F&& f) const {
    const CellStencil& st = stencil(cell);
    for (int q = 0; q < st.n; ++q) {
      const int c = cell + st.delta[q];
      const std::uint32_t* members = grid_.begin(c);
      for (std::uint32_t k = 0; k < grid_.count(c); ++k)
        f(members[k], disks_[members[k]], Vec2{shift_x_[st.sx[q] + 1], shift_y_[st.sy[q] + 1]});
    }
  }

  // --- events
  // Schedules disk i's earliest event. `exclude` (a disk id) is left out of
  // the disk–disk candidates: see do_disk_disk's round-off case.
  void predict(std::uint32_t i, std::uint32_t exclude = kNoDisk) {
    switch (shape_) {
      case Shape::PeriodicGas: predict_as<false, false, true>(i, exclude); break;
      case Shape::Container: predict_as<true, true, false>(i, exclude); break;
      default: predict_as<true, true, true>(i, exclude); break;
    }
  }
  // predict() compiled for one kind of scene: kGravity false drops every
  // gravity term (exactly zero anyway), kWalls false every wall, floor, lid
  // and corner test, kImages false the periodic image shift of partners
  // (exactly zero anyway). The arithmetic left is the same, so every
  // instantiation gives the same event times as the general one.
  template <bool kGravity, bool kWalls, bool kImages>
  void predict_as(std::uint32_t i, std::uint32_t exclude);
  void schedule_tick();
  void make_stencils();  // stencils_ and stencil_of_ for grid_
  void do_disk_disk(std::uint32_t i, std::uint32_t j);
  void predict_after_grazing(std::uint32_t i, std::uint32_t j);
  void do_box_exit(std::uint32_t i);
  // Centres i's neighbour box on its position now (wrapping a periodic
  // trajectory into the box), files it in the grid and links it with every
  // disk whose box is within reach (both lists; NeighbourLists::relink
  // leaves the partners that stay alone).
  void rebuild(std::uint32_t i);
  void place_box(std::uint32_t i);
  const CellStencil& stencil(int cell) const { return stencils_[stencil_of_[cell]]; }
  // Every disk whose box comes within reach of i's, as list entries
  // (NeighbourLists::entry) in fresh_[0, n); returns n.
  std::uint32_t collect_box_neighbours(std::uint32_t i);
  void relink_all();  // every box placed afresh, every list built from scratch
  // At a checkpoint: cell grid, boxes, lists and event queue made afresh from
  // the disks' state alone, as a run continued from the checkpoint makes them.
  void restart_calendar();
  void do_wall(std::uint32_t i, std::uint8_t wall);
  void do_corner(std::uint32_t i, std::uint8_t corner);
  void do_outlet(std::uint32_t i);
  void try_reinsert(std::uint32_t i);
  Vec2 reinsertion_velocity(std::uint32_t i);

  // --- frames
  Diagnostics counters() const;  // the cumulative counters, energies zero
  void start_window();

  enum class Shape : std::uint8_t { General, PeriodicGas, Container };
  Shape shape_ = Shape::General;  // which predict_as instantiation fits the scene
  Boundary boundary_;             // walls, base, outlet, corners, lid, periodic directions
  double h_ = 0, reach_margin_ = 0;  // neighbour-box half-width; slack on every reach test
  ContactLaw disk_law_;
  std::int64_t total_frames_;
  std::int64_t checkpoint_frames_ = 0;  // frames between checkpoints (0: none)
  double cell_min_ = 0;  // the cell grid's smallest cell side

  std::vector<Disk, AlignedAllocator<Disk>> disks_;
  EventQueue queue_;
  std::uint32_t tick_key_;
  bool pipeline_prefetch_ = false;  // N >= kPipelineFrom
  void prefetch_ahead(std::uint32_t key) const;
  CellGrid grid_;  // of neighbour-box centres (cells >= dmax + 2h: pairs that can meet are in 3 x 3 cells)
  CellStencil stencils_[16];             // by edge bits: 1 first column, 2 last column, 4 first row, 8 last row
  std::vector<std::uint8_t> stencil_of_;  // per cell
  std::vector<NeighbourBox, AlignedAllocator<NeighbourBox>> boxes_;  // 64-byte aligned: a box never straddles two cache lines
  NeighbourLists lists_;
  std::vector<std::uint32_t> fresh_;  // rebuild's new list, reused
  double shift_x_[3], shift_y_[3];  // image shift of -1, 0, +1 periods
  double image_x_[9], image_y_[9];  // image shift by NeighbourLists::code
  Rng rng_;

  // cumulative counters
  std::uint64_t predictions_ = 0, box_exits_ = 0;
  std::uint64_t events_done_ = 0, stale_ = 0, collisions_ = 0, wall_collisions_ = 0, exits_ = 0,
                reflections_ = 0, reinsertions_ = 0;

  FrameAccumulator frames_;  // the current window

  // The watchdog's yardstick: v / d, v the fastest speed the scene's energy
  // supplies (its kinetic energy now plus a fall across the box), d the
  // smallest diameter. Set when the state is made or replaced.
  double natural_rate_ = 0.0;
  double natural_rate() const;
};

SimulationImpl::SimulationImpl(const SceneDesc& scene)
    : scene_(scene), rng_(scene.seed) {
  const SceneDesc& s = scene_;
  // The parser's rules, less those a scene built in code may break on purpose.
  scene::validate(s, {}, scene::Rules::Runnable);
  const bool gravity = s.gravity.x != 0.0 || s.gravity.y != 0.0;
  if (!gravity && s.periodic_x && s.periodic_y) shape_ = Shape::PeriodicGas;
  else if (!s.periodic_x && !s.periodic_y) shape_ = Shape::Container;
  total_frames_ = static_cast<std::int64_t>(std::floor(s.duration / s.tau + 1e-9));
  checkpoint_frames_ = checkpoint_frames(s);

  double dmax = 0, dmin = 1e300;
  for (const auto& sp : s.species) {
    dmax = std::max(dmax, sp.diameter);
    dmin = std::min(dmin, sp.diameter);
  }

  disk_law_ = {s.restitution, s.u_cut, 1.0, 0.0};

  Rng& rng = rng_;
  InitialState init = make_initial_state(s, rng);
  const std::size_t n = init.position.size();
  species_ = init.species;
  radius_.resize(n);
  for (std::size_t i = 0; i < n; ++i) radius_[i] = 0.5 * s.species[species_[i]].diameter;

  // The neighbour-box half-width h, from run.neighbour_box (smallest
  // diameters, default 0.25). Smaller boxes mean shorter lists but more
  // frequent rebuilds; the best width depends on the state (docs/performance.md).
  h_ = s.neighbour_box * dmin;
  reach_margin_ = 1e-9 * dmax;
  const double width = s.width, height = s.height;
  cell_min_ = dmax + 2.0 * h_ + 2.0 * reach_margin_;
  grid_ = CellGrid(width, height, cell_min_, s.periodic_x, s.periodic_y, n);
  shift_x_[0] = -width, shift_x_[1] = 0.0, shift_x_[2] = width;
  shift_y_[0] = -height, shift_y_[1] = 0.0, shift_y_[2] = height;
  for (int sx = -1; sx <= 1; ++sx)
    for (int sy = -1; sy <= 1; ++sy) {
      image_x_[NeighbourLists::code(sx, sy)] = sx * width;
      image_y_[NeighbourLists::code(sx, sy)] = sy * height;
    }
  make_stencils();
  boundary_ = Boundary(s);

  disks_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Disk& d = disks_[i];
    d.x = init.position[i].x;
    d.y = init.position[i].y;
    d.vx = init.velocity[i].x;
    d.vy = init.velocity[i].y;
    d.r = radius_[i];
    d.counter = 0;
    d.time = kNever;
  }
  boxes_.assign(n, NeighbourBox{0, 0, 0, -1, 0});
  for (std::size_t i = 0; i < n; ++i) boxes_[i].r = radius_[i];
  lists_ = NeighbourLists(n);
  relink_all();
  tick_key_ = static_cast<std::uint32_t>(n);
  pipeline_prefetch_ = n >= kPipelineFrom;
  // From 512 disks on only the near future is kept in the heap (event_queue.h).
  queue_.reset(static_cast<std::uint32_t>(n) + 1, horizon_target(n));
  for (std::uint32_t i = 0; i < n; ++i) predict(i);

  frames_ = FrameAccumulator(s);
  start_window();
  schedule_tick();
  natural_rate_ = natural_rate();
}

double SimulationImpl::natural_rate() const {
  double ke = 0, pe = 0, mass = 0, dmin = kNever;
  for (std::size_t i = 0; i < disks_.size(); ++i) {
    const Disk& d = disks_[i];
    dmin = std::min(dmin, 2.0 * d.r);
    if (waiting(i)) continue;
    add_energies(d, pos(d), vel(d), ke, pe);
    mass += mass_of(d.r);
  }
  if (!(mass > 0) || !(dmin < kNever)) return 0.0;
  const double v2 = 2.0 * ke / mass + 2.0 * (std::abs(gx()) * scene_.width + std::abs(gy()) * scene_.height);
  return std::sqrt(v2) / dmin;
}

void SimulationImpl::make_stencils() {
  const int nx = grid_.nx(), ny = grid_.ny();
  // Own cell first: the likeliest partner sets a tight bound early, so the
  // sqrt of most later candidates is skipped.
  static constexpr int kOrder[9][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
  // One axis: the cell offset and image shift of neighbour o (-1, 0, +1) of
  // a cell on the low / high edge (both on a one-cell axis); false if o is
  // beyond a wall. A periodic axis has at least 3 cells.
  auto step = [](int o, bool low, bool high, bool periodic, int cells, int stride, int& delta, std::int8_t& shift) {
    shift = 0;
    delta = o * stride;
    if ((o < 0 && low) || (o > 0 && high)) {
      if (!periodic) return false;
      shift = static_cast<std::int8_t>(o);
      delta = -o * (cells - 1) * stride;
    }
    return true;
  };
  for (int edges = 0; edges < 16; ++edges) {
    CellStencil& st = stencils_[edges];
    for (const auto& [ox, oy] : kOrder) {
      int dx = 0, dy = 0;
      std::int8_t sx = 0, sy = 0;
      if (!step(ox, edges & 1, edges & 2, scene_.periodic_x, nx, 1, dx, sx) ||
          !step(oy, edges & 4, edges & 8, scene_.periodic_y, ny, nx, dy, sy))
        continue;
      st.delta[st.n] = dx + dy;
      st.sx[st.n] = sx;
      st.sy[st.n] = sy;
      ++st.n;
    }
  }
  stencil_of_.resize(grid_.cells());
  for (int c = 0; c < grid_.cells(); ++c) {
    const int ix = grid_.ix(c), iy = grid_.iy(c);
    stencil_of_[c] = static_cast<std::uint8_t>((ix == 0) | (ix == nx - 1) << 1 | (iy == 0) << 2 | (iy == ny - 1) << 3);
  }
}

void SimulationImpl::schedule_tick() {
  const double t = frames_.index() < total_frames_ ? (frames_.index() + 1) * scene_.tau : kNever;
  queue_.update(tick_key_, t);
}

template <bool kGravity, bool kWalls, bool kImages>
void SimulationImpl::predict_as(std::uint32_t i, std::uint32_t exclude) {
  ++predictions_;
  const Disk& d = disks_[i];
  const Vec2 p = kGravity ? pos(d) : Vec2{d.x + d.vx * s_, d.y + d.vy * s_};
  const Vec2 v = kGravity ? vel(d) : Vec2{d.vx, d.vy};
  double best = kNever;
  Event ev;
  auto consider = [&](double t, Kind kind, std::uint8_t aux) {
    if (t < best) {
      best = t;
      ev.kind = kind;
      ev.aux = aux;
    }
  };
  const NeighbourBox& box = boxes_[i];

  // Leaving the neighbour box (quadratic in time under gravity).
  [[maybe_unused]] const Vec2 g{gx(), gy()};
  if constexpr (kGravity) {
    consider(first_downward_crossing(p.x - (box.cx - h_), v.x, g.x), Kind::BoxExit, kXLo);
    consider(first_downward_crossing((box.cx + h_) - p.x, -v.x, -g.x), Kind::BoxExit, kXHi);
    consider(first_downward_crossing(p.y - (box.cy - h_), v.y, g.y), Kind::BoxExit, kYLo);
    consider(first_downward_crossing((box.cy + h_) - p.y, -v.y, -g.y), Kind::BoxExit, kYHi);
  } else {
    // Branch-free: which side comes first is data-random.
    const double tx = interval_exit_time(p.x - (box.cx - h_), (box.cx + h_) - p.x, v.x);
    const double ty = interval_exit_time(p.y - (box.cy - h_), (box.cy + h_) - p.y, v.y);
    const bool y_first = ty < tx;  // a tie goes to x, as consider() in this order would
    best = y_first ? ty : tx;
    ev.aux = y_first ? (v.y < 0.0 ? kYLo : kYHi) : (v.x < 0.0 ? kXLo : kXHi);
    ev.kind = best < kNever ? Kind::BoxExit : Kind::None;
  }

  // Walls, floor, outlet and lid: only those a disk inside its box can reach.
  if constexpr (kWalls) boundary_.predict_walls(p, v, g, d.r, box.near, best, consider);

  // Disk–disk: the neighbour list, each entry with its periodic image.
  // Equal accelerations cancel: relative motion is a straight line, computed
  // from the reference-time trajectories without any gravity term.
  // Locals so the compiler need not reload members after every store.
  const double s = s_, now = now_, dr_i = d.r, dvx_i = d.vx, dvy_i = d.vy;
  const double rx = d.x + d.vx * s, ry = d.y + d.vy * s;
  const Disk* disks = disks_.data();
  const std::uint32_t* list = lists_.begin(i);
  const std::uint32_t count = lists_.count(i);
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint32_t e = list[k];
    const std::uint32_t j = NeighbourLists::id(e);
    const std::uint32_t img = NeighbourLists::image(e);
    const Disk& o = disks[j];
    const double dvx = o.vx - dvx_i, dvy = o.vy - dvy_i;
    const double drx = o.x + o.vx * s + ((kImages ? image_x_[img] : 0.0) - rx);
    const double dry = o.y + o.vy * s + ((kImages ? image_y_[img] : 0.0) - ry);
    const double b = drx * dvx + dry * dvy;
    const double sigma = dr_i + o.r;
    const double c2 = drx * drx + dry * dry - sigma * sigma;
    // A contact after the partner's own next event is left to the partner:
    // every event ends in a re-prediction of its disk (or takes the disk out
    // of all lists), which scans this pair again (lists are symmetric), so
    // scheduling it here would only make a stale event (fewer stale pops); the
    // tighter bound also prunes more candidates before the square root.
    const double bound = std::min(best, o.time - now);
    // Skip receding pairs and (the contact time being at least c2 / (-2 b))
    // pairs that cannot beat the bound. One combined test: it
    // is "skip" for most candidates, so the branch predicts well.
    if ((b >= 0.0) | (c2 > bound * (-2.0 * b)) | (j == exclude)) continue;
    const double t = disk_disk_time({drx, dry}, {dvx, dvy}, sigma);
    if (t < bound) {
      best = t;
      ev.kind = Kind::Disk;
      ev.partner = j;
      ev.partner_counter = o.counter;
    }
  }

  // Opening corners: quartic, only on the window up to the earliest event so far.
  if constexpr (kWalls) boundary_.predict_corners(p, v, g, d.r, box.near, best, consider);

  disks_[i].event = ev;
  schedule(i, best < kNever ? now_ + best : kNever);
}

void SimulationImpl::place_box(std::uint32_t i) {
  Disk& d = disks_[i];
  Vec2 p = pos(d);
  // Keep the stored trajectory in the period of its box centre, so image
  // codes (fixed when the lists are built) stay right until the next rebuild.
  // The centre is the shifted position itself, never wrapped again: -1e-17 + L
  // rounds to L, and wrapping that to 0 would put the centre a period away
  // from the disk; the largest double below L is within an ulp of it instead.
  auto into_period = [](double& stored, double& now, double length) {
    if (now >= 0 && now < length) return;
    const double shift = now < 0 ? length : -length;
    stored += shift;
    now = std::min(now + shift, std::nextafter(length, 0.0));
  };
  if (scene_.periodic_x) into_period(d.x, p.x, scene_.width);
  if (scene_.periodic_y) into_period(d.y, p.y, scene_.height);
  NeighbourBox& box = boxes_[i];
  box.cx = p.x;
  box.cy = p.y;
  box.near = boundary_.near(p, h_, d.r + reach_margin_);
  const int cell = grid_.cell_of(p.x, p.y);
  if (cell != box.cell) {
    if (box.cell >= 0) grid_.remove(i, box.cell);
    grid_.insert(i, cell);
    box.cell = cell;
  }
}

std::uint32_t SimulationImpl::collect_box_neighbours(std::uint32_t i) {
  const NeighbourBox& bi = boxes_[i];
  const double ri = disks_[i].r;
  const int cell = bi.cell;
  const CellStencil& st = stencil(cell);
  // Beyond the L3 cache the members' boxes are the misses: request every
  // one before the first is tested, so that they overlap.
  if (pipeline_prefetch_)
    for (int q = 0; q < st.n; ++q) {
      const int c = cell + st.delta[q];
      const std::uint32_t* members = grid_.begin(c);
      for (std::uint32_t k = 0, m = grid_.count(c); k < m; ++k) __builtin_prefetch(&boxes_[members[k]]);
    }
  std::uint32_t n = 0;
  for (int q = 0; q < st.n; ++q) {
    const int c = cell + st.delta[q];
    const std::uint32_t members_n = grid_.count(c);
    if (n + members_n > fresh_.size()) fresh_.resize(2 * (n + members_n));
    std::uint32_t* out = fresh_.data();
    const double ox = shift_x_[st.sx[q] + 1] - bi.cx, oy = shift_y_[st.sy[q] + 1] - bi.cy;
    const std::uint32_t code = NeighbourLists::code(st.sx[q], st.sy[q]);
    const std::uint32_t* members = grid_.begin(c);
    for (std::uint32_t k = 0; k < members_n; ++k) {
      const std::uint32_t j = members[k];
      const NeighbourBox& bj = boxes_[j];
      // Closest approach of the two boxes (each disk may be anywhere in its own).
      const double gap_x = positive_part(std::abs(bj.cx + ox) - 2.0 * h_);
      const double gap_y = positive_part(std::abs(bj.cy + oy) - 2.0 * h_);
      const double reach = ri + bj.r + reach_margin_;
      // Written always, kept (the count advances) if within reach: about a
      // third are, at random, and a branch on it mispredicted often.
      out[n] = NeighbourLists::entry(j, code);
      n += static_cast<std::uint32_t>((gap_x * gap_x + gap_y * gap_y <= reach * reach) & (j != i));
    }
  }
  return n;
}

void SimulationImpl::relink_all() {
  lists_.clear();
  const auto n = static_cast<std::uint32_t>(disks_.size());
  for (std::uint32_t i = 0; i < n; ++i) place_box(i);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t found = collect_box_neighbours(i);
    for (std::uint32_t k = 0; k < found; ++k) {
      const std::uint32_t j = NeighbourLists::id(fresh_[k]);
      if (j > i) lists_.add_pair(i, j, NeighbourLists::image(fresh_[k]));  // each pair once
    }
  }
}

void SimulationImpl::restart_calendar() {
  const auto n = static_cast<std::uint32_t>(disks_.size());
  std::vector<std::uint8_t> parked(n);
  for (std::uint32_t i = 0; i < n; ++i) parked[i] = waiting(i);
  // Cells keep their members in the order of arrival and lists in the order
  // of their edits: both are made anew, in disk order.
  grid_ = CellGrid(scene_.width, scene_.height, cell_min_, scene_.periodic_x, scene_.periodic_y, n);
  lists_ = NeighbourLists(n);
  for (std::uint32_t i = 0; i < n; ++i) boxes_[i].cell = -1;
  for (std::uint32_t i = 0; i < n; ++i)
    if (!parked[i]) place_box(i);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (parked[i]) continue;
    const std::uint32_t found = collect_box_neighbours(i);
    for (std::uint32_t k = 0; k < found; ++k) {
      const std::uint32_t j = NeighbourLists::id(fresh_[k]);
      if (j > i) lists_.add_pair(i, j, NeighbourLists::image(fresh_[k]));
    }
  }
  // A prediction reads its partners' event times: all unknown at first, as
  // when the run was built. A waiting disk keeps its re-insertion time.
  queue_ = EventQueue(n + 1, horizon_target(n));
  for (std::uint32_t i = 0; i < n; ++i)
    if (!parked[i]) disks_[i].time = kNever;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (parked[i]) schedule(i, disks_[i].time);
    else predict(i);
  }
}

EngineState SimulationImpl::capture() const {
  EngineState st;
  st.time = now_;
  st.frame = frames_.index();
  st.natural_rate = natural_rate_;
  st.rng = rng_.state();
  st.events = events_done_;
  st.collisions = collisions_;
  st.wall_collisions = wall_collisions_;
  st.exits = exits_;
  st.reflections = reflections_;
  st.reinsertions = reinsertions_;
  st.stale = stale_;
  st.box_exits = box_exits_;
  st.predictions = predictions_;
  st.species = species_;
  const std::size_t n = disks_.size();
  st.position.resize(n);
  st.velocity.resize(n);
  st.counter.resize(n);
  st.reinsert_at.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Disk& d = disks_[i];  // s_ = 0: the stored values are position and velocity now
    st.position[i] = {d.x, d.y};
    st.velocity[i] = {d.vx, d.vy};
    st.counter[i] = d.counter;
    st.reinsert_at[i] = waiting(i) ? d.time : -1.0;
  }
  return st;
}

void SimulationImpl::restore(const EngineState& st) {
  const std::size_t n = disks_.size();
  if (st.position.size() != n || st.velocity.size() != n || st.counter.size() != n || st.reinsert_at.size() != n ||
      st.species.size() != n)
    throw Error(fmt::format("checkpoint holds {} disks, the scene has {}", st.position.size(), n));
  if (st.species != species_) throw Error("checkpoint: the disks' species differ from the scene's (another seed or scene)");
  if (!(st.frame > 0 && st.frame < total_frames_) || st.time != static_cast<double>(st.frame) * scene_.tau)
    throw Error(fmt::format("checkpoint at frame {}, t = {} does not fall on a frame of this scene ({} frames of {})",
                            st.frame, st.time, total_frames_, scene_.tau));
  if (!rng_.set_state(st.rng)) throw Error("checkpoint: the random generator's state is unreadable");
  for (std::size_t i = 0; i < n; ++i) {
    Disk& d = disks_[i];
    d.x = st.position[i].x;
    d.y = st.position[i].y;
    d.vx = st.velocity[i].x;
    d.vy = st.velocity[i].y;
    d.counter = st.counter[i];
    if (st.reinsert_at[i] >= 0) {  // waiting (restart_calendar files the others afresh)
      boxes_[i].cell = -1;
      d.time = st.reinsert_at[i];
      d.event = Event{0, 0, Kind::Reinsert, 0};
    }
  }
  now_ = st.time;
  t_ref_ = now_;
  s_ = 0.0;
  events_done_ = st.events;
  collisions_ = st.collisions;
  wall_collisions_ = st.wall_collisions;
  exits_ = st.exits;
  reflections_ = st.reflections;
  reinsertions_ = st.reinsertions;
  stale_ = st.stale;
  box_exits_ = st.box_exits;
  predictions_ = st.predictions;
  natural_rate_ = st.natural_rate;
  frames_.set_index(st.frame);
  restart_calendar();
  start_window();
  schedule_tick();
}

void SimulationImpl::rebuild(std::uint32_t i) {
  place_box(i);
  // A disk moved by a period gets new image codes for all its partners;
  // relink treats those entries as departed and new.
  const std::uint32_t found = collect_box_neighbours(i);
  lists_.relink(i, fresh_.data(), found);
#ifndef NDEBUG
  if (!lists_.symmetric_at(i)) throw Error(fmt::format("engine: neighbour lists of disk {} not symmetric after a rebuild", i));
#endif
}

void SimulationImpl::do_disk_disk(std::uint32_t i, std::uint32_t j) {
  __builtin_prefetch(&boxes_[j]);  // read by predict(j), after the collision arithmetic
  __builtin_prefetch(lists_.begin(j) - 1);
  Disk& a = disks_[i];
  Disk& b = disks_[j];
  const Vec2 pa = pos(a), pb = pos(b);
  const Vec2 dr = min_image(pb - pa);
  Vec2 va = vel(a), vb = vel(b);
  // Grazing, or approaching only by round-off: the prediction (reference-time
  // values) saw the pair approaching, but the normal relative speed now is
  // >= 0 or at round-off level of the speeds — an impulse that small does not
  // change the velocities, so re-predicting plainly finds the same pair at
  // the same time again: an event storm at a frozen time (seen in a paper
  // run: a corner disk on the floor against the wall). Leave j (and any other
  // such contact, see predict_after_grazing) out of this one prediction; the
  // pair is looked at again after either disk's next event. The test,
  // -vn > k (|va| + |vb|), is written in q = vn |dr|; nearly every collision
  // passes its square-root-free form, as (|va| + |vb|)^2 <= 2 (|va|^2 + |vb|^2),
  // and the exact test decides the rest.
  const double q = dot(vb - va, dr);
  const bool clear = q < 0.0 && q * q > 2.0 * kGrazingSpeed * kGrazingSpeed * (norm2(va) + norm2(vb)) * norm2(dr);
  if (!clear && !(-q > kGrazingSpeed * (norm(va) + norm(vb)) * norm(dr))) {
    predict_after_grazing(i, j);
    return;
  }
  const PairImpulse p = collide_disks(va, vb, mass_of(a.r), mass_of(b.r), dr, disk_law_);
  // Velocity jumps at fixed position: the reference-time values shift by dv and -dv s.
  const Vec2 dva = va - vel(a), dvb = vb - vel(b);
  a.vx += dva.x;
  a.vy += dva.y;
  a.x -= dva.x * s_;
  a.y -= dva.y * s_;
  b.vx += dvb.x;
  b.vy += dvb.y;
  b.x -= dvb.x * s_;
  b.y -= dvb.y * s_;
  ++a.counter;
  ++b.counter;
  ++collisions_;
  // Stress: I on j times r = r_j - r_i, attributed to the box of the contact point.
  const double to_contact = a.r / (a.r + b.r);  // the contact point, to round-off
  const Vec2 contact{boundary_.wrap_x(pa.x + to_contact * dr.x), boundary_.wrap_y(pa.y + to_contact * dr.y)};
  frames_.add_collision(i, j, contact, p.along, dr);
  predict(i);
  predict(j);
}

// Beyond the L3 cache: the likely next event's record, box and list are
// requested now, and the popped disk's partners' records (its list was
// requested the same way during the previous event), so these misses overlap
// with the work in between instead of queueing one by one. (Called out of
// line, it lost the whole gain.)
[[gnu::always_inline]] inline void SimulationImpl::prefetch_ahead(std::uint32_t key) const {
  const std::uint32_t next = queue_.runner_up_key();
  if (next < disks_.size()) {
    __builtin_prefetch(&disks_[next]);
    __builtin_prefetch(&boxes_[next]);
    __builtin_prefetch(lists_.begin(next) - 1);
  }
  const std::uint32_t* list = lists_.begin(key);
  for (std::uint32_t k = 0, c = lists_.count(key); k < c; ++k) __builtin_prefetch(&disks_[NeighbourLists::id(list[k])]);
}

// do_disk_disk's round-off case: i is re-predicted without j and without
// every other partner in contact whose normal approach now is at round-off
// level too. Leaving out j alone is not enough: three disks moving together
// after a perfectly inelastic (e = 0) collision passed the grazing event
// round at a frozen time for ever, each re-prediction finding the other
// contact. Out of line, so the prediction's scan loop is untouched.
[[gnu::noinline]] void SimulationImpl::predict_after_grazing(std::uint32_t i, std::uint32_t j) {
  const Disk& d = disks_[i];
  const Vec2 pi = pos(d), vi = vel(d);
  auto keep = [&](std::uint32_t e) {
    const std::uint32_t k = NeighbourLists::id(e);
    if (k == j) return true;  // left out through predict's `exclude`
    const Disk& o = disks_[k];
    const Vec2 dr = min_image(pos(o) - pi);
    const double sigma = d.r + o.r;
    if (norm2(dr) > sigma * sigma * (1 + 1e-9)) return true;  // not in contact
    const Vec2 vk = vel(o);
    return -dot(vk - vi, dr) / norm(dr) > kGrazingSpeed * (norm(vi) + norm(vk));  // a real approach
  };
  lists_.with_only(i, keep, [&] { predict(i, j); });
}

void SimulationImpl::do_box_exit(std::uint32_t i) {
  ++box_exits_;
  rebuild(i);
  // The trajectory is unchanged: partners' events with i stay valid (no counter bump).
  predict(i);
}

void SimulationImpl::do_wall(std::uint32_t i, std::uint8_t wall) {
  Disk& d = disks_[i];
  Vec2 p = pos(d), v = vel(d);
  boundary_.collide(wall, d.r, p, v);
  set_motion(d, p, v);
  ++d.counter;
  ++wall_collisions_;
  predict(i);
}

void SimulationImpl::do_corner(std::uint32_t i, std::uint8_t c) {
  Disk& d = disks_[i];
  Vec2 p = pos(d), v = vel(d);
  boundary_.collide_corner(c, d.r, p, v);
  set_motion(d, p, v);
  ++d.counter;
  ++wall_collisions_;
  predict(i);
}

void SimulationImpl::do_outlet(std::uint32_t i) {
  Disk& d = disks_[i];
  Vec2 p = pos(d), v = vel(d);
  if (rng_.uniform() < scene_.reflect_probability) {
    boundary_.reflect_at_outlet(p, v);
    set_motion(d, p, v);
    ++d.counter;
    ++reflections_;
    predict(i);
    return;
  }
  ++exits_;
  lists_.unlink(i);
  grid_.remove(i, boxes_[i].cell);
  boxes_[i].cell = -1;
  d.x = p.x;  // parked: plain position and exit velocity
  d.y = p.y;
  d.vx = v.x;
  d.vy = v.y;
  ++d.counter;
  try_reinsert(i);
}

Vec2 SimulationImpl::reinsertion_velocity(std::uint32_t i) {
  const Disk& d = disks_[i];
  switch (scene_.reinsert_velocity) {
    case ReinsertVelocity::Keep: break;
    case ReinsertVelocity::Zero: return {0, 0};
    case ReinsertVelocity::Column:
      // A sample of the velocity distribution of the disks now in the box.
      for (int attempt = 0; attempt < kReinsertAttempts; ++attempt) {
        const auto j = static_cast<std::uint32_t>(rng_.uniform() * static_cast<double>(disks_.size()));
        if (j < disks_.size() && j != i && !waiting(j)) return vel(disks_[j]);
      }
      return {0, 0};  // (almost) every disk is waiting: nothing to sample
  }
  return {d.vx, d.vy};
}

void SimulationImpl::try_reinsert(std::uint32_t i) {
  Disk& d = disks_[i];
  for (int attempt = 0; attempt < kReinsertAttempts; ++attempt) {
    const Vec2 at = boundary_.reinsertion_point(rng_, d.r);
    const int c = grid_.cell_of(at.x, at.y);
    bool free = true;
    for_each_neighbour(c, [&](std::uint32_t, const Disk& o, Vec2 shift) {
      const Vec2 dr = pos(o) + shift - at;
      const double sig = d.r + o.r;
      if (norm2(dr) <= sig * sig * (1.0 + 1e-9)) free = false;
    });
    if (!free) continue;
    const Vec2 v = reinsertion_velocity(i);
    set_motion(d, at, v);
    rebuild(i);
    ++d.counter;
    ++reinsertions_;
    predict(i);
    return;
  }
  // No room now: keep the disk pending and retry shortly (a disk is never lost).
  d.event = Event{0, 0, Kind::Reinsert, 0};
  schedule(i, now_ + kReinsertRetry);
}

void SimulationImpl::rebase() {
  for (std::size_t i = 0; i < disks_.size(); ++i) {
    Disk& d = disks_[i];
    if (waiting(i)) continue;
    const Vec2 p = pos(d), v = vel(d);
    d.x = p.x;
    d.y = p.y;
    d.vx = v.x;
    d.vy = v.y;
  }
  t_ref_ = now_;
  s_ = 0.0;
}

void SimulationImpl::start_window() {
  rebase();
  const std::size_t n = disks_.size();
  frames_.start(now_, n, scene_.pairs_every);
  double ke = 0, pe = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Disk& d = disks_[i];
    if (waiting(i)) {
      frames_.add_waiting(i, {d.x, d.y});
      continue;
    }
    const Vec2 p = pos(d), v = vel(d);
    // A periodic trajectory may run up to h past the edge.
    frames_.add_disk(i, {boundary_.wrap_x(p.x), boundary_.wrap_y(p.y)}, v, M_PI * d.r * d.r);
    add_energies(d, p, v, ke, pe);
  }
  frames_.close_snapshot(ke, pe);
}

template <bool kPipeline>
RunStats SimulationImpl::run_loop(double t_end, const Simulation::FrameSink& sink, const std::atomic<bool>* stop,
                                  const Simulation::ProgressSink& progress) {
  Watchdog watchdog(scene_, disks_.size(), natural_rate_, stop, progress, {now_, events_done_, collisions_});
  std::uint64_t since_check = 0;
  std::int64_t storm_left = 0;
  std::vector<StormEvent> storm;
  RunStats st;
  const std::uint64_t events_start = events_done_, coll_start = collisions_;
  std::int64_t frames = 0;
  // Ticks fall on k * tau; let the last one through despite round-off in k * tau.
  const double limit = t_end >= scene_.duration ? std::max(t_end, total_frames_ * scene_.tau) : t_end;

  for (;;) {
    const double t = queue_.top_time();
    if (t > limit) {
      set_now(std::max(now_, std::min(t_end, limit)));
      break;
    }
    const std::uint32_t key = queue_.top_key();
    set_now(t);
    if (key == tick_key_) {
      const Frame& frame = frames_.finish(now_, scene_, counters());
      ++frames;
      if (sink) sink(frame);
      frames_.next();
      if (checkpoint_frames_ > 0 && frames_.index() % checkpoint_frames_ == 0 && frames_.index() < total_frames_) {
        rebase();
        if (checkpoint_sink_) checkpoint_sink_(capture());
        restart_calendar();
        // What a continued run starts with: a fresh cost measurement and check count.
        watchdog.restart_cost({now_, events_done_, collisions_});
        since_check = 0;
        storm_left = 0;
        storm.clear();
      }
      start_window();
      schedule_tick();
      // A frame costs O(N) anyway: stop flag and clock are read at every one,
      // so a run made mostly of ticks stops within one frame.
      if (watchdog.check_tick({now_, events_done_, collisions_}) == Watchdog::Verdict::Stop) {
        st.interrupted = true;
        break;
      }
      continue;
    }
    if (s_ > kRebaseInterval) rebase();
    // What every path below reads of disk `key`'s box and list, fetched while
    // the event and the partner's counter are loaded (cache misses at large N).
    __builtin_prefetch(&boxes_[key]);
    __builtin_prefetch(lists_.begin(key) - 1);
    if constexpr (kPipeline) prefetch_ahead(key);
    const Event ev = disks_[key].event;
    if (storm_left > 0) storm.push_back({key, ev.partner, ev.kind, ev.aux});
    // Stale and empty events are not counted for the checks below: each one
    // follows from an executed event (at most one per list entry), so their
    // number is bounded by the events that are counted.
    switch (ev.kind) {
      case Kind::Disk:
        if (disks_[ev.partner].counter != ev.partner_counter) {
          ++stale_;
          predict(key);
          continue;
        }
        do_disk_disk(key, ev.partner);
        break;
      case Kind::BoxExit: do_box_exit(key); break;
      case Kind::Wall: do_wall(key, ev.aux); break;
      case Kind::Corner: do_corner(key, ev.aux); break;
      case Kind::Outlet: do_outlet(key); break;
      case Kind::Reinsert: try_reinsert(key); break;
      case Kind::None: schedule(key, kNever); continue;
    }
    ++events_done_;
#ifndef NDEBUG
    if ((events_done_ & 0xFFFF) == 0) {
      const double ov = max_overlap();
      if (ov > 1e-8) throw Error(fmt::format("engine: overlap {:g} at t = {} (event {})", ov, now_, events_done_));
    }
#endif
    if (++since_check >= Watchdog::kCheckEvery) {
      since_check = 0;
      const Watchdog::Reading now{now_, events_done_, collisions_};
      const Watchdog::Verdict verdict = watchdog.check(now);
      if (verdict == Watchdog::Verdict::Stop) {
        st.interrupted = true;
        break;
      }
      // A storm: record the next events so that the message can say which
      // disks and which kinds of event it is made of.
      if (verdict == Watchdog::Verdict::Record) storm_left = Watchdog::kStormSample;
      else if (storm_left > 0 && (storm_left -= Watchdog::kCheckEvery) <= 0) {
        watchdog.storm_recorded(now, describe_storm(storm));
        st.interrupted = true;
        break;
      }
    }
  }
  st.stop_reason = watchdog.reason();
  st.sim_time = now_;
  st.frames = frames;
  st.events = events_done_ - events_start;
  st.collisions = collisions_ - coll_start;
  st.wall_seconds = watchdog.elapsed();
  return st;
}

// "disk 12 (wall 2) x 5000, disk 12 with disk 40 x 3000, ..." at the current time.
std::string SimulationImpl::describe_storm(const std::vector<StormEvent>& log) const {
  struct Tally {
    StormEvent e;
    int n;
  };
  std::vector<Tally> tally;
  for (const auto& e : log) {
    auto it = std::find_if(tally.begin(), tally.end(), [&](const Tally& t) {
      return t.e.key == e.key && t.e.kind == e.kind && (e.kind != Kind::Disk || t.e.partner == e.partner) &&
             t.e.aux == e.aux;
    });
    if (it == tally.end()) tally.push_back({e, 1});
    else ++it->n;
    if (tally.size() > 64) break;
  }
  std::sort(tally.begin(), tally.end(), [](const Tally& a, const Tally& b) { return a.n > b.n; });
  std::string out;
  for (std::size_t k = 0; k < tally.size() && k < 4; ++k) {
    const auto& e = tally[k].e;
    const std::size_t i = e.key < disks_.size() ? e.key : 0;
    const Disk& d = disks_[i];
    const Vec2 p = waiting(i) ? Vec2{d.x, d.y} : pos(d), v = waiting(i) ? Vec2{d.vx, d.vy} : vel(d);
    out += fmt::format("{}disk {} at ({:.9g}, {:.9g}) v = ({:.3g}, {:.3g}) r = {:g}: {} ", k ? "; " : "", e.key, p.x,
                       p.y, v.x, v.y, d.r, kind_name(e.kind));
    if (e.kind == Kind::Disk) out += fmt::format("with disk {} ", e.partner);
    else out += fmt::format("{} ", int(e.aux));
    out += fmt::format("x {} of {}", tally[k].n, log.size());
  }
  // A storm spread over many disks (energy pouring in) shows in the speeds.
  double vmax = 0;
  for (std::size_t i = 0; i < disks_.size(); ++i)
    if (!waiting(i)) vmax = std::max(vmax, norm(vel(disks_[i])));
  out += fmt::format("; fastest disk now at |v| = {:.3g}", vmax);
  return out;
}

double SimulationImpl::max_overlap() const {
  double worst = -kNever;
  const std::size_t n = disks_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Disk& d = disks_[i];
    if (waiting(i)) continue;
    const Vec2 pi = pos(d);
    for_each_neighbour(boxes_[i].cell, [&](std::uint32_t j, const Disk& o, Vec2 shift) {
      if (j > i) worst = std::max(worst, d.r + o.r - norm(pos(o) + shift - pi));
    });
    worst = std::max(worst, boundary_.overlap(pi, d.r));
  }
  return worst;
}

void SimulationImpl::set_state(const std::vector<Vec2>& position, const std::vector<Vec2>& velocity) {
  if (position.size() != disks_.size() || velocity.size() != disks_.size())
    throw Error(fmt::format("set_state: {} positions and {} velocities for {} disks", position.size(),
                            velocity.size(), disks_.size()));
  rebase();  // s_ = 0: stored values are plain positions and velocities
  for (std::uint32_t i = 0; i < disks_.size(); ++i) {
    Disk& d = disks_[i];
    d.x = boundary_.wrap_x(position[i].x);
    d.y = boundary_.wrap_y(position[i].y);
    d.vx = velocity[i].x;
    d.vy = velocity[i].y;
    ++d.counter;  // a disk waiting for re-insertion is placed too (place_box files it)
  }
  relink_all();
  for (std::uint32_t i = 0; i < disks_.size(); ++i) predict(i);
  if (now_ == frames_.window_start()) start_window();  // the snapshot of this window shows the new state
  natural_rate_ = natural_rate();
}

Diagnostics SimulationImpl::diagnostics() const {
  Diagnostics dg = counters();
  for (std::size_t i = 0; i < disks_.size(); ++i) {
    const Disk& d = disks_[i];
    if (waiting(i)) continue;
    add_energies(d, pos(d), vel(d), dg.kinetic_energy, dg.potential_energy);
  }
  return dg;
}

Diagnostics SimulationImpl::counters() const {
  Diagnostics dg;
  dg.events = events_done_;
  dg.collisions = collisions_;
  dg.wall_collisions = wall_collisions_;
  dg.exits = exits_;
  dg.reflections = reflections_;
  dg.reinsertions = reinsertions_;
  dg.window_collisions = frames_.window_collisions();
  return dg;
}

std::size_t SimulationImpl::bytes() const {
  return disks_.capacity() * sizeof(Disk) + stencil_of_.capacity() +
         boxes_.capacity() * sizeof(NeighbourBox) +
         lists_.bytes() +
         queue_.bytes() + grid_.bytes() +
         radius_.capacity() * sizeof(double) + species_.capacity() * sizeof(int) +
         frames_.bytes();
}

// --- Simulation (pimpl)

Simulation::Simulation(const SceneDesc& scene) : impl_(std::make_unique<SimulationImpl>(scene)) {}
Simulation::Simulation(const SceneDesc& scene, const EngineState& state) : Simulation(scene) { impl_->restore(state); }
void Simulation::set_checkpoint_sink(CheckpointSink sink) { impl_->checkpoint_sink_ = std::move(sink); }
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

RunStats Simulation::run(const FrameSink& on_frame, const std::atomic<bool>* stop, const ProgressSink& progress) {
  return impl_->run(impl_->scene_.duration, on_frame, stop, progress);
}
RunStats Simulation::run_until(double t_end, const FrameSink& on_frame, const std::atomic<bool>* stop,
                               const ProgressSink& progress) {
  return impl_->run(std::min(t_end, impl_->scene_.duration), on_frame, stop, progress);
}
Simulation::Simulation(std::unique_ptr<SimulationImpl> impl) : impl_(std::move(impl)) {}
Simulation Simulation::clone() const { return Simulation(std::make_unique<SimulationImpl>(*impl_)); }
const std::vector<double>& Simulation::radius() const { return impl_->radius_; }
const std::vector<int>& Simulation::species() const { return impl_->species_; }
const SceneDesc& Simulation::scene() const { return impl_->scene_; }
double Simulation::time() const { return impl_->now_; }
void Simulation::set_state(const std::vector<Vec2>& position, const std::vector<Vec2>& velocity) {
  impl_->set_state(position, velocity);
}
Diagnostics Simulation::diagnostics() const { return impl_->diagnostics(); }
double Simulation::max_overlap() const { return impl_->max_overlap(); }
std::size_t Simulation::bytes_allocated() const { return impl_->bytes(); }
WorkCounters Simulation::work() const { return impl_->work(); }

}  // namespace hopperflow::engine
