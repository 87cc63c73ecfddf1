// GSD writer (file layer 2.0, "hoomd" schema 1.4), written from the published
// GSD specification: a 256-byte header, the data chunks, then the index
// (32-byte entries sorted by frame, then name id) and the name list (names
// separated by 0 bytes, in a block of 64-byte segments). Everything is little-endian. Box and positions
// follow HOOMD's convention: the box is centred on the origin, so a disk at
// (x, y) in the run file is at (x - W/2, y - H/2, 0). A periodic run's images
// (crossings of the periodic edges since t = 0) go to particles/image, so
// that position + image * box is the unwrapped position.
#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "io/export.h"

namespace hopperflow::io {
namespace fs = std::filesystem;
static_assert(std::endian::native == std::endian::little, "the GSD writer stores native little-endian data");

namespace {

// Chunk element types of the GSD file layer.
enum GsdType : std::uint8_t { kUint8 = 1, kUint32 = 3, kUint64 = 4, kInt8 = 5, kInt32 = 7, kFloat = 9, kDouble = 10 };

// The chunk names, in name-list order (their position is the index entries' id).
enum ChunkId : std::uint16_t {
  kBox,
  kDimensions,
  kStep,
  kCollisionFrequency,
  kTime,
  kN,
  kDiameter,
  kImage,
  kPosition,
  kTypeid,
  kTypes,
  kVelocity,
  kChunkCount
};
constexpr const char* kChunkNames[kChunkCount] = {
    "configuration/box",  "configuration/dimensions", "configuration/step", "log/particles/collision_frequency",
    "log/time",           "particles/N",              "particles/diameter", "particles/image",
    "particles/position", "particles/typeid",         "particles/types",    "particles/velocity"};

struct IndexEntry {
  std::uint64_t frame, n;
  std::int64_t location;
  std::uint32_t m;
  std::uint16_t id;
  std::uint8_t type, flags;
};
static_assert(sizeof(IndexEntry) == 32);

struct Header {
  std::uint64_t magic = 0x65DF65DF65DF65DFull;
  std::uint64_t index_location = 0, index_allocated_entries = 0;
  std::uint64_t namelist_location = 0, namelist_allocated_entries = 0;
  std::uint32_t schema_version = (1u << 16) | 4u;  // hoomd 1.4
  std::uint32_t gsd_version = 2u << 16;            // file layer 2.0
  char application[64] = {};
  char schema[64] = {};
  char reserved[80] = {};
};
static_assert(sizeof(Header) == 256);

std::size_t type_size(std::uint8_t t) {
  switch (t) {
    case kUint8: case kInt8: return 1;
    case kUint32: case kInt32: case kFloat: return 4;
    case kUint64: case kDouble: return 8;
  }
  return 0;
}

class GsdFile {
 public:
  explicit GsdFile(const fs::path& path) : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
    if (!out_) throw Error(fmt::format("{}: cannot create file", path.string()));
    Header placeholder;
    write_raw(&placeholder, sizeof placeholder);
  }

  // Appends one chunk of the current frame; chunks of a frame come in id order.
  void chunk(std::uint64_t frame, ChunkId id, std::uint8_t type, std::uint64_t n, std::uint32_t m, const void* data) {
    IndexEntry e{frame, n, offset_, m, static_cast<std::uint16_t>(id), type, 0};
    index_.push_back(e);
    write_raw(data, n * m * type_size(type));
  }

  void finish() {
    Header h;
    h.index_location = static_cast<std::uint64_t>(offset_);
    h.index_allocated_entries = index_.size() + 1;  // a zero entry marks the end of the list
    IndexEntry end{};
    write_raw(index_.data(), index_.size() * sizeof(IndexEntry));
    write_raw(&end, sizeof end);
    std::string names;
    for (const char* n : kChunkNames) names.append(n).push_back('\0');
    names.push_back('\0');  // an empty name ends the list
    names.resize((names.size() + 63) / 64 * 64, '\0');  // the block is counted in 64-byte segments
    h.namelist_location = static_cast<std::uint64_t>(offset_);
    h.namelist_allocated_entries = names.size() / 64;
    write_raw(names.data(), names.size());
    std::snprintf(h.application, sizeof h.application, "hopperflow 0.1.0");
    std::snprintf(h.schema, sizeof h.schema, "hoomd");
    out_.seekp(0);
    out_.write(reinterpret_cast<const char*>(&h), sizeof h);
    out_.close();
    if (!out_) throw Error(fmt::format("{}: write failed (disk full?)", path_.string()));
  }

