// RunWriter: Frames -> H5MD run file (layout: io/RUNFILE.md).
#include "io/run_writer.h"

#include <fmt/core.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <system_error>

#include "core/build_info.h"
#include "core/error.h"
#include "io/h5.h"
#include "io/layout.h"
#include "io/output_claim.h"
#include "io/undo_journal.h"
#include "scene/scene_values.h"

namespace hopperflow::io {
namespace fs = std::filesystem;
using h5::Handle;

namespace {

// An extendible dataset [rows][row_dims...] that buffers appended rows and
// writes them in blocks (one HDF5 write per block, not per frame).
class AppendColumn {
 public:
  AppendColumn() = default;
  AppendColumn(hid_t parent, const char* name, hid_t mem_type, hid_t file_type,
               std::vector<hsize_t> row_dims, const std::string& ctx)
      : mem_type_(mem_type), row_dims_(std::move(row_dims)), ctx_(ctx) {
    elem_size_ = H5Tget_size(mem_type);
    row_elems_ = 1;
    for (auto d : row_dims_) row_elems_ *= d;
    std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{1};
    dims.insert(dims.end(), row_dims_.begin(), row_dims_.end());
    max.insert(max.end(), row_dims_.begin(), row_dims_.end());
    // Chunk: as many whole rows as fit in kChunkBytes; split a row that alone is larger.
    std::size_t row_bytes = std::max<std::size_t>(row_elems_ * elem_size_, 1);
    chunk[0] = std::clamp<hsize_t>(layout::kChunkBytes / row_bytes, 1, 4096);
    std::size_t inner_bytes = elem_size_;
    for (std::size_t k = row_dims_.size(); k-- > 0;) {
      hsize_t fit = std::max<hsize_t>(1, layout::kChunkBytes / inner_bytes);
      chunk.insert(chunk.begin() + 1, std::clamp<hsize_t>(row_dims_[k], 1, fit));
      inner_bytes *= chunk[1];
    }
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()));
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), layout::kDeflateLevel);
    H5Pset_obj_track_times(dcpl.get(), false);
    dset_ = Handle(h5::check(H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                             ctx_, fmt::format("cannot create dataset {}", name)));
  }

  // An existing dataset of the file, to be continued after its first `rows`
  // rows (cut()): throws Error if it has another shape or fewer rows.
  AppendColumn(hid_t parent, const char* name, hid_t mem_type, std::vector<hsize_t> row_dims, hsize_t rows,
               const std::string& ctx)
      : mem_type_(mem_type), row_dims_(std::move(row_dims)), ctx_(ctx) {
    elem_size_ = H5Tget_size(mem_type);
    row_elems_ = 1;
    for (auto d : row_dims_) row_elems_ *= d;
    dset_ = Handle(h5::check(H5Dopen2(parent, name, H5P_DEFAULT), ctx_, fmt::format("cannot open dataset {}", name)));
    const std::vector<hsize_t> dims = h5::dataset_dims(dset_.get(), ctx_);
    if (dims.size() != row_dims_.size() + 1 || !std::equal(row_dims_.begin(), row_dims_.end(), dims.begin() + 1))
      throw Error(fmt::format("{}: dataset {} has another shape than this run's", ctx_, name));
    if (dims[0] < rows)
      throw Error(fmt::format("{}: dataset {} holds {} rows, the checkpoint needs {} (the file lost frames it had "
                              "flushed, or the checkpoint is another file's)",
                              ctx_, name, dims[0], rows));
    written_ = rows;
  }
  // Drops the rows after the first written_ (a resumed run writes them again).
  void cut() {
    std::vector<hsize_t> dims{written_};
    dims.insert(dims.end(), row_dims_.begin(), row_dims_.end());
    h5::check_status(H5Dset_extent(dset_.get(), dims.data()), ctx_, "cannot cut a dataset back to the checkpoint");
  }
  hsize_t rows() const { return written_ + buffered_; }

  void append(const void* rows, std::size_t n_rows) {
    const char* p = static_cast<const char*>(rows);
    buffer_.insert(buffer_.end(), p, p + n_rows * row_elems_ * elem_size_);
    buffered_ += n_rows;
    if (buffer_.size() > 8 * layout::kChunkBytes) flush();
  }
  template <class T>
  void append_value(T v) { append(&v, 1); }

  void flush() {
    if (buffered_ == 0) return;
    std::vector<hsize_t> dims{written_ + buffered_}, start{written_}, count{buffered_};
    dims.insert(dims.end(), row_dims_.begin(), row_dims_.end());
    count.insert(count.end(), row_dims_.begin(), row_dims_.end());
    start.resize(dims.size(), 0);
    h5::check_status(H5Dset_extent(dset_.get(), dims.data()), ctx_, "cannot extend a dataset (disk full?)");
    Handle file_space(h5::check(H5Dget_space(dset_.get()), ctx_, "cannot get a dataset's space"));
    h5::check_status(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                     ctx_, "cannot select rows to write");
    Handle mem_space(h5::check(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), ctx_,
                               "cannot make a dataspace"));
    h5::check_status(H5Dwrite(dset_.get(), mem_type_, mem_space.get(), file_space.get(), H5P_DEFAULT, buffer_.data()),
                     ctx_, "cannot write (disk full?)");
    written_ += buffered_;
    buffered_ = 0;
    buffer_.clear();
  }
  hid_t id() const { return dset_.get(); }
  // Closes the dataset, checking that HDF5 could write out what it cached.
  void close() { h5::close(dset_, ctx_); }
  // Forgets the dataset without closing it (after a failed write, see abandon()).
  void forget() { dset_.release(); }

 private:
  Handle dset_;
  hid_t mem_type_ = H5I_INVALID_HID;
  std::vector<hsize_t> row_dims_;
  std::size_t elem_size_ = 0, row_elems_ = 0;
  std::vector<char> buffer_;
  hsize_t written_ = 0, buffered_ = 0;
  std::string ctx_;
};

