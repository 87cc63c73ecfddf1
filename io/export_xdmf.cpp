// XDMF 3 sidecar: light XML describing two temporal collections, the disks
// (Polyvertex topology, one vertex per disk; XY geometry) and the box fields (2DRectMesh, VXVY
// geometry, cell-centred attributes), whose heavy data are hyperslabs of the
// run file's own datasets — nothing is copied.
#include <fmt/core.h>

#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/xml_escape.h"
#include "io/export.h"
#include "io/h5.h"
#include "io/layout.h"

namespace hopperflow::io {
namespace fs = std::filesystem;
using h5::Handle;

namespace {

using hopperflow::xml_escape;

std::string dims_text(const std::vector<hsize_t>& d) {
  std::string s;
  for (std::size_t k = 0; k < d.size(); ++k) s += fmt::format("{}{}", k ? " " : "", d[k]);
  return s;
}

// Extents of the run file's datasets, which the hyperslabs must name exactly.
class DatasetShapes {
 public:
  explicit DatasetShapes(const fs::path& path) : ctx_(path.string()) {
    h5::silence_errors();
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_file_locking(fapl.get(), false, true);
    file_ = Handle(h5::check(H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, fapl.get()), ctx_, "cannot open"));
  }
  std::vector<hsize_t> operator()(const std::string& dataset) const {
    Handle d(h5::check(H5Dopen2(file_.get(), dataset.c_str(), H5P_DEFAULT), ctx_, fmt::format("no dataset {}", dataset)));
    return h5::dataset_dims(d.get(), ctx_);
  }

 private:
  std::string ctx_;
  Handle file_;
};

struct Heavy {
  std::string file;  // run file as the sidecar names it
  std::string number_type;
  int precision;
};

// Row `row` of `dataset` (shape `full`). The selection is written in XDMF 3's
// heavy-data descriptor "file:path|start:stride:count:dataspace" (which the
// XDMF 3 library, and so ParaView's XDMF readers, apply as HDF5 hyperslabs).
std::string row_item(const Heavy& h, const std::string& dataset, const std::vector<hsize_t>& full, hsize_t row,
                     const std::string& indent) {
  std::vector<hsize_t> one(full.begin() + 1, full.end());
  const std::size_t rank = full.size();
  std::string start = fmt::format("{}", row), stride = "1", count = "1";
  for (std::size_t k = 1; k < rank; ++k) start += " 0", stride += " 1", count += fmt::format(" {}", full[k]);
  return fmt::format("{}<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}|{}:{}:{}:{}</DataItem>\n",
                     indent, dims_text(one), h.number_type, h.precision, xml_escape(h.file), dataset, start, stride,
                     count, dims_text(full));
}

std::string whole_item(const Heavy& h, const std::string& dataset, const std::vector<hsize_t>& full,
                       const std::string& indent) {
  return fmt::format("{}<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}</DataItem>\n",
                     indent, dims_text(full), h.number_type, h.precision, xml_escape(h.file), dataset);
}

std::string coordinate_list(int n, double box, double extent) {
  std::string s;
  for (int k = 0; k <= n; ++k) s += fmt::format("{}{:.17g}", k ? " " : "", std::min(k * box, extent));
  return s;
}

}  // namespace

