// RunReader: checks the layout of a run file and streams its contents.
#include "io/run_reader.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#include "core/error.h"
#include "io/h5.h"
#include "io/hdf5_crash_guard.h"
#include "io/layout.h"
#include "io/undo_journal.h"
#include "scene/scene_parser.h"

namespace hopperflow::io {
namespace fs = std::filesystem;
using h5::Handle;

class RunReaderImpl {
 public:
  explicit RunReaderImpl(const fs::path& path)
      : path_(path), ctx_(path.string()), crash_message_(Hdf5CrashGuard::message_for(path)) {
    h5::silence_errors();
    Hdf5CrashGuard guard(crash_message_);
    try {
      open_file();
      check_format();
      read_parameters();
      read_layout();
    } catch (const Error& e) {
      rethrow_if_live(e);
    }
  }

  fs::path path_;
  std::string ctx_;
  std::string crash_message_;  // what a crash inside libhdf5 while reading this file prints
  Handle file_;
  SceneDesc scene_;
  RunStatus status_;
  Creator creator_;
  FieldGrid grid_;
  std::int64_t frames_ = 0, n_ = 0;
  std::uintmax_t file_bytes_ = 0;
  int version_ = layout::kFormatVersion;
  std::vector<double> frame_times_, radius_;
  std::vector<int> species_;
  std::vector<std::int64_t> traj_frames_, pair_steps_, pair_offsets_;
  bool images_ = false;  // periodic run with /particles/hopper/image
  std::map<std::string, Handle, std::less<>> datasets_;  // value datasets by path

  hid_t dataset(std::string_view path) const {
    auto it = datasets_.find(path);
    if (it == datasets_.end()) throw Error(fmt::format("{}: no dataset {}", ctx_, path));
    return it->second.get();
  }

  // Paths that differ between the format versions this reader accepts.
  std::string pairs_group() const { return version_ >= 3 ? layout::kPairs : layout::kPairsV2; }
  std::string field_element(std::string_view name) const {
    return version_ >= 3 ? fmt::format("{}{}", layout::kFieldPrefix, name) : fmt::format("{}/{}", layout::kFieldsV2, name);
  }

  std::string field_path(std::string_view name) const {
    if (find_field(name)) return field_element(name) + "/value";
    throw Error(fmt::format("{}: '{}' is not a field (fields: {})", ctx_, name, field_name_list()));
  }

  void check_frame(std::int64_t frame) const {
    if (frame < 0 || frame >= frames_)
      throw Error(fmt::format("{}: frame {} is out of range (the file holds frames 0..{})", ctx_, frame, frames_ - 1));
  }

  std::int64_t trajectory_index(std::int64_t frame) const {
    check_frame(frame);
    auto it = std::lower_bound(traj_frames_.begin(), traj_frames_.end(), frame);
    if (it == traj_frames_.end() || *it != frame)
      throw Error(fmt::format("{}: frame {} has no stored positions (every {}th frame is stored)", ctx_, frame,
                              scene_.trajectory_every));
    return it - traj_frames_.begin();
  }

