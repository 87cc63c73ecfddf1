// Scene bounds and the memory estimate (see scene_check.h).
#include "scene/scene_check.h"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <numbers>

#include "core/funnel.h"

namespace hopperflow::scene {
namespace {

// The largest area fraction a scene may ask for (random close packing of
// bidisperse disks is ~0.84; the engine's lattice fill needs some slack too).
constexpr double kMaxPacking = 0.85;
// The engine packs disk ids into 28 bits of a neighbour entry.
constexpr std::int64_t kMaxDisks = (std::int64_t{1} << 28) - 1;
// Positions are stored as float32: at 1e5 diameters from the origin one step
// of float32 is 1/130 of a diameter.
constexpr double kMaxBoxDiameters = 1e5;
// Below this run.neighbour_box (smallest diameters) the lists are rebuilt
// almost every event and a run crawls.
constexpr double kMinNeighbourBox = 0.01;
// Coarse-graining boxes far below a disk hold no disk centre most of the time.
constexpr double kMinFieldBoxDiameters = 0.1;
// Frame indices and times k tau stay exact (int64, double) far beyond this.
constexpr double kMaxFrames = 1e12;
// Above this fraction of the scene's speed scale nearly every collision is
// elastic, and a resting disk bounces at 0.1 u_cut (engine's floor rule).
constexpr double kMaxUcutFraction = 0.1;

// Bytes per disk the engine holds while running (disk state, neighbour list,
// queue entries, cell slot, frame arrays), measured on the hopper and the gas
// (240-640 bytes) and rounded up.
constexpr double kBytesPerDisk = 700;
constexpr double kBytesPerCell = 8 * 4;          // a cell block of 8 uint32
constexpr double kBytesPerSite = 16;             // one Vec2 lattice site
constexpr double kBytesPerFieldBox = 9 * 8 * 3;  // 9 fields, double, ~3 copies (window, frame, writer)

struct Sizes {
  double dmin = 1e300, dmax = 0;
};

Sizes sizes_of(const SceneDesc& s) {
  Sizes z;
  for (const auto& sp : s.species) z.dmin = std::min(z.dmin, sp.diameter), z.dmax = std::max(z.dmax, sp.diameter);
  return z;
}

// Side of the engine's neighbour cells (largest diameter plus both boxes).
double cell_side(const SceneDesc& s, const Sizes& z) {
  return z.dmax + 2.0 * s.neighbour_box * z.dmin + 2e-9 * z.dmax;
}

class Checker {
 public:
  Checker(const SceneDesc& s, const KeyGiven& given, Rules rules) : s_(s), given_(given), all_(rules == Rules::All) {}

  void run() const {
    species_and_box();
    hopper();
    collisions();
    init();
    run_keys();
    output_and_fields();
    if (all_) analysis();  // the analysis defaults do not concern the engine
  }

 private:
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    throw SceneError(std::string(key), fmt::format("{} {}", key, what));
  }
  void require(bool ok, std::string_view key, const std::string& what) const {
    if (!ok) fail(key, what);
  }
  // "hopper.opening = 6 (default)" — names a value and whether the file gave it.
  std::string show(std::string_view key, double v) const {
    return fmt::format("{} = {}{}", key, v, !given_ || given_(key) ? "" : " (default)");
  }
  bool given(std::string_view key) const { return given_ && given_(key); }