// One H5MD time-dependent element: group with value, and step/time either
// owned or hard links to another element's (same frames).
struct Element {
  Handle group;
  AppendColumn value;
};

}  // namespace

class RunWriterImpl {
 public:
  RunWriterImpl(const fs::path& path, const SceneDesc& scene, const std::vector<double>& radius,
                const std::vector<int>& species, bool force, const Author& author)
      : path_(path), part_(path.string() + ".part"), scene_(scene), ctx_(part_.string()),
        n_(radius.size()), grid_(FieldGrid::make(scene.field_box, scene.width, scene.height)), author_(author) {
    h5::silence_errors();
    if (species.size() != radius.size())
      throw Error(fmt::format("{}: {} radii but {} species", ctx_, radius.size(), species.size()));
    claim_.emplace(path, force);  // before anything on disk is touched
    file_ = Handle(h5::check(H5Fcreate(part_.string().c_str(), H5F_ACC_TRUNC, file_creation().get(),
                                       file_access().get()),
                             ctx_, "cannot create run file"));
    guarded([&] {
      write_header(radius, species);
      create_elements();
      flush_columns();
      write_status(false, RunStatus{});
      flush_file();
    });
  }

  RunWriterImpl(const fs::path& path, const SceneDesc& scene, std::size_t disks, const WriterState& w)
      : path_(path), part_(path.string() + ".part"), scene_(scene), ctx_(part_.string()), n_(disks),
        grid_(FieldGrid::make(scene.field_box, scene.width, scene.height)) {
    h5::silence_errors();
    // A kill inside a flush: first back to the last completed flush (then the claim's lock is ours).
    undo_journal::recover(part_);
    claim_.emplace(path, OutputClaim::Resume{});
    file_ = Handle(h5::check(H5Fopen(part_.string().c_str(), H5F_ACC_RDWR, file_access().get()), ctx_,
                             "cannot open the run file to resume it"));
    open_elements(w);  // only reads: a refused file is closed unchanged
    guarded([&] { cut_columns(); });
  }

  WriterState checkpoint() {
    if (!file_ || failed_) throw Error(fmt::format("{}: checkpoint of a closed or failed run file", ctx_));
    guarded([&] {
      flush();
      // The frames must be on disk before a checkpoint names them (fsync of
      // any descriptor of the file writes its pages out).
      const int fd = ::open(part_.c_str(), O_RDONLY | O_CLOEXEC);
      const bool synced = fd >= 0 && ::fsync(fd) == 0;
      const int err = errno;
      if (fd >= 0) ::close(fd);
      if (!synced) throw Error(fmt::format("{}: cannot sync: {}", ctx_, std::strerror(err)));
    });
    WriterState w;
    w.frames = frames_;
    w.pair_total = pair_total_;
    w.last_time = last_.sim_time;
    w.last_events = last_.events;
    w.last_collisions = last_.collisions;
    w.image_count = image_count_;
    w.last_position = last_position_;
    return w;
  }

  ~RunWriterImpl() {
    if (!file_) return;
    try {
      RunStatus st;
      st.stop_reason = "writer closed before the run finished";
      close_incomplete(st);
    } catch (...) {  // a destructor must not throw; the .part stays as last flushed
    }
  }

  void append(const Frame& f) {
    if (!file_) throw Error(fmt::format("{}: append after the run file was closed", ctx_));
    if (failed_) throw Error(fmt::format("{}: append after a failed write", ctx_));
    guarded([&] { append_checked(f); });
  }