  std::vector<Vec2> read_vectors(const char* element, std::int64_t frame) const {
    std::int64_t k = trajectory_index(frame);
    std::vector<float> raw(2 * static_cast<std::size_t>(n_));
    read_rows(dataset(fmt::format("{}/value", element)), H5T_NATIVE_FLOAT, k, 1, raw.data());
    std::vector<Vec2> out(static_cast<std::size_t>(n_));
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!std::isfinite(raw[2 * i]) || !std::isfinite(raw[2 * i + 1]))
        damaged(fmt::format("{}/value", element),
                fmt::format("frame {} disk {} = ({}, {}) is not finite", frame, i, raw[2 * i], raw[2 * i + 1]));
      out[i] = {raw[2 * i], raw[2 * i + 1]};
    }
    return out;
  }

  // Index into pair_steps_ of `frame`, or -1.
  std::int64_t pair_index(std::int64_t frame) const {
    auto it = std::lower_bound(pair_steps_.begin(), pair_steps_.end(), frame);
    return (it == pair_steps_.end() || *it != frame) ? -1 : it - pair_steps_.begin();
  }

  // For a .part: what a run killed before its first flush leaves.
  std::string killed_early_hint() const {
    return path_.string().ends_with(".part")
               ? " - a run killed before its first flush (no frame stored yet), or stopped by a failed write "
                 "(disk full), leaves such a .part"
               : "";
  }

  // A running writer's flush can change the file under a reader: say so
  // rather than calling the file damaged. Called inside a catch block.
  [[noreturn]] void rethrow_if_live(const Error& e) const {
    if (undo_journal::writer_running(path_))
      throw Error(fmt::format("{} [{} is being written by a running hopper run, whose flush changed it while it was "
                              "read: run the command again, or wait for the run to end]",
                              e.what(), path_.string()));
    throw;
  }

  void read_rows(hid_t dset, hid_t mem_type, hsize_t first, hsize_t count, void* out) const {
    Hdf5CrashGuard guard(crash_message_);
    try {
      h5::read_rows(dset, mem_type, first, count, out, ctx_);
    } catch (const Error& e) {
      rethrow_if_live(e);
    }
  }

  [[noreturn]] void damaged(std::string_view dataset, const std::string& what) const {
    throw Error(fmt::format("{}: damaged: {} {}", ctx_, dataset, what));
  }

 private:
  void open_file() {
    std::error_code ec;
    if (!fs::exists(path_, ec)) {
      fs::path part = path_.string() + ".part";
      if (fs::exists(part, ec))
        throw Error(fmt::format("{}: no such file (an unfinished run left {})", ctx_, part.string()));
      throw Error(fmt::format("{}: no such file", ctx_));
    }
    // Only regular files: opening a FIFO or a device would block or read forever.
    if (!fs::is_regular_file(path_, ec)) throw Error(fmt::format("{}: not a regular file", ctx_));
    file_bytes_ = fs::file_size(path_, ec);
    if (file_bytes_ == 0)
      throw Error(fmt::format("{}: empty file{}", ctx_, killed_early_hint()));
    char sig[8] = {};
    std::ifstream(path_, std::ios::binary).read(sig, 8);
    if (std::memcmp(sig, "\x89HDF\r\n\x1a\n", 8) != 0)
      throw Error(fmt::format("{}: not a hopperflow run file (not an HDF5 file)", ctx_));
    // A writer killed inside a flush left the bytes that restore its last flush;
    // a live writer in the middle of a flush is given a moment to finish it.
    for (int wait = 0; undo_journal::recover(path_) == undo_journal::Recovery::writer_running && wait < 250; ++wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // No file lock: a running `hopper run` holds one on its .part, and reading
    // what it last flushed (every 50 frames) is the point of an unfinished file.
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_file_locking(fapl.get(), false, true);
    hid_t f = H5Fopen(path_.string().c_str(), H5F_ACC_RDONLY, fapl.get());
    if (f < 0) {
      std::string why = h5::last_error();
      throw Error(fmt::format("{}: damaged or truncated HDF5 file, cannot open it{}{}", ctx_,
                              why.empty() ? "" : " (" + why + ")", killed_early_hint()));
    }
    file_ = Handle(f);
  }

  void check_format() {
    hid_t f = file_.get();
    if (!h5::exists(f, "/h5md"))
      throw Error(fmt::format("{}: not an H5MD file (no /h5md group){}", ctx_, killed_early_hint()));
    Handle h5md(H5Gopen2(f, "/h5md", H5P_DEFAULT));
    auto version = h5::read_attr_ints(h5md.get(), "version", ctx_ + ": /h5md");
    if (version.size() != 2 || version[0] != 1)
      throw Error(fmt::format("{}: unsupported H5MD version (need 1.x)", ctx_));
    if (h5::exists(h5md.get(), "creator")) {
      Handle creator(H5Gopen2(h5md.get(), "creator", H5P_DEFAULT));
      const std::string cctx = ctx_ + ": /h5md/creator";
      if (h5::has_attr(creator.get(), "version")) creator_.version = h5::read_attr_string(creator.get(), "version", cctx);
      // Written since provenance was recorded; older files have the version only.
      if (h5::has_attr(creator.get(), "commit")) creator_.commit = h5::read_attr_string(creator.get(), "commit", cctx);
      if (h5::has_attr(creator.get(), "dirty")) creator_.dirty = h5::read_attr_int(creator.get(), "dirty", cctx) != 0;
      if (h5::has_attr(creator.get(), "build_flags"))
        creator_.build_flags = h5::read_attr_string(creator.get(), "build_flags", cctx);
    }
    if (!h5::exists(f, layout::kStatus))
      throw Error(fmt::format("{}: not a hopperflow run file (no {})", ctx_, layout::kStatus));
    Handle st(H5Gopen2(f, layout::kStatus, H5P_DEFAULT));
    std::string sctx = fmt::format("{}: {}", ctx_, layout::kStatus);
    if (!h5::has_attr(st.get(), "format") ||
        h5::read_attr_string(st.get(), "format", sctx) != layout::kFormat)
      throw Error(fmt::format("{}: not a hopperflow run file ({} has no format = \"{}\")", ctx_, layout::kStatus,
                              layout::kFormat));
    auto fv = h5::read_attr_int(st.get(), "format_version", sctx);
    if (fv < layout::kOldestReadableVersion || fv > layout::kFormatVersion)
      throw Error(fmt::format("{}: run file layout version {} is not supported (this hopperflow reads layout versions "
                              "{} to {}; {})",
                              ctx_, fv, layout::kOldestReadableVersion, layout::kFormatVersion,
                              fv > layout::kFormatVersion ? "written by a newer hopperflow"
                                                          : "version 1 stored pairs as value [rows][3]; re-run it"));
    version_ = static_cast<int>(fv);
    status_.complete = h5::read_attr_int(st.get(), "complete", sctx) != 0;
    status_.frames = h5::read_attr_int(st.get(), "frames", sctx);
    status_.sim_time = h5::read_attr_double(st.get(), "sim_time", sctx);
    status_.events = static_cast<std::uint64_t>(h5::read_attr_int(st.get(), "events", sctx));
    status_.collisions = static_cast<std::uint64_t>(h5::read_attr_int(st.get(), "collisions", sctx));
    status_.wall_seconds = h5::read_attr_double(st.get(), "wall_seconds", sctx);
    status_.stop_reason = h5::read_attr_string(st.get(), "stop_reason", sctx);
    if (status_.frames < 0) damaged(layout::kStatus, fmt::format("says frames = {}", status_.frames));
    if (!std::isfinite(status_.sim_time) || status_.sim_time < 0)
      damaged(layout::kStatus, fmt::format("says sim_time = {}", status_.sim_time));
  }

  void read_parameters() {
    if (!h5::exists(file_.get(), layout::kSceneToml))
      throw Error(fmt::format("{}: missing {}", ctx_, layout::kSceneToml));
    std::string text = h5::read_string_dataset(file_.get(), layout::kSceneToml, ctx_);
    scene_ = scene::parse_scene_text(text, fmt::format("{}:{}", ctx_, layout::kSceneToml));
    grid_ = FieldGrid::make(scene_.field_box, scene_.width, scene_.height);
  }

  // Opens a dataset, checks its trailing dimensions, returns its row count.
  hsize_t open_dataset(const std::string& path, const std::vector<hsize_t>& row_dims) {
    if (!h5::exists(file_.get(), path)) throw Error(fmt::format("{}: not a complete run file layout: missing {}", ctx_, path));
    Handle d(h5::check(H5Dopen2(file_.get(), path.c_str(), H5P_DEFAULT), ctx_, fmt::format("cannot open {}", path)));
    auto dims = h5::dataset_dims(d.get(), ctx_);
    bool ok = dims.size() == row_dims.size() + 1 && std::equal(row_dims.begin(), row_dims.end(), dims.begin() + 1);
    if (!ok) {
      std::string want = "[n]", got = "[";
      for (auto r : row_dims) want += fmt::format("[{}]", r);
      for (std::size_t k = 0; k < dims.size(); ++k) got += fmt::format("{}{}", k ? "][" : "", dims[k]);
      throw Error(fmt::format("{}: {} has shape {}], expected {}", ctx_, path, got, want));
    }
    if (const auto why = h5::implausible_storage(d.get(), file_bytes_); !why.empty()) damaged(path, why);
    // An extent larger than the file can unpack to is damage, and must not be allocated.
    Handle type(H5Dget_type(d.get()));
    double bytes = static_cast<double>(dims[0]) * static_cast<double>(type ? H5Tget_size(type.get()) : 1);
    for (auto r : row_dims) bytes *= static_cast<double>(r);
    if (bytes > h5::most_unpacked_bytes(file_bytes_))
      damaged(path, fmt::format("has {} rows ({:.3g} bytes), more than a file of {} bytes can hold", dims[0], bytes,
                                file_bytes_));
    datasets_.emplace(path, std::move(d));
    return dims[0];
  }

  void check_box() {
    const std::string edges = fmt::format("{}/box/edges", layout::kParticles);
    if (!h5::exists(file_.get(), edges)) return;
    Handle d(h5::check(H5Dopen2(file_.get(), edges.c_str(), H5P_DEFAULT), ctx_, fmt::format("cannot open {}", edges)));
    if (h5::dataset_dims(d.get(), ctx_) != std::vector<hsize_t>{2}) damaged(edges, "is not float64[2]");
    if (const auto why = h5::implausible_storage(d.get(), file_bytes_); !why.empty()) damaged(edges, why);
    double e[2] = {0, 0};
    read_rows(d.get(), H5T_NATIVE_DOUBLE, 0, 2, e);
    for (double v : e)
      if (!std::isfinite(v) || v <= 0) damaged(edges, fmt::format("= [{}, {}]: box edges must be positive", e[0], e[1]));
    if (e[0] != scene_.width || e[1] != scene_.height)
      damaged(edges, fmt::format("= [{}, {}] disagrees with the stored scene's box {} x {}", e[0], e[1], scene_.width,
                                 scene_.height));
  }

  template <class T>
  std::vector<T> read_all(const std::string& path, hid_t mem_type, hsize_t rows) {
    std::vector<T> v(rows);
    read_rows(dataset(path), mem_type, 0, rows, v.data());
    return v;
  }

  void read_layout() {
    const hsize_t ny = grid_.ny, nx = grid_.nx;
    n_ = static_cast<std::int64_t>(open_dataset(layout::kRadius, {}));
    const hsize_t n = static_cast<hsize_t>(n_);
    if (open_dataset(layout::kSpecies, {}) != n)
      throw Error(fmt::format("{}: {} and {} differ in length", ctx_, layout::kSpecies, layout::kRadius));
    if (n_ != scene_.n)
      throw Error(fmt::format("{}: {} holds {} disks but the scene says particles.n = {}", ctx_, layout::kRadius, n_, scene_.n));
    radius_ = read_all<double>(layout::kRadius, H5T_NATIVE_DOUBLE, n);
    species_ = read_all<int>(layout::kSpecies, H5T_NATIVE_INT, n);
    for (std::size_t i = 0; i < radius_.size(); ++i)
      if (!std::isfinite(radius_[i]) || radius_[i] <= 0 || radius_[i] > 0.5 * std::min(scene_.width, scene_.height))
        damaged(layout::kRadius, fmt::format("[{}] = {} is not a disk radius that fits the box", i, radius_[i]));
    const auto n_species = static_cast<int>(scene_.species.size());
    for (std::size_t i = 0; i < species_.size(); ++i)
      if (species_[i] < 0 || species_[i] >= n_species)
        damaged(layout::kSpecies, fmt::format("[{}] = {} is not a species of the scene (0..{})", i, species_[i],
                                              n_species - 1));
    check_box();

    const std::string grid_group = version_ >= 3 ? field_element("count") : std::string(layout::kFieldsV2);
    if (h5::exists(file_.get(), grid_group)) {
      Handle g(H5Gopen2(file_.get(), grid_group.c_str(), H5P_DEFAULT));
      auto fnx = h5::read_attr_int(g.get(), "nx", ctx_), fny = h5::read_attr_int(g.get(), "ny", ctx_);
      if (fnx != grid_.nx || fny != grid_.ny)
        throw Error(fmt::format("{}: {} is {}x{} but the scene gives a {}x{} grid", ctx_, grid_group, fnx, fny,
                                grid_.nx, grid_.ny));
    }

    // Every per-frame dataset: the stored frame count is the smallest extent.
    std::vector<std::pair<std::string, hsize_t>> per_frame;
    std::string steps = fmt::format("{}/step", layout::kCollisions), times = fmt::format("{}/time", layout::kCollisions);
    per_frame.emplace_back(steps, open_dataset(steps, {}));
    per_frame.emplace_back(times, open_dataset(times, {}));
    std::string coll = fmt::format("{}/value", layout::kCollisions);
    per_frame.emplace_back(coll, open_dataset(coll, {n}));
    for (auto name : layout::kSeriesNames) {
      std::string p = fmt::format("{}/{}/value", layout::kObservables, name);
      per_frame.emplace_back(p, open_dataset(p, {}));
    }
    std::string stress = fmt::format("{}/value", layout::kSystemStress);
    per_frame.emplace_back(stress, open_dataset(stress, version_ >= 3 ? std::vector<hsize_t>{2, 2} : std::vector<hsize_t>{4}));
    for (auto name : kFieldNames) {
      std::string p = field_path(name);
      per_frame.emplace_back(p, open_dataset(p, {ny, nx}));
    }
    hsize_t stored = per_frame.front().second;
    for (const auto& [p, rows] : per_frame) stored = std::min(stored, rows);
    if (status_.complete) {
      for (const auto& [p, rows] : per_frame)
        if (rows < static_cast<hsize_t>(status_.frames))
          throw Error(fmt::format("{}: truncated: {} has {} frames, status says {}", ctx_,
                                  p.substr(0, p.size() - (p.ends_with("/value") ? 6 : 0)), rows, status_.frames));
      stored = static_cast<hsize_t>(status_.frames);
    }
    // Rows past the last flush's status are not frames of this file.
    stored = std::min(stored, static_cast<hsize_t>(status_.frames));
    frames_ = static_cast<std::int64_t>(stored);
    frame_times_ = read_all<double>(times, H5T_NATIVE_DOUBLE, stored);
    for (std::size_t k = 0; k < frame_times_.size(); ++k)
      if (!std::isfinite(frame_times_[k]) || (k > 0 && !(frame_times_[k] > frame_times_[k - 1])))
        damaged(times, fmt::format("[{}] = {} is not a time after the previous frame's", k, frame_times_[k]));
    const auto frame_steps = read_all<std::int64_t>(steps, H5T_NATIVE_INT64, stored);
    for (std::size_t k = 0; k < frame_steps.size(); ++k)
      if (frame_steps[k] != static_cast<std::int64_t>(k))
        damaged(steps, fmt::format("[{}] = {} (frame steps must count 0, 1, 2, ...)", k, frame_steps[k]));

    // Trajectory frames: those whose step, position and velocity rows are all stored.
    std::string tstep = fmt::format("{}/step", layout::kPosition);
    hsize_t nt = open_dataset(tstep, {});
    nt = std::min(nt, open_dataset(fmt::format("{}/value", layout::kPosition), {n, 2}));
    nt = std::min(nt, open_dataset(fmt::format("{}/value", layout::kVelocity), {n, 2}));
    if (version_ >= 3 && (scene_.periodic_x || scene_.periodic_y)) {
      nt = std::min(nt, open_dataset(fmt::format("{}/value", layout::kImage), {n, 2}));
      images_ = true;
    }
    traj_frames_ = read_all<std::int64_t>(tstep, H5T_NATIVE_INT64, nt);
    for (std::size_t k = 0; k < traj_frames_.size(); ++k)
      if (traj_frames_[k] < 0 || (k > 0 && traj_frames_[k] <= traj_frames_[k - 1])) {
        // An unfinished file may hold rows written after its last flush: keep what precedes them.
        if (!status_.complete && traj_frames_[k - (k > 0)] < frames_) {
          traj_frames_.resize(k);
          break;
        }
        damaged(tstep, fmt::format("[{}] = {} is not a frame after the previous one", k, traj_frames_[k]));
      }
    while (!traj_frames_.empty() && traj_frames_.back() >= frames_) traj_frames_.pop_back();

    const std::string pairs = pairs_group();
    std::string pstep = fmt::format("{}/step", pairs), poff = fmt::format("{}/offset", pairs);
    hsize_t np = open_dataset(pstep, {});
    hsize_t noff = open_dataset(poff, {});
    hsize_t rows = open_dataset(fmt::format("{}/i", pairs), {});
    rows = std::min(rows, open_dataset(fmt::format("{}/j", pairs), {}));
    rows = std::min(rows, open_dataset(fmt::format("{}/count", pairs), {}));
    if (noff == 0) {
      if (!status_.complete && status_.frames == 0)
        throw Error(fmt::format("{}: holds no frame: the run that wrote it was killed before its first flush", ctx_));
      damaged(poff, "is empty (it must start with 0)");
    }
    np = std::min(np, noff - 1);
    pair_steps_ = read_all<std::int64_t>(pstep, H5T_NATIVE_INT64, np);
    pair_offsets_ = read_all<std::int64_t>(poff, H5T_NATIVE_INT64, np + 1);
    if (pair_offsets_[0] != 0) damaged(poff, fmt::format("[0] = {} (it must start with 0)", pair_offsets_[0]));
    for (std::size_t k = 1; k < pair_offsets_.size(); ++k)
      if (pair_offsets_[k] < pair_offsets_[k - 1])
        damaged(poff, fmt::format("[{}] = {} is below the previous offset {}", k, pair_offsets_[k], pair_offsets_[k - 1]));
    for (std::size_t k = 0; k < pair_steps_.size(); ++k)
      if (pair_steps_[k] < 0 || (k > 0 && pair_steps_[k] <= pair_steps_[k - 1]))
        damaged(pstep, fmt::format("[{}] = {} is not a frame after the previous one", k, pair_steps_[k]));
    // Keep only pair frames whose rows are all stored and that lie within the stored frames.
    while (!pair_steps_.empty() &&
           (pair_steps_.back() >= frames_ || pair_offsets_[pair_steps_.size()] > static_cast<std::int64_t>(rows))) {
      pair_steps_.pop_back();
      pair_offsets_.pop_back();
    }
    if (status_.complete) {
      auto expect = [&](std::int64_t every) { return every > 0 ? (frames_ + every - 1) / every : 0; };
      auto have_t = static_cast<std::int64_t>(traj_frames_.size()), want_t = expect(scene_.trajectory_every);
      if (have_t < want_t)
        throw Error(fmt::format("{}: truncated: {} has {} frames, status implies {}", ctx_, layout::kPosition, have_t, want_t));
      auto have_p = static_cast<std::int64_t>(pair_steps_.size()), want_p = expect(scene_.pairs_every);
      if (have_p < want_p)
        throw Error(fmt::format("{}: truncated: {} has {} frames, status implies {}", ctx_, pairs, have_p, want_p));
    }
  }
};

