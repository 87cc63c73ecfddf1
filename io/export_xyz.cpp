// Extended XYZ writer: per frame a count line, a comment line of key=value
// pairs (Lattice, Properties, Time, Step, pbc) and one line per disk with the
// columns the Properties key names. Positions are the run file's own (box
// from the origin); 2D vectors get z = 0 and the third lattice vector is the
// unit z axis.
#include <fmt/core.h>

#include <cstdio>
#include <memory>

#include "core/error.h"
#include "io/export.h"

namespace hopperflow::io {
namespace fs = std::filesystem;

void write_extxyz(const RunReader& run, const std::vector<std::int64_t>& frames, const fs::path& out) {
  const SceneDesc& s = run.scene();
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(out.string().c_str(), "w"), &std::fclose);
  if (!file) throw Error(fmt::format("{}: cannot create file", out.string()));
  const std::size_t n = static_cast<std::size_t>(run.particle_count());
  std::vector<std::string> names;
  for (std::size_t k = 0; k < s.species.size(); ++k) names.push_back(species_type_name(s, static_cast<int>(k)));
  auto name = [&](int t) { return t >= 0 && static_cast<std::size_t>(t) < names.size() ? names[t] : species_type_name(s, t); };
  const std::string pbc = fmt::format("{} {} F", s.periodic_x ? "T" : "F", s.periodic_y ? "T" : "F");
  std::string buf;
  for (std::int64_t f : frames) {
    auto p = run.read_positions(f), v = run.read_velocities(f);
    auto c = run.read_collisions(f);
    buf.clear();
    buf += fmt::format("{}\n", n);
    buf += fmt::format(
        "Lattice=\"{:.17g} 0 0 0 {:.17g} 0 0 0 1\" "
        "Properties=species:S:1:pos:R:3:radius:R:1:collision_frequency:R:1:vel:R:3 "
        "Time={:.17g} Step={} pbc=\"{}\"\n",
        s.width, s.height, run.frame_times()[static_cast<std::size_t>(f)], f, pbc);
    for (std::size_t i = 0; i < n; ++i)
      buf += fmt::format("{} {:.9g} {:.9g} 0 {:.17g} {:.9g} {:.9g} {:.9g} 0\n", name(run.species()[i]), p[i].x, p[i].y,
                         run.radius()[i], c[i] / run.tau(), v[i].x, v[i].y);
    if (std::fwrite(buf.data(), 1, buf.size(), file.get()) != buf.size())
      throw Error(fmt::format("{}: write failed (disk full?)", out.string()));
  }
  if (std::fclose(file.release()) != 0) throw Error(fmt::format("{}: write failed (disk full?)", out.string()));
}

}  // namespace hopperflow::io
