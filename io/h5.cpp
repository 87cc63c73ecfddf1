// HDF5 wrappers for io/ (see h5.h).
#include "io/h5.h"

#include <fmt/core.h>

#include "core/error.h"

namespace hopperflow::io::h5 {

namespace {

// HDF5's own exit handler would close files a failed writer left open on
// purpose (RunWriter's abandon()); every other file is closed explicitly.
[[maybe_unused]] const bool kNoAtExit = (H5dont_atexit(), true);

herr_t close_id(hid_t id) {
  switch (H5Iget_type(id)) {
    case H5I_FILE: return H5Fclose(id);
    case H5I_GROUP: return H5Gclose(id);
    case H5I_DATASET: return H5Dclose(id);
    case H5I_DATASPACE: return H5Sclose(id);
    case H5I_DATATYPE: return H5Tclose(id);
    case H5I_ATTR: return H5Aclose(id);
    case H5I_GENPROP_LST: return H5Pclose(id);
    default: return 0;
  }
}

}  // namespace

void Handle::reset() {
  if (id_ < 0) return;
  close_id(id_);
  id_ = H5I_INVALID_HID;
}

void close(Handle& h, const std::string& context) {
  if (!h) return;
  check_status(close_id(h.release()), context, "cannot close (disk full?)");
}

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string last_error() {
  std::string msg;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        auto* out = static_cast<std::string*>(data);
        if (out->empty() && e->desc) *out = e->desc;
        return 0;
      },
      &msg);
  // A failed system call's message is long ("file write failed: time = ..., errno = 28,
  // error message = 'No space left on device', ..."): keep its system error.
  const std::string key = "error message = '";
  if (auto at = msg.find(key); at != std::string::npos) {
    const auto end = msg.find('\'', at + key.size());
    const std::string head = msg.substr(0, msg.find(':'));
    msg = head + ": " + msg.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
  }
  return msg;
}

hid_t check(hid_t id, const std::string& context, std::string_view what) {
  if (id < 0) {
    std::string detail = last_error();
    throw Error(detail.empty() ? fmt::format("{}: {}", context, what)
                               : fmt::format("{}: {} ({})", context, what, detail));
  }
  return id;
}

void check_status(herr_t status, const std::string& context, std::string_view what) {
  check(status < 0 ? H5I_INVALID_HID : 0, context, what);
}

Handle create_group(hid_t parent, const char* name, const std::string& ctx) {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl.get(), false);  // no timestamps: same run -> same bytes
  return Handle(check(H5Gcreate2(parent, name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), ctx,
                      fmt::format("cannot create group {}", name)));
}

namespace {

void write_attr_raw(hid_t obj, const char* name, hid_t type, const std::vector<hsize_t>& dims,
                    const void* data, const std::string& ctx) {
  if (H5Aexists(obj, name) > 0)
    check_status(H5Adelete(obj, name), ctx, fmt::format("cannot replace attribute {}", name));
  Handle space(check(dims.empty() ? H5Screate(H5S_SCALAR)
                                  : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                     ctx, "cannot make a dataspace"));
  Handle attr(check(H5Acreate2(obj, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), ctx,
                    fmt::format("cannot create attribute {}", name)));
  check_status(H5Awrite(attr.get(), type, data), ctx, fmt::format("cannot write attribute {}", name));
}

Handle string_type(std::size_t size) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), std::max<std::size_t>(size, 1));
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  return t;
}

Handle open_attr(hid_t obj, const char* name, const std::string& ctx) {
  return Handle(check(H5Aopen(obj, name, H5P_DEFAULT), ctx, fmt::format("missing attribute '{}'", name)));
}

}  // namespace