  void append_checked(const Frame& f) {
    if (f.index != frames_)
      throw Error(fmt::format("{}: frame {} appended, expected frame {}", ctx_, f.index, frames_));
    if (f.collisions.size() != n_ || f.grid.nx != grid_.nx || f.grid.ny != grid_.ny)
      throw Error(fmt::format("{}: frame {} has {} disks and a {}x{} grid, the run has {} and {}x{}", ctx_, f.index,
                              f.collisions.size(), f.grid.nx, f.grid.ny, n_, grid_.nx, grid_.ny));
    frame_step_.append_value<std::int64_t>(f.index);
    frame_time_.append_value<double>(f.time);
    collisions_.value.append(f.collisions.data(), 1);

    const Diagnostics& d = f.diag;
    const double series[] = {d.kinetic_energy,
                             d.potential_energy,
                             static_cast<double>(d.events),
                             static_cast<double>(d.collisions),
                             static_cast<double>(d.wall_collisions),
                             static_cast<double>(d.exits),
                             static_cast<double>(d.reflections),
                             static_cast<double>(d.reinsertions),
                             static_cast<double>(d.window_collisions)};
    for (std::size_t k = 0; k < series_.size(); ++k) series_[k].value.append_value(series[k]);
    stress_.value.append(d.stress, 1);

    const std::vector<double>* fields[] = {&f.fields.count, &f.fields.vx,  &f.fields.vy,
                                           &f.fields.phi,   &f.fields.sxx, &f.fields.sxy,
                                           &f.fields.syx,   &f.fields.syy, &f.fields.ncoll};
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      if (fields[k]->size() != grid_.size())
        throw Error(fmt::format("{}: frame {}: field {} has {} values, grid has {}", ctx_, f.index,
                                kFieldNames[k], fields[k]->size(), grid_.size()));
      scratch_.assign(fields[k]->begin(), fields[k]->end());
      fields_[k].value.append(scratch_.data(), 1);
    }

    if (periodic() && f.position.size() == n_) track_images(f);
    if (f.index % scene_.trajectory_every == 0) append_trajectory(f);
    if (scene_.pairs_every > 0 && f.index % scene_.pairs_every == 0) append_pairs(f);

