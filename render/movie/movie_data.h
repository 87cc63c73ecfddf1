#pragma once
// MovieData — what the movie panels read from a run, at any time t of it:
// the nearest stored positions, each disk's collision frequency over a window
// centred there, the chains of frequent colliders over the same window, and
// running means of box fields. Plain arrays out; the drawing is elsewhere.
//
//   MovieData data(run, {.collision_window = 0.5, .fields = {"vy"}, .field_window = 1, .chains = true});
//   std::int64_t f = data.frame_at(42.0);            // nearest stored trajectory frame
//   auto counts = data.collisions(f);                // per disk, summed over the window
//   auto freq = data.frequency(counts, f);           // collisions per unit time
//   auto vy = data.field_mean(0, 42.0);              // running mean of fields[0] around t = 42
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/fields.h"
#include "io/run_reader.h"
#include "render/hopper_view.h"

namespace hopperflow::render {

struct MovieDataOptions {
  double collision_window = 0.5;     // time over which collisions are counted, centred on the frame
  std::vector<std::string> fields{};  // box fields to average (core/fields.h names)
  double field_window = 1.0;         // running-mean length of the fields (simulation time)
  bool chains = false;
  double top_fraction = 0.1;         // chains: this fraction of disks with the most collisions
};

class MovieData {
 public:
  // Throws hopperflow::Error naming the run for a run without positions, an
  // unknown field, or chains without stored pair counts.
  MovieData(const io::RunReader& run, MovieDataOptions opt);

  const io::RunReader& run() const { return run_; }
  const MovieDataOptions& options() const { return opt_; }
  double tau() const { return tau_; }
  double first_time() const;   // of the stored positions
  double last_time() const;
  std::int64_t frame_at(double t) const;  // nearest trajectory frame
  double frame_time(std::int64_t f) const { return run_.frame_times()[f]; }
  const std::vector<double>& radius() const { return radius_; }
  const FieldGrid& grid() const { return run_.grid(); }
  // Windows [a, b) of the collision window around frame f, clipped to the run.
  std::pair<std::int64_t, std::int64_t> windows(std::int64_t f) const;

  std::vector<std::uint32_t> collisions(std::int64_t f) const;
  std::vector<double> frequency(const std::vector<std::uint32_t>& counts, std::int64_t f) const;
  std::vector<ChainLink> chains(const std::vector<std::uint32_t>& counts, std::int64_t f) const;

  const std::vector<const FieldInfo*>& fields() const { return fields_; }
  // Running mean of field k over field_window centred on t (NaN: no disk in
  // the box); `mean_count`, if given, receives the mean disk count per box.
  std::vector<double> field_mean(std::size_t k, double t, std::vector<double>* mean_count = nullptr) const;

 private:
  const io::RunReader& run_;
  MovieDataOptions opt_;
  double tau_ = 0;
  std::int64_t count_windows_ = 1;
  std::vector<double> radius_;
  std::vector<const FieldInfo*> fields_;
  std::vector<std::vector<double>> cum_value_;  // per field: prefix sums over frames, [(f) * boxes + i]
  std::vector<double> cum_count_;
};

}  // namespace hopperflow::render