void write_attr(hid_t obj, const char* name, double v, const std::string& ctx) {
  write_attr_raw(obj, name, H5T_NATIVE_DOUBLE, {}, &v, ctx);
}
void write_attr(hid_t obj, const char* name, std::int64_t v, const std::string& ctx) {
  write_attr_raw(obj, name, H5T_NATIVE_INT64, {}, &v, ctx);
}
void write_attr(hid_t obj, const char* name, std::uint64_t v, const std::string& ctx) {
  write_attr_raw(obj, name, H5T_NATIVE_UINT64, {}, &v, ctx);
}
void write_attr(hid_t obj, const char* name, int v, const std::string& ctx) {
  write_attr_raw(obj, name, H5T_NATIVE_INT32, {}, &v, ctx);
}
void write_attr(hid_t obj, const char* name, std::string_view v, const std::string& ctx) {
  Handle t = string_type(v.size());
  std::string buf(v);
  buf.resize(std::max<std::size_t>(v.size(), 1), '\0');
  write_attr_raw(obj, name, t.get(), {}, buf.data(), ctx);
}
void write_attr(hid_t obj, const char* name, const std::vector<double>& v, const std::string& ctx) {
  write_attr_raw(obj, name, H5T_NATIVE_DOUBLE, {v.size()}, v.data(), ctx);
}
void write_attr(hid_t obj, const char* name, const std::vector<int>& v, const std::string& ctx) {
  write_attr_raw(obj, name, H5T_NATIVE_INT32, {v.size()}, v.data(), ctx);
}
void write_attr(hid_t obj, const char* name, const std::vector<std::string>& v, const std::string& ctx) {
  std::size_t width = 1;
  for (const auto& s : v) width = std::max(width, s.size());
  std::string buf(width * v.size(), '\0');
  for (std::size_t i = 0; i < v.size(); ++i) buf.replace(i * width, v[i].size(), v[i]);
  Handle t = string_type(width);
  write_attr_raw(obj, name, t.get(), {v.size()}, buf.data(), ctx);
}

void write_dataset(hid_t parent, const char* name, hid_t mem_type, hid_t file_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& ctx) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl.get(), false);
  Handle d(check(H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), ctx,
                 fmt::format("cannot create dataset {}", name)));
  bool empty = false;
  for (auto n : dims) empty |= n == 0;
  if (!empty)
    check_status(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), ctx,
                 fmt::format("cannot write dataset {}", name));
}

void write_string_dataset(hid_t parent, const char* name, std::string_view text, const std::string& ctx) {
  Handle t = string_type(text.size());
  std::string buf(text);
  buf.resize(std::max<std::size_t>(text.size(), 1), '\0');
  Handle space(H5Screate(H5S_SCALAR));
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl.get(), false);
  Handle d(check(H5Dcreate2(parent, name, t.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), ctx,
                 fmt::format("cannot create dataset {}", name)));
  check_status(H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), ctx,
               fmt::format("cannot write dataset {}", name));
}

