// SceneDesc <-> dotted keys and canonical TOML text.
#include "scene/scene_values.h"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <map>

#include "core/checkpoint.h"

namespace hopperflow::scene {
namespace {

// Shortest text that reads back as the same double, always with a '.' or
// exponent so TOML sees a float.
std::string float_text(double v) {
  std::string t = fmt::format("{}", v);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') { out += "\\n"; continue; }
    out += c;
  }
  return out + "\"";
}

std::string reinsert_velocity_name(ReinsertVelocity v) {
  switch (v) {
    case ReinsertVelocity::Zero: return "zero";
    case ReinsertVelocity::Column: return "column";
    case ReinsertVelocity::Keep: break;
  }
  return "keep";
}

}  // namespace

std::string to_toml_value(const SceneValue& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return fmt::format("{}", i); }
    std::string operator()(double d) const { return float_text(d); }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const std::vector<double>& a) const {
      std::vector<std::string> parts;
      for (double d : a) parts.push_back(float_text(d));
      return fmt::format("[{}]", fmt::join(parts, ", "));
    }
  };
  return std::visit(Visitor{}, v);
}

std::vector<KeyValue> scene_values(const SceneDesc& s) {
  std::vector<double> diameters, fractions;
  for (const auto& sp : s.species) diameters.push_back(sp.diameter), fractions.push_back(sp.fraction);
  using I = std::int64_t;
  std::vector<KeyValue> v = {
      {"version", I{s.version}},
      {"name", s.name},
      {"gravity", std::vector<double>{s.gravity.x, s.gravity.y}},
      {"particles.n", I{s.n}},
      {"particles.diameters", diameters},
      {"particles.fractions", fractions},
      {"particles.mass_density", s.mass_density},
      {"box.width", s.width},
      {"box.height", s.height},
      {"box.periodic_x", s.periodic_x},
      {"box.periodic_y", s.periodic_y},
      {"box.lid", s.lid},
      {"hopper.base", std::string(s.base == BaseKind::Hopper ? "hopper" : "closed")},
      {"hopper.opening", s.opening},
      {"hopper.funnel_angle", s.funnel_angle},
      {"hopper.reflect_probability", s.reflect_probability},
      {"hopper.reinsert_velocity", reinsert_velocity_name(s.reinsert_velocity)},
      {"hopper.insert_height", s.insert_height},
      {"collisions.restitution", s.restitution},
      {"collisions.u_cut", s.u_cut},
      {"collisions.wall_tangential", s.wall_tangential},
      {"collisions.wall_normal", s.wall_normal},
      {"init.kind", std::string(s.init == InitKind::Lattice ? "lattice" : "random")},
      {"init.temperature", s.temperature},
      {"init.fill_height", s.fill_height},
      {"run.duration", s.duration},
      {"run.tau", s.tau},
      {"run.seed", static_cast<I>(s.seed)},
      {"run.max_wall_seconds", s.max_wall_seconds},
      {"run.stop_when_clogged", s.stop_when_clogged},
      {"run.neighbour_box", s.neighbour_box},
      {"run.checkpoint_every", static_cast<double>(checkpoint_frames(s)) * s.tau},  // resolved (0 = none)
      {"output.trajectory_every", I{s.trajectory_every}},
      {"output.pairs_every", I{s.pairs_every}},
      {"fields.box", s.field_box},
      {"analysis.discard", s.discard},
      {"analysis.region_y", std::vector<double>{s.region_y0, s.region_y1}},
      {"analysis.wall_margin", s.wall_margin},
  };
  return v;
}

std::string scene_to_toml(const SceneDesc& s) {
  std::string top, tables;
  std::string current;
  for (const auto& [key, value] : scene_values(s)) {
    if (key == "collisions.wall_normal" && !s.wall_normal_given) continue;  // follows restitution
    auto dot = key.find('.');
    if (dot == std::string::npos) {
      top += fmt::format("{} = {}\n", key, to_toml_value(value));
      continue;
    }
    std::string table = key.substr(0, dot);
    if (table != current) tables += fmt::format("\n[{}]\n", table), current = table;
    tables += fmt::format("{} = {}\n", key.substr(dot + 1), to_toml_value(value));
  }
  return top + tables;
}

}  // namespace hopperflow::scene