  void species_and_box() const {
    const SceneDesc& s = s_;
    require(s.n >= 1, "particles.n", fmt::format("= {} must be >= 1", s.n));
    require(s.n <= kMaxDisks, "particles.n", fmt::format("= {} must be at most {}", s.n, kMaxDisks));
    require(!s.species.empty(), "particles.diameters", "must list at least one diameter");
    double sum = 0;
    for (std::size_t i = 0; i < s.species.size(); ++i) {
      const Species& sp = s.species[i];
      require(std::isfinite(sp.diameter) && sp.diameter > 0, "particles.diameters",
              fmt::format("must be > 0 (entry {} is {})", i + 1, sp.diameter));
      require(std::isfinite(sp.fraction) && sp.fraction >= 0, "particles.fractions",
              fmt::format("must be >= 0 (entry {} is {})", i + 1, sp.fraction));
      sum += sp.fraction;
    }
    require(std::abs(sum - 1) < 1e-9, "particles.fractions", fmt::format("must sum to 1 (they sum to {})", sum));
    require(std::isfinite(s.mass_density) && s.mass_density > 0, "particles.mass_density",
            fmt::format("= {} must be > 0", s.mass_density));
    require(std::isfinite(s.gravity.x) && std::isfinite(s.gravity.y), "gravity", "must be finite");

    const Sizes z = sizes_of(s);
    const double max_side = kMaxBoxDiameters * z.dmin;
    for (auto [key, v] : {std::pair{"box.width", s.width}, std::pair{"box.height", s.height}}) {
      require(std::isfinite(v) && v > 0, key, fmt::format("= {} must be > 0", v));
      require(v > z.dmax, key, fmt::format("= {} must be larger than the largest disk diameter {}", v, z.dmax));
      require(v <= max_side, key,
              fmt::format("= {} must be at most {:g} ({:g} smallest diameters: positions are stored as float32, "
                          "which beyond that resolve less than 1/100 of a diameter)",
                          v, max_side, kMaxBoxDiameters));
    }

    require(std::isfinite(s.neighbour_box) && s.neighbour_box >= kMinNeighbourBox &&
                s.neighbour_box <= kMaxNeighbourBox,
            "run.neighbour_box",
            fmt::format("= {} must be in [{}, {}] (smallest diameters; smaller boxes rebuild the neighbour lists "
                        "almost every event)",
                        s.neighbour_box, kMinNeighbourBox, kMaxNeighbourBox));
    // Three cells along a periodic direction keep the 3 x 3 neighbourhood free
    // of duplicate images.
    const double cell = cell_side(s, z);
    const double h2 = 2.0 * s.neighbour_box * z.dmin;
    auto too_small = [&](const char* key, double length, const char* extent) {
      fail(key, fmt::format("= {:g}: a periodic box must be at least 3 x (largest diameter + {:g}) = {:g} {} "
                            "(the {:g} is twice run.neighbour_box = {:g} smallest diameters)",
                            length, h2, 3 * cell, extent, h2, s.neighbour_box));
    };
    if (s.periodic_x && std::floor(s.width / cell) < 3) too_small("box.width", s.width, "wide");
    if (s.periodic_y && std::floor(s.height / cell) < 3) too_small("box.height", s.height, "high");
    const double cells = std::floor(s.width / cell) * std::floor(s.height / cell);
    require(cells <= INT_MAX, "box.width",
            fmt::format("= {} x box.height = {} makes {:.3g} neighbour cells of side {:.3g}, at most {}", s.width,
                        s.height, cells, cell, INT_MAX));
  }

  void hopper() const {
    const SceneDesc& s = s_;
    const Sizes z = sizes_of(s);
    if (s.base == BaseKind::Hopper && !s.periodic_y) {
      require(s.opening > 0, "hopper.opening",
              fmt::format("= {} must be > 0 for a hopper base (use hopper.base = \"closed\" for no outlet)", s.opening));
      require(s.opening < s.width, "hopper.opening",
              fmt::format("= {} must be less than {} for a hopper base", s.opening, show("box.width", s.width)));
      require(!all_ || s.opening > z.dmin, "hopper.opening",
              fmt::format("= {} must be wider than the smallest disk (diameter {}): no disk could leave "
                          "(use hopper.base = \"closed\" for a base without outlet)",
                          s.opening, z.dmin));
    }
    if (s.funnel_angle != 0) {
      require(s.funnel_angle > 0 && s.funnel_angle < 90, "hopper.funnel_angle",
              fmt::format("= {} must be in [0, 90) degrees (0 = flat base)", s.funnel_angle));
      require(s.base == BaseKind::Hopper && !s.periodic_y, "hopper.funnel_angle",
              fmt::format("= {} needs hopper.base = \"hopper\" (the funnel walls end at the outlet)", s.funnel_angle));
      require(!s.periodic_x, "hopper.funnel_angle",
              fmt::format("= {} needs side walls (box.periodic_x = false): the funnel walls end at them", s.funnel_angle));
      const double hf = funnel_height(s);
      require(hf <= 0.5 * s.height, "hopper.funnel_angle",
              fmt::format("= {} makes funnel walls {:.4g} high ((W - A)/2 tan θ), more than half of {}", s.funnel_angle,
                          hf, show("box.height", s.height)));
    }
    if (s.periodic_y && s.base == BaseKind::Hopper && given("hopper.base"))
      fail("box.periodic_y", "= true cannot be combined with hopper.base = \"hopper\" (a periodic y has no base)");
    // A scene built in code may leave the base at its default: a periodic y ignores it.
    if (s.periodic_y && s.base == BaseKind::Hopper && given_)
      fail("box.periodic_y", "= true needs hopper.base = \"closed\" (a periodic y has no base or outlet)");
    require(s.reflect_probability >= 0 && s.reflect_probability <= 1, "hopper.reflect_probability",
            fmt::format("= {} must be in [0, 1]", s.reflect_probability));
    if (s.insert_height != 0) {
      require(s.insert_height > 0 && s.insert_height <= s.height, "hopper.insert_height",
              fmt::format("= {} must be in (0, {}] (0 = just under the top)", s.insert_height,
                          show("box.height", s.height)));
      // A re-inserted disk must fit between the base (or the funnel walls) and its line.
      const double floor_y = has_funnel(s) ? funnel_height(s) : 0.0;
      require(s.insert_height >= floor_y + 2 * z.dmax, "hopper.insert_height",
              fmt::format("= {} leaves no room for a disk of diameter {} above the {} at y = {:.4g}",
                          s.insert_height, z.dmax, has_funnel(s) ? "funnel walls" : "base", floor_y));
    }
  }