bool exists(hid_t file, const std::string& path) {
  // H5Lexists fails on a missing intermediate group, so test each prefix.
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

bool has_attr(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

double read_attr_double(hid_t obj, const char* name, const std::string& ctx) {
  Handle a = open_attr(obj, name, ctx);
  double v = 0;
  check_status(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), ctx, fmt::format("cannot read attribute '{}'", name));
  return v;
}

std::int64_t read_attr_int(hid_t obj, const char* name, const std::string& ctx) {
  Handle a = open_attr(obj, name, ctx);
  std::int64_t v = 0;
  check_status(H5Aread(a.get(), H5T_NATIVE_INT64, &v), ctx, fmt::format("cannot read attribute '{}'", name));
  return v;
}

std::vector<std::int64_t> read_attr_ints(hid_t obj, const char* name, const std::string& ctx) {
  Handle a = open_attr(obj, name, ctx);
  Handle space(H5Aget_space(a.get()));
  hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<std::int64_t> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  check_status(H5Aread(a.get(), H5T_NATIVE_INT64, v.data()), ctx, fmt::format("cannot read attribute '{}'", name));
  return v;
}

namespace {

// Reads a scalar string (fixed or variable length) through `read(mem_type, buffer)`.
template <class Read>
std::string read_string(hid_t file_type, const std::string& ctx, const std::string& what, Read&& read) {
  if (H5Tget_class(file_type) != H5T_STRING) throw Error(fmt::format("{}: {} is not a string", ctx, what));
  if (H5Tis_variable_str(file_type) > 0) {
    char* s = nullptr;
    Handle mt(H5Tcopy(H5T_C_S1));
    H5Tset_size(mt.get(), H5T_VARIABLE);
    check_status(read(mt.get(), static_cast<void*>(&s)), ctx, fmt::format("cannot read {}", what));
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  std::string buf(H5Tget_size(file_type), '\0');
  check_status(read(file_type, static_cast<void*>(buf.data())), ctx, fmt::format("cannot read {}", what));
  buf.resize(std::min(buf.size(), buf.find('\0')));
  return buf;
}

}  // namespace

std::string read_attr_string(hid_t obj, const char* name, const std::string& ctx) {
  Handle a = open_attr(obj, name, ctx);
  Handle ftype(H5Aget_type(a.get()));
  return read_string(ftype.get(), ctx, fmt::format("attribute '{}'", name),
                     [&](hid_t mt, void* buf) { return H5Aread(a.get(), mt, buf); });
}

std::string read_string_dataset(hid_t obj, const char* name, const std::string& ctx) {
  Handle d(check(H5Dopen2(obj, name, H5P_DEFAULT), ctx, fmt::format("missing dataset {}", name)));
  Handle ftype(H5Dget_type(d.get()));
  return read_string(ftype.get(), ctx, name,
                     [&](hid_t mt, void* buf) { return H5Dread(d.get(), mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
}

std::vector<hsize_t> dataset_dims(hid_t dset, const std::string& ctx) {
  Handle space(check(H5Dget_space(dset), ctx, "cannot read a dataset's shape"));
  int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

void read_rows(hid_t dset, hid_t mem_type, hsize_t first, hsize_t count, void* out, const std::string& ctx) {
  if (count == 0) return;
  std::vector<hsize_t> dims = dataset_dims(dset, ctx);
  std::vector<hsize_t> start(dims.size(), 0), extent = dims;
  start[0] = first;
  extent[0] = count;
  Handle file_space(H5Dget_space(dset));
  check_status(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, extent.data(), nullptr),
               ctx, "bad row range");
  Handle mem_space(H5Screate_simple(static_cast<int>(extent.size()), extent.data(), nullptr));
  check_status(H5Dread(dset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, out), ctx,
               "cannot read dataset (damaged file?)");
}

double most_unpacked_bytes(std::uintmax_t file_bytes) { return 1100.0 * static_cast<double>(file_bytes) + (1 << 20); }

std::string implausible_storage(hid_t dset, std::uintmax_t file_bytes) {
  Handle dcpl(H5Dget_create_plist(dset));
  Handle type(H5Dget_type(dset));
  if (!dcpl || !type) return "has no readable layout or type";
  const double type_bytes = static_cast<double>(H5Tget_size(type.get()));
  const H5T_class_t type_class = H5Tget_class(type.get());
  // HDF5 converts element by element through a buffer of the stored type's size.
  if ((type_class == H5T_INTEGER || type_class == H5T_FLOAT) && !(type_bytes >= 1 && type_bytes <= 16))
    return fmt::format("has numbers of {:.0f} bytes each", type_bytes);
  const double file = static_cast<double>(file_bytes);
  switch (H5Pget_layout(dcpl.get())) {
    case H5D_CONTIGUOUS: {
      const haddr_t offset = H5Dget_offset(dset);  // HADDR_UNDEF: not allocated (nothing to read)
      if (offset == HADDR_UNDEF) return "";
      const double stored = static_cast<double>(H5Dget_storage_size(dset));
      double needed = type_bytes;
      for (hsize_t n : dataset_dims(dset, "")) needed *= static_cast<double>(n);
      if (static_cast<double>(offset) + stored > file)
        return fmt::format("has its {:.3g} bytes of data at offset {}, past the end of the file ({} bytes)", stored,
                           offset, file_bytes);
      if (stored != needed)
        return fmt::format("stores {:.3g} bytes where its shape and type need {:.3g}", stored, needed);
      return "";
    }
    case H5D_CHUNKED: {
      hsize_t chunk[H5S_MAX_RANK];
      const int rank = H5Pget_chunk(dcpl.get(), H5S_MAX_RANK, chunk);
      if (rank <= 0) return "has a chunked layout without chunk dimensions";
      double bytes = type_bytes;
      for (int k = 0; k < rank; ++k) bytes *= static_cast<double>(chunk[k]);
      if (bytes > most_unpacked_bytes(file_bytes))
        return fmt::format("has chunks of {:.3g} bytes, more than a file of {} bytes can hold", bytes, file_bytes);
      return "";
    }
    default:
      return "";
  }
}

}  // namespace hopperflow::io::h5