void write_xdmf(const RunReader& run, const std::vector<std::int64_t>& frames, const fs::path& out,
                const fs::path& final_path) {
  std::error_code ec;
  fs::path run_abs = fs::absolute(run.path(), ec);
  fs::path dir = fs::absolute(final_path, ec).parent_path();
  fs::path rel = fs::relative(run_abs, dir, ec);
  const std::string file = (ec || rel.empty()) ? run_abs.string() : rel.string();
  const Heavy f32{file, "Float", 4}, f64{file, "Float", 8}, u32{file, "UInt", 4}, i32{file, "Int", 4};

  DatasetShapes shape(run.path());
  const std::string pos = std::string(layout::kPosition) + "/value", vel = std::string(layout::kVelocity) + "/value",
                    coll = std::string(layout::kCollisions) + "/value";
  const auto pos_dims = shape(pos), vel_dims = shape(vel), coll_dims = shape(coll);
  const auto radius_dims = shape(layout::kRadius), species_dims = shape(layout::kSpecies);
  const FieldGrid& g = run.grid();
  const auto& traj = run.trajectory_frames();
  const auto& times = run.frame_times();
  const auto n = static_cast<hsize_t>(run.particle_count());

  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  // One vertex cell per disk. Repeated in every frame: the XDMF 3 library
  // drops a topology shared by reference after its first use.
  std::string disk_index;
  for (hsize_t i = 0; i < n; ++i) disk_index += fmt::format("{}{}", i ? " " : "", i);
  x += "    <Grid Name=\"disks\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::int64_t fr : frames) {
    const auto row = static_cast<hsize_t>(std::lower_bound(traj.begin(), traj.end(), fr) - traj.begin());
    const std::string in = "          ";
    x += fmt::format("      <Grid Name=\"disks_{}\" GridType=\"Uniform\">\n", fr);
    x += fmt::format("        <Time Value=\"{:.17g}\"/>\n", times[static_cast<std::size_t>(fr)]);
    x += fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">\n", n);
    x += fmt::format("          <DataItem Dimensions=\"{}\" NumberType=\"Int\" Precision=\"4\" Format=\"XML\">{}</DataItem>\n", n,
                     disk_index);
    x += "        </Topology>\n";
    x += "        <Geometry GeometryType=\"XY\">\n" + row_item(f32, pos, pos_dims, row, in) + "        </Geometry>\n";
    x += "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n" +
         row_item(f32, vel, vel_dims, row, in) + "        </Attribute>\n";
    x += "        <Attribute Name=\"collisions\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
         row_item(u32, coll, coll_dims, static_cast<hsize_t>(fr), in) + "        </Attribute>\n";
    x += "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
         whole_item(f64, layout::kRadius, radius_dims, in) + "        </Attribute>\n";
    x += "        <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
         whole_item(i32, layout::kSpecies, species_dims, in) + "        </Attribute>\n";
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n";

  x += "    <Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::string xs = coordinate_list(g.nx, g.box, g.width), ys = coordinate_list(g.ny, g.box, g.height);
  std::vector<std::pair<std::string, std::vector<hsize_t>>> fields;
  for (auto name : kFieldNames) {
    std::string p = run.field_dataset(name);
    fields.emplace_back(p, shape(p));
  }
  for (std::int64_t fr : frames) {
    const std::string in = "          ";
    x += fmt::format("      <Grid Name=\"fields_{}\" GridType=\"Uniform\">\n", fr);
    x += fmt::format("        <Time Value=\"{:.17g}\"/>\n", times[static_cast<std::size_t>(fr)]);
    x += fmt::format("        <Topology TopologyType=\"2DRectMesh\" Dimensions=\"{} {}\"/>\n", g.ny + 1, g.nx + 1);
    x += "        <Geometry GeometryType=\"VXVY\">\n";
    x += fmt::format("          <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{}</DataItem>\n",
                     g.nx + 1, xs);
    x += fmt::format("          <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{}</DataItem>\n",
                     g.ny + 1, ys);
    x += "        </Geometry>\n";
    for (std::size_t k = 0; k < fields.size(); ++k)
      x += fmt::format("        <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Cell\">\n", kFieldNames[k]) +
           row_item(f32, fields[k].first, fields[k].second, static_cast<hsize_t>(fr), in) + "        </Attribute>\n";
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_out(std::fopen(out.string().c_str(), "w"), &std::fclose);
  if (!file_out) throw Error(fmt::format("{}: cannot create file", out.string()));
  if (std::fwrite(x.data(), 1, x.size(), file_out.get()) != x.size() || std::fclose(file_out.release()) != 0)
    throw Error(fmt::format("{}: write failed (disk full?)", out.string()));
}

}  // namespace hopperflow::io