RunReader::RunReader(const fs::path& path) : impl_(std::make_unique<RunReaderImpl>(path)) {}
RunReader::~RunReader() = default;
RunReader::RunReader(RunReader&&) noexcept = default;

const fs::path& RunReader::path() const { return impl_->path_; }
const SceneDesc& RunReader::scene() const { return impl_->scene_; }
const RunStatus& RunReader::status() const { return impl_->status_; }
const Creator& RunReader::creator() const { return impl_->creator_; }
const FieldGrid& RunReader::grid() const { return impl_->grid_; }
std::int64_t RunReader::frame_count() const { return impl_->frames_; }
std::int64_t RunReader::particle_count() const { return impl_->n_; }
const std::vector<double>& RunReader::frame_times() const { return impl_->frame_times_; }
double RunReader::tau() const { return impl_->scene_.tau; }
const std::vector<double>& RunReader::radius() const { return impl_->radius_; }
const std::vector<int>& RunReader::species() const { return impl_->species_; }
const std::vector<std::int64_t>& RunReader::trajectory_frames() const { return impl_->traj_frames_; }
int RunReader::format_version() const { return impl_->version_; }
std::string RunReader::field_dataset(std::string_view name) const { return impl_->field_path(name); }

std::vector<float> RunReader::read_field(std::string_view name, std::int64_t first, std::int64_t count) const {
  std::string p = impl_->field_path(name);
  if (first < 0 || count < 0 || first + count > impl_->frames_)
    throw Error(fmt::format("{}: field frames [{}, {}) out of range (the file holds {} frames)", impl_->ctx_, first,
                            first + count, impl_->frames_));
  std::vector<float> out(static_cast<std::size_t>(count) * impl_->grid_.size());
  impl_->read_rows(impl_->dataset(p), H5T_NATIVE_FLOAT, first, count, out.data());
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!std::isfinite(out[k]))
      impl_->damaged(p, fmt::format("frame {} box {} = {} is not finite", first + static_cast<std::int64_t>(k / impl_->grid_.size()),
                                    k % impl_->grid_.size(), out[k]));
  return out;
}