    ++frames_;
    last_ = {f.time + f.tau, d.events, d.collisions};
    if (frames_ % layout::kFlushEveryFrames == 0) flush();
  }

  void finish(const RunStatus& status) {
    if (!file_) throw Error(fmt::format("{}: finish after the run file was closed", ctx_));
    if (failed_) throw Error(fmt::format("{}: not complete: an earlier write failed", ctx_));
    guarded([&] { close_with(status, true); });
    claim_->commit();
  }

  // After a failed write nothing more is written: the .part keeps what its
  // last successful flush stored and is never renamed.
  void close_incomplete(const RunStatus& status) {
    if (!file_) return;
    if (failed_) return abandon();
    guarded([&] { close_with(status, false); });
  }

  const fs::path& temp_path() const { return part_; }

 private:
  // Free space is never reused and metadata is written only at a flush, so
  // a kill between flushes leaves the last flushed state intact; the undo
  // journal restores it after a kill inside a flush (docs/run-file.md).
  static Handle file_creation() {
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
    H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, false, 1);
    return fcpl;
  }
  static Handle file_access() {
    Handle fapl = undo_journal::file_access();
    H5Pset_file_locking(fapl.get(), false, true);  // OutputClaim holds the lock
    H5AC_cache_config_t mdc{};
    mdc.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    H5Pget_mdc_config(fapl.get(), &mdc);
    mdc.evictions_enabled = false;
    mdc.incr_mode = H5C_incr__off;
    mdc.flash_incr_mode = H5C_flash_incr__off;
    mdc.decr_mode = H5C_decr__off;
    H5Pset_mdc_config(fapl.get(), &mdc);
    return fapl;
  }

  // Runs `write`; on any failure marks the writer failed and rethrows.
  template <class F>
  void guarded(F&& write) {
    try {
      write();
    } catch (...) {
      failed_ = true;
      abandon();
      throw;
    }
  }

  // After a failed write: forget every handle without closing it. Closing
  // would make HDF5 write its caches once more over the last flushed state
  // (and HDF5 1.10 crashes at exit after a failed file close); the process
  // keeps the ids and the OS closes the file.
  void abandon() {
    for (Element* e : {&collisions_, &position_, &velocity_, &image_, &stress_}) e->group.release(), e->value.forget();
    for (auto& e : series_) e.group.release(), e.value.forget();
    for (auto& e : fields_) e.group.release(), e.value.forget();
    for (AppendColumn* c : {&frame_step_, &frame_time_, &traj_step_, &traj_time_, &pair_step_, &pair_offset_, &pair_i_,
                            &pair_j_, &pair_count_})
      c->forget();
    pairs_group_.release();
    file_.release();
  }

  void write_header(const std::vector<double>& radius, const std::vector<int>& species) {
    hid_t f = file_.get();
    {
      Handle h5md = h5::create_group(f, "h5md", ctx_);
      h5::write_attr(h5md.get(), "version", std::vector<int>{1, 1}, ctx_);
      Handle author = h5::create_group(h5md.get(), "author", ctx_);
      h5::write_attr(author.get(), "name", std::string_view(author_.name), ctx_);
      if (!author_.email.empty()) h5::write_attr(author.get(), "email", std::string_view(author_.email), ctx_);
      Handle creator = h5::create_group(h5md.get(), "creator", ctx_);
      h5::write_attr(creator.get(), "name", std::string_view("hopperflow"), ctx_);
      const BuildInfo& build = build_info();
      const std::string version = version_with_commit(build);
      h5::write_attr(creator.get(), "version", std::string_view(version), ctx_);
      // Trajectories change at round-off with the engine: the exact sources and flags.
      h5::write_attr(creator.get(), "commit", build.commit, ctx_);
      h5::write_attr(creator.get(), "dirty", build.dirty ? 1 : 0, ctx_);
      h5::write_attr(creator.get(), "build_flags", build.flags, ctx_);
      Handle modules = h5::create_group(h5md.get(), "modules", ctx_);
      Handle units = h5::create_group(modules.get(), "units", ctx_);
      h5::write_attr(units.get(), "version", std::vector<int>{1, 0}, ctx_);
      h5::write_attr(units.get(), "system", std::string_view(layout::kUnitSystem), ctx_);
    }
    Handle particles_root = h5::create_group(f, "particles", ctx_);
    Handle particles = h5::create_group(particles_root.get(), "hopper", ctx_);
    {
      Handle box = h5::create_group(particles.get(), "box", ctx_);
      h5::write_attr(box.get(), "dimension", 2, ctx_);
      h5::write_attr(box.get(), "boundary",
                     std::vector<std::string>{scene_.periodic_x ? "periodic" : "none",
                                              scene_.periodic_y ? "periodic" : "none"},
                     ctx_);
      double edges[2] = {scene_.width, scene_.height};
      h5::write_dataset(box.get(), "edges", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {2}, edges, ctx_);
      set_unit(box.get(), "edges", layout::kUnitLength);
    }
    h5::write_dataset(particles.get(), "radius", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n_}, radius.data(), ctx_);
    set_unit(particles.get(), "radius", layout::kUnitLength);
    h5::write_dataset(particles.get(), "species", H5T_NATIVE_INT, H5T_STD_I32LE, {n_}, species.data(), ctx_);

    Handle params = h5::create_group(f, "parameters", ctx_);
    h5::write_attr(params.get(), "seed", static_cast<std::uint64_t>(scene_.seed), ctx_);
    const std::string text = RunWriter::stored_scene_text(scene_);
    h5::write_string_dataset(params.get(), "scene_toml", text, ctx_);
    Handle values = h5::create_group(params.get(), "scene", ctx_);
    for (const auto& [key, value] : scene::scene_values(scene_)) {
      const char* k = key.c_str();
      std::visit([&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) h5::write_attr(values.get(), k, int{v}, ctx_);
        else if constexpr (std::is_same_v<T, std::string>) h5::write_attr(values.get(), k, std::string_view(v), ctx_);
        else h5::write_attr(values.get(), k, v, ctx_);
      }, value);
    }
    h5::create_group(params.get(), "status", ctx_);
  }

  // The H5MD units module's `unit` attribute on dataset `name` of `parent`.
  void set_unit(hid_t parent, const char* name, const char* unit) {
    Handle d(h5::check(H5Dopen2(parent, name, H5P_DEFAULT), ctx_, fmt::format("cannot open dataset {}", name)));
    h5::write_attr(d.get(), "unit", std::string_view(unit), ctx_);
  }

  Element make_element(const char* group_path, hid_t mem, hid_t file_type, std::vector<hsize_t> row_dims,
                       const char* steps_from, const char* unit = nullptr) {
    Element e;
    e.group = h5::create_group(file_.get(), group_path, ctx_);
    e.value = AppendColumn(e.group.get(), "value", mem, file_type, std::move(row_dims), ctx_);
    if (unit) h5::write_attr(e.value.id(), "unit", std::string_view(unit), ctx_);
    if (steps_from) {
      std::string from(steps_from);
      h5::check_status(H5Lcreate_hard(file_.get(), (from + "/step").c_str(), e.group.get(), "step", H5P_DEFAULT, H5P_DEFAULT),
                       ctx_, "cannot link step");
      h5::check_status(H5Lcreate_hard(file_.get(), (from + "/time").c_str(), e.group.get(), "time", H5P_DEFAULT, H5P_DEFAULT),
                       ctx_, "cannot link time");
    }
    return e;
  }

  // The resumed file's elements, each to be continued after the checkpoint's rows.
  void open_elements(const WriterState& w) {
    const hsize_t n = n_, ny = grid_.ny, nx = grid_.nx;
    const auto frames = static_cast<hsize_t>(w.frames);
    const auto every = [&](std::int64_t k) { return k > 0 ? (frames + k - 1) / static_cast<hsize_t>(k) : 0; };
    const hsize_t traj = every(scene_.trajectory_every), pairs = every(scene_.pairs_every);
    auto open_group = [&](const char* p) {
      return Handle(h5::check(H5Gopen2(file_.get(), p, H5P_DEFAULT), ctx_, fmt::format("cannot open group {}", p)));
    };
    auto open_element = [&](const char* p, hid_t mem, std::vector<hsize_t> row_dims, hsize_t rows) {
      Element e;
      e.group = open_group(p);
      e.value = AppendColumn(e.group.get(), "value", mem, std::move(row_dims), rows, ctx_);
      return e;
    };
    collisions_ = open_element(layout::kCollisions, H5T_NATIVE_UINT32, {n}, frames);
    frame_step_ = AppendColumn(collisions_.group.get(), "step", H5T_NATIVE_INT64, {}, frames, ctx_);
    frame_time_ = AppendColumn(collisions_.group.get(), "time", H5T_NATIVE_DOUBLE, {}, frames, ctx_);
    position_ = open_element(layout::kPosition, H5T_NATIVE_FLOAT, {n, 2}, traj);
    traj_step_ = AppendColumn(position_.group.get(), "step", H5T_NATIVE_INT64, {}, traj, ctx_);
    traj_time_ = AppendColumn(position_.group.get(), "time", H5T_NATIVE_DOUBLE, {}, traj, ctx_);
    velocity_ = open_element(layout::kVelocity, H5T_NATIVE_FLOAT, {n, 2}, traj);
    if (periodic()) {
      image_ = open_element(layout::kImage, H5T_NATIVE_INT32, {n, 2}, traj);
      if (w.image_count.size() != 2 * n_ || w.last_position.size() != (frames > 0 ? n_ : 0))
        throw Error(fmt::format("{}: the checkpoint's periodic images are not for {} disks", ctx_, n_));
    }
    image_count_ = w.image_count;
    last_position_ = w.last_position;
    for (auto name : layout::kSeriesNames) {
      std::string p = fmt::format("{}/{}", layout::kObservables, name);
      series_.push_back(open_element(p.c_str(), H5T_NATIVE_DOUBLE, {}, frames));
    }
    stress_ = open_element(layout::kSystemStress, H5T_NATIVE_DOUBLE, {2, 2}, frames);
    for (auto name : kFieldNames) {
      std::string p = fmt::format("{}{}", layout::kFieldPrefix, name);
      fields_.push_back(open_element(p.c_str(), H5T_NATIVE_FLOAT, {ny, nx}, frames));
    }
    pairs_group_ = open_group(layout::kPairs);
    const auto pair_rows = static_cast<hsize_t>(w.pair_total);
    pair_step_ = AppendColumn(pairs_group_.get(), "step", H5T_NATIVE_INT64, {}, pairs, ctx_);
    pair_offset_ = AppendColumn(pairs_group_.get(), "offset", H5T_NATIVE_INT64, {}, pairs + 1, ctx_);
    pair_i_ = AppendColumn(pairs_group_.get(), "i", H5T_NATIVE_UINT32, {}, pair_rows, ctx_);
    pair_j_ = AppendColumn(pairs_group_.get(), "j", H5T_NATIVE_UINT32, {}, pair_rows, ctx_);
    pair_count_ = AppendColumn(pairs_group_.get(), "count", H5T_NATIVE_UINT32, {}, pair_rows, ctx_);
    frames_ = w.frames;
    pair_total_ = w.pair_total;
    last_ = {w.last_time, w.last_events, w.last_collisions};
    // The frames the checkpoint names must be this file's: the last one's end
    // time, event count and pair total agree.
    if (frames > 0) {
      double t = 0, events = 0;
      h5::read_rows(frame_time_.id(), H5T_NATIVE_DOUBLE, frames - 1, 1, &t, ctx_);
      h5::read_rows(series_[2].value.id(), H5T_NATIVE_DOUBLE, frames - 1, 1, &events, ctx_);
      // (A frame's end is its start plus its own tau, which round-off may set a last bit off scene.tau.)
      if (!(std::abs(t + scene_.tau - w.last_time) <= 1e-9 * std::max(1.0, w.last_time)) ||
          events != static_cast<double>(w.last_events))
        throw Error(fmt::format("{}: frame {} ends at t = {} with {} events, its checkpoint says t = {} with {}: the "
                                "checkpoint belongs to another run file",
                                ctx_, frames - 1, t + scene_.tau, events, w.last_time, w.last_events));
    }
    std::int64_t offset = 0;
    h5::read_rows(pair_offset_.id(), H5T_NATIVE_INT64, pairs, 1, &offset, ctx_);
    if (offset != w.pair_total)
      throw Error(fmt::format("{}: {} pair rows up to frame {}, its checkpoint says {}: the checkpoint belongs to "
                              "another run file", ctx_, offset, frames, w.pair_total));
  }

  void cut_columns() {
    for (AppendColumn* c : {&frame_step_, &frame_time_, &collisions_.value, &position_.value, &velocity_.value,
                            &traj_step_, &traj_time_, &stress_.value, &pair_step_, &pair_offset_, &pair_i_, &pair_j_,
                            &pair_count_})
      c->cut();
    if (periodic()) image_.value.cut();
    for (auto& e : series_) e.value.cut();
    for (auto& e : fields_) e.value.cut();
  }

  void create_elements() {
    const hsize_t n = n_, ny = grid_.ny, nx = grid_.nx;
    // Per-frame step/time live in the collisions element; every per-frame element links to them.
    collisions_ = make_element(layout::kCollisions, H5T_NATIVE_UINT32, H5T_STD_U32LE, {n}, nullptr);
    frame_step_ = AppendColumn(collisions_.group.get(), "step", H5T_NATIVE_INT64, H5T_STD_I64LE, {}, ctx_);
    frame_time_ = AppendColumn(collisions_.group.get(), "time", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {}, ctx_);
    h5::write_attr(frame_time_.id(), "unit", std::string_view(layout::kUnitTime), ctx_);

    position_ = make_element(layout::kPosition, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, {n, 2}, nullptr, layout::kUnitLength);
    traj_step_ = AppendColumn(position_.group.get(), "step", H5T_NATIVE_INT64, H5T_STD_I64LE, {}, ctx_);
    traj_time_ = AppendColumn(position_.group.get(), "time", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {}, ctx_);
    h5::write_attr(traj_time_.id(), "unit", std::string_view(layout::kUnitTime), ctx_);
    velocity_ = make_element(layout::kVelocity, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, {n, 2}, layout::kPosition,
                             layout::kUnitVelocity);
    if (periodic()) {
      image_ = make_element(layout::kImage, H5T_NATIVE_INT32, H5T_STD_I32LE, {n, 2}, layout::kPosition);
      image_count_.assign(2 * n_, 0);
    }

    Handle obs = h5::create_group(file_.get(), layout::kObservables, ctx_);
    for (auto name : layout::kSeriesNames) {
      std::string p = fmt::format("{}/{}", layout::kObservables, name);
      const bool energy = name == "kinetic_energy" || name == "potential_energy";
      series_.push_back(make_element(p.c_str(), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {}, layout::kCollisions,
                                     energy ? layout::kUnitEnergy : nullptr));
    }
    stress_ = make_element(layout::kSystemStress, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {2, 2}, layout::kCollisions,
                           layout::kUnitStress);

    for (auto name : kFieldNames) {
      std::string p = fmt::format("{}{}", layout::kFieldPrefix, name);
      fields_.push_back(make_element(p.c_str(), H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, {ny, nx}, layout::kCollisions,
                                     field_unit(name)));
      // The grid, on every field so a reader of one observable needs nothing else.
      hid_t g = fields_.back().group.get();
      h5::write_attr(g, "box", grid_.box, ctx_);
      h5::write_attr(g, "nx", std::int64_t{grid_.nx}, ctx_);
      h5::write_attr(g, "ny", std::int64_t{grid_.ny}, ctx_);
      h5::write_attr(g, "width", grid_.width, ctx_);
      h5::write_attr(g, "height", grid_.height, ctx_);
    }

    Handle project = h5::create_group(file_.get(), layout::kProject, ctx_);
    pairs_group_ = h5::create_group(file_.get(), layout::kPairs, ctx_);
    pair_step_ = AppendColumn(pairs_group_.get(), "step", H5T_NATIVE_INT64, H5T_STD_I64LE, {}, ctx_);
    pair_offset_ = AppendColumn(pairs_group_.get(), "offset", H5T_NATIVE_INT64, H5T_STD_I64LE, {}, ctx_);
    // Three columns rather than [rows][3]: shuffle + deflate then pack them far smaller (docs/run-file.md).
    pair_i_ = AppendColumn(pairs_group_.get(), "i", H5T_NATIVE_UINT32, H5T_STD_U32LE, {}, ctx_);
    pair_j_ = AppendColumn(pairs_group_.get(), "j", H5T_NATIVE_UINT32, H5T_STD_U32LE, {}, ctx_);
    pair_count_ = AppendColumn(pairs_group_.get(), "count", H5T_NATIVE_UINT32, H5T_STD_U32LE, {}, ctx_);
    pair_offset_.append_value<std::int64_t>(0);
  }

  bool periodic() const { return scene_.periodic_x || scene_.periodic_y; }

  static const char* field_unit(std::string_view name) {
    if (name == "vx" || name == "vy") return layout::kUnitVelocity;
    if (name.size() == 3 && name[0] == 's') return layout::kUnitStress;
    return nullptr;  // count, phi, ncoll: pure numbers
  }

  // Periodic images: a disk whose wrapped position jumps by more than half the
  // box between two frames crossed that edge (a disk moves far less than L/2
  // in one window of a dense flow).
  void track_images(const Frame& f) {
    const double len[2] = {scene_.width, scene_.height};
    const bool wraps[2] = {scene_.periodic_x, scene_.periodic_y};
    if (!last_position_.empty())
      for (std::size_t i = 0; i < n_; ++i)
        for (int k = 0; k < 2; ++k) {
          if (!wraps[k]) continue;
          const double jump = (k ? f.position[i].y - last_position_[i].y : f.position[i].x - last_position_[i].x);
          if (jump < -len[k] / 2) ++image_count_[2 * i + k];
          else if (jump > len[k] / 2) --image_count_[2 * i + k];
        }
    last_position_ = f.position;
  }

  void append_trajectory(const Frame& f) {
    if (f.position.size() != n_ || f.velocity.size() != n_)
      throw Error(fmt::format("{}: trajectory frame {} has {} positions and {} velocities for {} disks", ctx_, f.index,
                              f.position.size(), f.velocity.size(), n_));
    for (auto [src, dst] : {std::pair{&f.position, &position_}, std::pair{&f.velocity, &velocity_}}) {
      scratch_.resize(2 * n_);
      for (std::size_t i = 0; i < n_; ++i) {
        scratch_[2 * i] = static_cast<float>((*src)[i].x);
        scratch_[2 * i + 1] = static_cast<float>((*src)[i].y);
      }
      dst->value.append(scratch_.data(), 1);
    }
    if (periodic()) image_.value.append(image_count_.data(), 1);
    traj_step_.append_value<std::int64_t>(f.index);
    traj_time_.append_value<double>(f.time);
  }

  void append_pairs(const Frame& f) {
    for (const auto& p : f.pairs) {
      pair_i_.append_value(p.i);
      pair_j_.append_value(p.j);
      pair_count_.append_value(p.count);
    }
    pair_total_ += static_cast<std::int64_t>(f.pairs.size());
    pair_step_.append_value<std::int64_t>(f.index);
    pair_offset_.append_value<std::int64_t>(pair_total_);
  }

  void flush_columns() {
    if (periodic()) image_.value.flush();
    for (AppendColumn* c : {&frame_step_, &frame_time_, &collisions_.value, &position_.value, &velocity_.value,
                            &image_.value, &traj_step_, &traj_time_, &stress_.value, &pair_step_, &pair_offset_, &pair_i_, &pair_j_, &pair_count_})
      c->flush();
    for (auto& e : series_) e.value.flush();
    for (auto& e : fields_) e.value.flush();
  }

  void flush() {
    flush_columns();
    RunStatus st;
    st.frames = frames_;
    st.sim_time = last_.sim_time;
    st.events = last_.events;
    st.collisions = last_.collisions;
    st.stop_reason = "running (or killed)";
    write_status(false, st);
    flush_file();
  }

  // A completed flush is committed: from now on a kill leaves exactly this state.
  void flush_file() {
    h5::check_status(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), ctx_, "cannot flush (disk full?)");
    undo_journal::commit(file_.get(), ctx_);
  }

  void write_status(bool complete, const RunStatus& st) {
    Handle g(h5::check(H5Gopen2(file_.get(), layout::kStatus, H5P_DEFAULT), ctx_, "cannot open status"));
    hid_t id = g.get();
    h5::write_attr(id, "format", layout::kFormat, ctx_);
    h5::write_attr(id, "format_version", layout::kFormatVersion, ctx_);
    h5::write_attr(id, "complete", complete ? 1 : 0, ctx_);
    h5::write_attr(id, "frames", frames_, ctx_);
    h5::write_attr(id, "sim_time", st.sim_time, ctx_);
    h5::write_attr(id, "events", st.events, ctx_);
    h5::write_attr(id, "collisions", st.collisions, ctx_);
    h5::write_attr(id, "wall_seconds", st.wall_seconds, ctx_);
    h5::write_attr(id, "stop_reason", std::string_view(st.stop_reason), ctx_);
  }

  void close_with(RunStatus status, bool complete) {
    flush_columns();
    // An incomplete file holds frames up to the end of the last appended window,
    // whatever time the engine reached after it.
    if (!complete || (status.sim_time == 0 && frames_ > 0)) status.sim_time = last_.sim_time;
    if (status.events == 0) status.events = last_.events;
    if (status.collisions == 0) status.collisions = last_.collisions;
    write_status(complete, status);
    flush_file();
    // Close every object before the file so the file really closes; each close is checked.
    for (AppendColumn* c : {&frame_step_, &frame_time_, &collisions_.value, &position_.value, &velocity_.value,
                            &image_.value, &traj_step_, &traj_time_, &stress_.value, &pair_step_, &pair_offset_, &pair_i_, &pair_j_,
                            &pair_count_})
      c->close();
    for (auto& e : series_) e.value.close();
    for (auto& e : fields_) e.value.close();
    for (Element* e : {&collisions_, &position_, &velocity_, &image_, &stress_}) h5::close(e->group, ctx_);
    for (auto& e : series_) h5::close(e.group, ctx_);
    for (auto& e : fields_) h5::close(e.group, ctx_);
    h5::close(pairs_group_, ctx_);
    h5::close(file_, ctx_);
    undo_journal::remove(part_);
  }

  struct Last {
    double sim_time = 0;
    std::uint64_t events = 0, collisions = 0;
  };

  fs::path path_, part_;
  std::optional<OutputClaim> claim_;
  bool failed_ = false;
  SceneDesc scene_;
  std::string ctx_;
  std::size_t n_;
  FieldGrid grid_;
  Handle file_;
  Author author_;
  Element collisions_, position_, velocity_, image_, stress_;
  std::vector<std::int32_t> image_count_;  // [disk][axis] periodic images crossed since t = 0
  std::vector<Vec2> last_position_;
  std::vector<Element> series_, fields_;
  AppendColumn frame_step_, frame_time_, traj_step_, traj_time_;
  Handle pairs_group_;
  AppendColumn pair_step_, pair_offset_, pair_i_, pair_j_, pair_count_;
  std::int64_t frames_ = 0, pair_total_ = 0;
  Last last_;
  std::vector<float> scratch_;
};

