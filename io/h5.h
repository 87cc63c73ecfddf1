#pragma once
// Thin RAII wrapper layer over the HDF5 C API, private to io/.
// Every failing HDF5 call becomes a hopperflow::Error naming the file.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hopperflow::io::h5 {

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) reset(), id_ = o.id_, o.id_ = H5I_INVALID_HID;
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();  // closes, ignoring the result (see close() to check it)
  hid_t release() {
    hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Turns off HDF5's own error printing (we report errors ourselves).
void silence_errors();
// The innermost HDF5 error message of the current error stack ("" if none).
std::string last_error();

// Throws Error("<context>: <what> (<hdf5 message>)") if id < 0; returns id.
hid_t check(hid_t id, const std::string& context, std::string_view what);
void check_status(herr_t status, const std::string& context, std::string_view what);
// Closes `h` (if open) and throws Error if HDF5 could not write out what it cached.
void close(Handle& h, const std::string& context);

// --- writing ---------------------------------------------------------------
Handle create_group(hid_t parent, const char* name, const std::string& ctx);
void write_attr(hid_t obj, const char* name, double v, const std::string& ctx);
void write_attr(hid_t obj, const char* name, std::int64_t v, const std::string& ctx);
void write_attr(hid_t obj, const char* name, std::uint64_t v, const std::string& ctx);
void write_attr(hid_t obj, const char* name, int v, const std::string& ctx);
void write_attr(hid_t obj, const char* name, std::string_view v, const std::string& ctx);
void write_attr(hid_t obj, const char* name, const std::vector<double>& v, const std::string& ctx);
void write_attr(hid_t obj, const char* name, const std::vector<int>& v, const std::string& ctx);
void write_attr(hid_t obj, const char* name, const std::vector<std::string>& v, const std::string& ctx);
// A fixed-size (not extendible) dataset, written at once.
void write_dataset(hid_t parent, const char* name, hid_t mem_type, hid_t file_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& ctx);
void write_string_dataset(hid_t parent, const char* name, std::string_view text, const std::string& ctx);

// --- reading ---------------------------------------------------------------
bool exists(hid_t file, const std::string& path);  // every component of an absolute path
bool has_attr(hid_t obj, const char* name);
double read_attr_double(hid_t obj, const char* name, const std::string& ctx);
std::int64_t read_attr_int(hid_t obj, const char* name, const std::string& ctx);
std::string read_attr_string(hid_t obj, const char* name, const std::string& ctx);
std::vector<std::int64_t> read_attr_ints(hid_t obj, const char* name, const std::string& ctx);
std::string read_string_dataset(hid_t obj, const char* name, const std::string& ctx);
std::vector<hsize_t> dataset_dims(hid_t dset, const std::string& ctx);
// Reads rows [first, first+count) of a dataset along its first dimension.
void read_rows(hid_t dset, hid_t mem_type, hsize_t first, hsize_t count, void* out, const std::string& ctx);

// The most bytes a file of `file_bytes` bytes can unpack to: deflate packs at
// most ~1032:1 (with 1 MiB to spare for small files). More is damage, and must
// not be allocated.
double most_unpacked_bytes(std::uintmax_t file_bytes);

// Why a dataset's storage cannot be in a file of `file_bytes` bytes, or "" if
// it can: contiguous data past the end of the file, or chunks larger than
// deflate could unpack from it (a damaged layout message otherwise makes HDF5
// allocate its claimed size, hundreds of MB, before it fails).
std::string implausible_storage(hid_t dset, std::uintmax_t file_bytes);

}  // namespace hopperflow::io::h5