std::vector<Vec2> RunReader::read_positions(std::int64_t frame) const {
  return impl_->read_vectors(layout::kPosition, frame);
}
std::vector<Vec2> RunReader::read_velocities(std::int64_t frame) const {
  return impl_->read_vectors(layout::kVelocity, frame);
}

bool RunReader::has_images() const { return impl_->images_; }

std::vector<std::array<std::int32_t, 2>> RunReader::read_images(std::int64_t frame) const {
  const std::string p = fmt::format("{}/value", layout::kImage);
  if (!impl_->images_)
    throw Error(fmt::format("{}: no {} (a run {}has no periodic images)", impl_->ctx_, p,
                            impl_->version_ >= 3 ? "without periodic axes " : "of layout version 2 "));
  const std::int64_t k = impl_->trajectory_index(frame);
  std::vector<std::array<std::int32_t, 2>> out(static_cast<std::size_t>(impl_->n_));
  impl_->read_rows(impl_->dataset(p), H5T_NATIVE_INT32, k, 1, out.data());
  const bool wraps[2] = {impl_->scene_.periodic_x, impl_->scene_.periodic_y};
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int a = 0; a < 2; ++a)
      if (!wraps[a] && out[i][a] != 0)
        impl_->damaged(p, fmt::format("frame {} disk {} crossed {} images along the non-periodic {} axis", frame, i,
                                      out[i][a], a ? "y" : "x"));
  return out;
}