  void collisions() const {
    const SceneDesc& s = s_;
    auto unit_interval = [&](std::string_view key, double v) {
      require(v >= 0 && v <= 1, key, fmt::format("= {} must be in [0, 1]", v));
    };
    unit_interval("collisions.restitution", s.restitution);
    unit_interval("collisions.wall_tangential", s.wall_tangential);
    unit_interval("collisions.wall_normal", s.wall_normal);
    require(std::isfinite(s.u_cut) && s.u_cut >= 0, "collisions.u_cut", fmt::format("= {} must be >= 0", s.u_cut));
    // The largest speed the scene's energy allows a disk: the fall through the
    // whole box plus the initial thermal speed.
    const double g = std::hypot(s.gravity.x, s.gravity.y);
    const double speed = std::sqrt(2 * g * std::max(s.width, s.height) + 2 * std::max(0.0, s.temperature));
    if (speed > 0 && all_)
      require(s.u_cut <= kMaxUcutFraction * speed, "collisions.u_cut",
              fmt::format("= {} must be at most {:.3g}, {} of the scene's speed scale sqrt(2 |g| L + 2 T) = {:.3g} "
                          "(above it nearly every collision is elastic and resting disks bounce at 0.1 u_cut)",
                          s.u_cut, kMaxUcutFraction * speed, kMaxUcutFraction, speed));
  }

  void init() const {
    const SceneDesc& s = s_;
    require(std::isfinite(s.temperature) && s.temperature >= 0, "init.temperature",
            fmt::format("= {} must be >= 0", s.temperature));
    require(s.fill_height >= 0 && s.fill_height <= s.height, "init.fill_height",
            fmt::format("= {} must be in [0, {}] (0 = whole box)", s.fill_height, show("box.height", s.height)));
    double disk_area = 0;
    for (const auto& sp : s.species) disk_area += sp.fraction * std::numbers::pi * sp.diameter * sp.diameter / 4;
    disk_area *= static_cast<double>(s.n);
    const double fill = s.fill_height > 0 ? s.fill_height : s.height;
    const double phi = disk_area / (s.width * fill);
    if (phi > kMaxPacking && all_)  // in code, the engine's lattice fill says what does not fit
      fail("particles.n", fmt::format("= {} disks do not fit: they cover {:.3g} of the {} x {} {} (at most {} is possible)",
                                      s.n, phi, s.width, fill, s.fill_height > 0 ? "fill region" : "box", kMaxPacking));
  }

  void run_keys() const {
    const SceneDesc& s = s_;
    require(std::isfinite(s.tau) && s.tau > 0, "run.tau", fmt::format("= {} must be > 0", s.tau));
    require(std::isfinite(s.duration) && s.duration >= s.tau, "run.duration",
            fmt::format("= {} must be at least {} (at least one frame)", s.duration, show("run.tau", s.tau)));
    const double frames = std::floor(s.duration / s.tau + 1e-9);
    require(frames >= 1, "run.duration", fmt::format("= {} holds no whole frame of {}", s.duration, show("run.tau", s.tau)));
    if (frames > kMaxFrames) {
      if (given("run.duration") && !given("run.tau"))
        fail("run.duration", fmt::format("= {} makes {:.3g} frames of {}: at most {:g}", s.duration, frames,
                                         show("run.tau", s.tau), kMaxFrames));
      fail("run.tau", fmt::format("= {} makes {:.3g} frames of {}: at most {:g}", s.tau, frames,
                                  show("run.duration", s.duration), kMaxFrames));
    }
    require(s.max_wall_seconds >= 0, "run.max_wall_seconds",
            fmt::format("= {} must be >= 0 (0 = no limit)", s.max_wall_seconds));
    require(s.stop_when_clogged >= 0, "run.stop_when_clogged",
            fmt::format("= {} must be >= 0 (0 = never stop a clogged hopper)", s.stop_when_clogged));
  }