RunWriter::RunWriter(const fs::path& path, const SceneDesc& scene, const std::vector<double>& radius,
                     const std::vector<int>& species, bool force, const Author& author)
    : impl_(std::make_unique<RunWriterImpl>(path, scene, radius, species, force, author)) {}

Author Author::parse(std::string_view text) {
  auto trim = [](std::string_view v) {
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
    return std::string(v);
  };
  Author a;
  const auto lt = text.find('<'), gt = text.rfind('>');
  if (lt != std::string_view::npos && gt != std::string_view::npos && gt > lt) {
    a.name = trim(text.substr(0, lt));
    a.email = trim(text.substr(lt + 1, gt - lt - 1));
  } else {
    a.name = trim(text);
  }
  if (a.name.empty()) throw Error(fmt::format("author '{}': no name (use \"Name\" or \"Name <email>\")", text));
  if (!a.email.empty() && a.email.find('@') == std::string::npos)
    throw Error(fmt::format("author '{}': '{}' is not an email address", text, a.email));
  return a;
}

Author Author::from_environment() {
  if (const char* env = std::getenv("HOPPERFLOW_AUTHOR"); env && *env) return parse(env);
  const char* user = std::getenv("USER");
  Author a;
  a.name = fmt::format("unknown (login {}; set --author or HOPPERFLOW_AUTHOR)", user && *user ? user : "unknown");
  return a;
}
RunWriter::RunWriter(const fs::path& path, const SceneDesc& scene, std::size_t disks, const WriterState& resume)
    : impl_(std::make_unique<RunWriterImpl>(path, scene, disks, resume)) {}
WriterState RunWriter::checkpoint() { return impl_->checkpoint(); }
std::string RunWriter::stored_scene_text(const SceneDesc& scene) {
  return scene.toml_text.empty() ? scene::scene_to_toml(scene) : scene.toml_text;
}
RunWriter::~RunWriter() = default;
void RunWriter::append(const Frame& frame) { impl_->append(frame); }
void RunWriter::finish(const RunStatus& status) { impl_->finish(status); }
void RunWriter::close_incomplete(const RunStatus& status) { impl_->close_incomplete(status); }
fs::path RunWriter::temp_path() const { return impl_->temp_path(); }

}  // namespace hopperflow::io