std::vector<std::uint32_t> RunReader::read_collisions(std::int64_t frame) const {
  impl_->check_frame(frame);
  std::vector<std::uint32_t> out(static_cast<std::size_t>(impl_->n_));
  impl_->read_rows(impl_->dataset(fmt::format("{}/value", layout::kCollisions)), H5T_NATIVE_UINT32, frame, 1, out.data());
  return out;
}

bool RunReader::has_pairs(std::int64_t frame) const { return impl_->pair_index(frame) >= 0; }

std::vector<PairCount> RunReader::read_pairs(std::int64_t frame) const {
  impl_->check_frame(frame);
  std::int64_t k = impl_->pair_index(frame);
  if (k < 0) return {};
  std::int64_t a = impl_->pair_offsets_[k], b = impl_->pair_offsets_[k + 1];
  const auto n = static_cast<std::size_t>(b - a);
  std::vector<std::uint32_t> col[3];
  const char* names[3] = {"i", "j", "count"};
  for (int c = 0; c < 3; ++c) {
    col[c].resize(n);
    impl_->read_rows(impl_->dataset(fmt::format("{}/{}", impl_->pairs_group(), names[c])), H5T_NATIVE_UINT32, a, b - a,
                  col[c].data());
  }
  std::vector<PairCount> out(n);
  const auto disks = static_cast<std::uint64_t>(impl_->n_);
  for (std::size_t r = 0; r < n; ++r) {
    out[r] = {col[0][r], col[1][r], col[2][r]};
    if (!(out[r].i < out[r].j && out[r].j < disks))
      impl_->damaged(fmt::format("{}/i, j", impl_->pairs_group()),
                     fmt::format("row {} of frame {} is the pair ({}, {}), not i < j < {}", a + static_cast<std::int64_t>(r),
                                 frame, out[r].i, out[r].j, disks));
  }
  return out;
}