 private:
  void write_raw(const void* data, std::size_t bytes) {
    out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    if (!out_) throw Error(fmt::format("{}: write failed (disk full?)", path_.string()));
    offset_ += static_cast<std::int64_t>(bytes);
  }

  fs::path path_;
  std::ofstream out_;
  std::int64_t offset_ = 0;
  std::vector<IndexEntry> index_;
};

}  // namespace

void write_gsd(const RunReader& run, const std::vector<std::int64_t>& frames, const fs::path& out) {
  const SceneDesc& s = run.scene();
  const auto n = static_cast<std::uint64_t>(run.particle_count());
  const double cx = s.width / 2, cy = s.height / 2;
  GsdFile gsd(out);

  std::vector<float> diameter(n);
  std::vector<std::uint32_t> typeid_(n);
  for (std::size_t i = 0; i < n; ++i) {
    diameter[i] = static_cast<float>(2 * run.radius()[i]);
    typeid_[i] = static_cast<std::uint32_t>(run.species()[i]);
  }
  int n_types = 1;
  for (int t : run.species()) n_types = std::max(n_types, t + 1);
  n_types = std::max<int>(n_types, static_cast<int>(s.species.size()));
  std::vector<std::string> type_names;
  std::size_t name_width = 1;
  for (int k = 0; k < n_types; ++k) {
    type_names.push_back(species_type_name(s, k));
    name_width = std::max(name_width, type_names.back().size() + 1);
  }
  std::vector<char> types(type_names.size() * name_width, '\0');
  for (std::size_t k = 0; k < type_names.size(); ++k)
    std::memcpy(types.data() + k * name_width, type_names[k].data(), type_names[k].size());

  std::vector<float> pos(3 * n), vel(3 * n), freq(n);
  std::vector<std::int32_t> image(run.has_images() ? 3 * n : 0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::int64_t f = frames[k];
    const auto fr = static_cast<std::uint64_t>(k);
    auto p = run.read_positions(f), v = run.read_velocities(f);
    auto c = run.read_collisions(f);
    for (std::size_t i = 0; i < n; ++i) {
      pos[3 * i] = static_cast<float>(p[i].x - cx);
      pos[3 * i + 1] = static_cast<float>(p[i].y - cy);
      pos[3 * i + 2] = 0.0f;
      vel[3 * i] = static_cast<float>(v[i].x);
      vel[3 * i + 1] = static_cast<float>(v[i].y);
      vel[3 * i + 2] = 0.0f;
      freq[i] = static_cast<float>(c[i] / run.tau());
    }
    const std::uint64_t step = static_cast<std::uint64_t>(f);
    const double time = run.frame_times()[static_cast<std::size_t>(f)];
    const std::uint32_t count = static_cast<std::uint32_t>(n);
    if (k == 0) {
      const float box[6] = {static_cast<float>(s.width), static_cast<float>(s.height), 1.0f, 0, 0, 0};
      const std::uint8_t dims = 2;
      gsd.chunk(fr, kBox, kFloat, 6, 1, box);
      gsd.chunk(fr, kDimensions, kUint8, 1, 1, &dims);
    }
    gsd.chunk(fr, kStep, kUint64, 1, 1, &step);
    gsd.chunk(fr, kCollisionFrequency, kFloat, n, 1, freq.data());
    gsd.chunk(fr, kTime, kDouble, 1, 1, &time);
    gsd.chunk(fr, kN, kUint32, 1, 1, &count);
    if (k == 0) gsd.chunk(fr, kDiameter, kFloat, n, 1, diameter.data());
    if (!image.empty()) {
      const auto im = run.read_images(f);
      for (std::size_t i = 0; i < n; ++i) image[3 * i] = im[i][0], image[3 * i + 1] = im[i][1], image[3 * i + 2] = 0;
      gsd.chunk(fr, kImage, kInt32, n, 3, image.data());
    }
    gsd.chunk(fr, kPosition, kFloat, n, 3, pos.data());
    if (k == 0) {
      gsd.chunk(fr, kTypeid, kUint32, n, 1, typeid_.data());
      gsd.chunk(fr, kTypes, kInt8, type_names.size(), static_cast<std::uint32_t>(name_width), types.data());
    }
    gsd.chunk(fr, kVelocity, kFloat, n, 3, vel.data());
  }
  gsd.finish();
}

}  // namespace hopperflow::io