  void output_and_fields() const {
    const SceneDesc& s = s_;
    require(s.trajectory_every >= 1, "output.trajectory_every", fmt::format("= {} must be >= 1", s.trajectory_every));
    require(s.pairs_every >= 0, "output.pairs_every", fmt::format("= {} must be >= 0 (0 = never)", s.pairs_every));
    require(std::isfinite(s.field_box) && s.field_box > 0 && s.field_box <= std::min(s.width, s.height), "fields.box",
            fmt::format("= {} must be > 0 and at most the box size ({} x {})", s.field_box, s.width, s.height));
    const double dmin = sizes_of(s).dmin;
    require(s.field_box >= kMinFieldBoxDiameters * dmin, "fields.box",
            fmt::format("= {} must be at least {:g} ({} of the smallest diameter)", s.field_box,
                        kMinFieldBoxDiameters * dmin, kMinFieldBoxDiameters));
    const double boxes = std::ceil(s.width / s.field_box) * std::ceil(s.height / s.field_box);
    require(boxes <= INT_MAX, "fields.box",
            fmt::format("= {} makes {:.3g} coarse-graining boxes, at most {}", s.field_box, boxes, INT_MAX));
  }

  void analysis() const {
    const SceneDesc& s = s_;
    require(s.discard >= 0, "analysis.discard", fmt::format("= {} must be >= 0", s.discard));
    require(s.region_y0 >= 0 && s.region_y0 < s.region_y1 && s.region_y1 <= s.height, "analysis.region_y",
            fmt::format("= [{}, {}] must satisfy 0 <= y0 < y1 <= {}", s.region_y0, s.region_y1,
                        show("box.height", s.height)));
    require(s.wall_margin >= 0 && 2 * s.wall_margin < s.width, "analysis.wall_margin",
            fmt::format("= {} must be >= 0 and leave part of {} (2 margins < width)", s.wall_margin,
                        show("box.width", s.width)));
  }

  const SceneDesc& s_;
  const KeyGiven& given_;
  bool all_;
};

std::string gigabytes(double bytes) { return fmt::format("{:.3g} GB", bytes / 1e9); }

}  // namespace

void validate(const SceneDesc& s, const KeyGiven& given, Rules rules) { Checker(s, given, rules).run(); }

MemoryEstimate memory_estimate(const SceneDesc& s) {
  MemoryEstimate m;
  const Sizes z = sizes_of(s);
  m.disks = kBytesPerDisk * static_cast<double>(s.n);
  const double cell = cell_side(s, z);
  m.cells = kBytesPerCell * std::max(1.0, std::floor(s.width / cell)) * std::max(1.0, std::floor(s.height / cell));
  if (s.init == InitKind::Lattice) {
    const double fill = s.fill_height > 0 ? std::min(s.fill_height, s.height) : s.height;
    m.lattice = kBytesPerSite * s.width * fill / (z.dmax * z.dmax * std::sqrt(3.0) / 2);
  }
  m.fields = kBytesPerFieldBox * std::ceil(s.width / s.field_box) * std::ceil(s.height / s.field_box);
  return m;
}

double machine_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

void check_memory(const SceneDesc& s, double available) {
  const MemoryEstimate m = memory_estimate(s);
  if (available <= 0 || m.total() <= available) return;
  std::pair<const char*, double> parts[] = {{"particles.n", m.disks},
                                            {"box.width", m.cells},
                                            {"init.fill_height", m.lattice},
                                            {"fields.box", m.fields}};
  const auto* top = std::max_element(std::begin(parts), std::end(parts),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  throw SceneError(top->first,
                   fmt::format("{}: the scene needs about {} of memory ({} for {} disks, {} for the neighbour cells of "
                               "the {} x {} box, {} for the initial lattice, {} for the coarse-graining grid), more "
                               "than this machine's {}",
                               top->first, gigabytes(m.total()), gigabytes(m.disks), s.n, gigabytes(m.cells),
                               s.width, s.height, gigabytes(m.lattice), gigabytes(m.fields), gigabytes(available)));
}

}  // namespace hopperflow::scene