std::vector<double> RunReader::read_series(std::string_view name) const {
  for (auto s : layout::kSeriesNames) {
    if (s != name) continue;
    std::vector<double> out(static_cast<std::size_t>(impl_->frames_));
    const std::string p = fmt::format("{}/{}/value", layout::kObservables, name);
    impl_->read_rows(impl_->dataset(p), H5T_NATIVE_DOUBLE, 0, impl_->frames_, out.data());
    for (std::size_t k = 0; k < out.size(); ++k)
      if (!std::isfinite(out[k])) impl_->damaged(p, fmt::format("frame {} = {} is not finite", k, out[k]));
    return out;
  }
  throw Error(fmt::format("{}: '{}' is not a stored series", impl_->ctx_, name));
}

std::vector<double> RunReader::read_system_stress() const {
  std::vector<double> out(4 * static_cast<std::size_t>(impl_->frames_));
  const std::string p = fmt::format("{}/value", layout::kSystemStress);
  impl_->read_rows(impl_->dataset(p), H5T_NATIVE_DOUBLE, 0, impl_->frames_, out.data());
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!std::isfinite(out[k])) impl_->damaged(p, fmt::format("frame {} = {} is not finite", k / 4, out[k]));
  return out;
}

Frame RunReader::read_frame(std::int64_t frame) const {
  impl_->check_frame(frame);
  Frame f;
  f.index = frame;
  f.time = impl_->frame_times_[frame];
  f.tau = impl_->scene_.tau;
  f.grid = impl_->grid_;
  if (std::binary_search(impl_->traj_frames_.begin(), impl_->traj_frames_.end(), frame)) {
    f.position = read_positions(frame);
    f.velocity = read_velocities(frame);
  }
  f.collisions = read_collisions(frame);
  f.pairs = read_pairs(frame);
  std::vector<double>* fields[] = {&f.fields.count, &f.fields.vx,  &f.fields.vy,  &f.fields.phi, &f.fields.sxx,
                                   &f.fields.sxy,   &f.fields.syx, &f.fields.syy, &f.fields.ncoll};
  for (std::size_t k = 0; k < std::size(kFieldNames); ++k) {
    auto v = read_field(kFieldNames[k], frame, 1);
    fields[k]->assign(v.begin(), v.end());
  }
  double values[std::size(layout::kSeriesNames)];
  for (std::size_t k = 0; k < std::size(layout::kSeriesNames); ++k) {
    const std::string p = fmt::format("{}/{}/value", layout::kObservables, layout::kSeriesNames[k]);
    impl_->read_rows(impl_->dataset(p), H5T_NATIVE_DOUBLE, frame, 1, &values[k]);
    // Counts become integers below: a value no count can be must not reach the cast.
    const bool count = k >= 2;
    if (!std::isfinite(values[k]) || (count && !(values[k] >= 0 && values[k] < 1.8e19)))
      impl_->damaged(p, fmt::format("frame {} = {} is not {}", frame, values[k], count ? "a count" : "finite"));
  }
  Diagnostics& d = f.diag;
  d.kinetic_energy = values[0];
  d.potential_energy = values[1];
  d.events = static_cast<std::uint64_t>(values[2]);
  d.collisions = static_cast<std::uint64_t>(values[3]);
  d.wall_collisions = static_cast<std::uint64_t>(values[4]);
  d.exits = static_cast<std::uint64_t>(values[5]);
  d.reflections = static_cast<std::uint64_t>(values[6]);
  d.reinsertions = static_cast<std::uint64_t>(values[7]);
  d.window_collisions = static_cast<std::uint64_t>(values[8]);
  impl_->read_rows(impl_->dataset(fmt::format("{}/value", layout::kSystemStress)), H5T_NATIVE_DOUBLE, frame, 1, d.stress);
  return f;
}

}  // namespace hopperflow::io
