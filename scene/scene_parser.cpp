// Scene parsing and validation (keys and defaults: scenes/README.md).
#include "scene/scene_parser.h"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "core/error.h"
#include "scene/scene_check.h"

namespace hopperflow::scene {
namespace {

enum class Kind { Int, Float, Bool, String, FloatArray };

struct KeySpec {
  std::string_view key;
  Kind kind;
};

// Every key and the TOML type it takes. Floats also accept integers.
constexpr KeySpec kKeys[] = {
    {"version", Kind::Int},
    {"name", Kind::String},
    {"gravity", Kind::FloatArray},
    {"particles.n", Kind::Int},
    {"particles.diameters", Kind::FloatArray},
    {"particles.fractions", Kind::FloatArray},
    {"particles.mass_density", Kind::Float},
    {"box.width", Kind::Float},
    {"box.height", Kind::Float},
    {"box.periodic_x", Kind::Bool},
    {"box.periodic_y", Kind::Bool},
    {"box.lid", Kind::Bool},
    {"hopper.base", Kind::String},
    {"hopper.opening", Kind::Float},
    {"hopper.funnel_angle", Kind::Float},
    {"hopper.reflect_probability", Kind::Float},
    {"hopper.insert_height", Kind::Float},
    {"hopper.reinsert_velocity", Kind::String},
    {"collisions.restitution", Kind::Float},
    {"collisions.u_cut", Kind::Float},
    {"collisions.wall_tangential", Kind::Float},
    {"collisions.wall_normal", Kind::Float},
    {"init.kind", Kind::String},
    {"init.temperature", Kind::Float},
    {"init.fill_height", Kind::Float},
    {"run.duration", Kind::Float},
    {"run.tau", Kind::Float},
    {"run.seed", Kind::Int},
    {"run.max_wall_seconds", Kind::Float},
    {"run.stop_when_clogged", Kind::Float},
    {"run.neighbour_box", Kind::Float},
    {"run.checkpoint_every", Kind::Float},
    {"output.trajectory_every", Kind::Int},
    {"output.pairs_every", Kind::Int},
    {"fields.box", Kind::Float},
    {"analysis.discard", Kind::Float},
    {"analysis.region_y", Kind::FloatArray},
    {"analysis.wall_margin", Kind::Float},
};

std::string_view kind_name(Kind k) {
  switch (k) {
    case Kind::Int: return "an integer";
    case Kind::Float: return "a number";
    case Kind::Bool: return "true or false";
    case Kind::String: return "a string";
    case Kind::FloatArray: return "an array of numbers";
  }
  return "?";
}

const KeySpec* find_spec(std::string_view key) {
  for (const auto& s : kKeys)
    if (s.key == key) return &s;
  return nullptr;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for the closest known key, if it is close enough.
std::string suggestion(std::string_view key) {
  auto last = [](std::string_view k) { return k.substr(k.rfind('.') + 1); };
  std::string_view best;
  bool best_is_table = false;
  std::size_t best_d = 1000;
  auto consider = [&](std::string_view candidate, bool is_table) {
    std::size_t d = edit_distance(key, candidate);
    // Same last component in another table also counts as close ("run.opening").
    if (!is_table && last(key) == last(candidate)) d = std::min<std::size_t>(d, 2);
    if (d < best_d) best_d = d, best = candidate, best_is_table = is_table;
  };
  for (const auto& s : kKeys) {
    consider(s.key, false);
    if (auto dot = s.key.find('.'); dot != std::string_view::npos) consider(s.key.substr(0, dot), true);
  }
  if (best.empty() || best_d > std::max<std::size_t>(2, key.size() / 3)) return "";
  if (best_is_table) return fmt::format(" (did you mean [{}]?)", best);
  std::string hint = fmt::format(" (did you mean '{}'?", best);
  if (best.find('.') == std::string_view::npos && key.find('.') != std::string_view::npos)
    hint += " top-level keys must come before the first [table]";
  return hint + ")";
}

// Parses the text of an override value as TOML; a bare word becomes a string.
toml::node_view<const toml::node> parse_override_value(toml::table& holder, std::string_view text) {
  try {
    holder = toml::parse(fmt::format("v = {}", text));
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", std::string(text));
  }
  return std::as_const(holder)["v"];
}

class SceneReader {
 public:
  SceneReader(toml::table table, std::string source, std::set<std::string> overridden)
      : table_(std::move(table)), source_(std::move(source)), overridden_(std::move(overridden)) {}

  SceneDesc read() {
    check_keys();
    SceneDesc s;
    check_version();
    get_string("name", s.name);

    get_int("particles.n", s.n);
    std::vector<double> diameters, fractions;
    bool have_d = get_floats("particles.diameters", diameters);
    bool have_f = get_floats("particles.fractions", fractions);
    read_species(s, have_d, diameters, have_f, fractions);
    get_float("particles.mass_density", s.mass_density);

    get_float("box.width", s.width);
    get_float("box.height", s.height);
    get_bool("box.periodic_x", s.periodic_x);
    get_bool("box.periodic_y", s.periodic_y);
    get_bool("box.lid", s.lid);

    std::string base = "hopper", reinsert = "keep", init = "lattice";
    get_string("hopper.base", base);
    s.base = choose<BaseKind>("hopper.base", base, {{"hopper", BaseKind::Hopper}, {"closed", BaseKind::Closed}});
    get_float("hopper.opening", s.opening);
    get_float("hopper.funnel_angle", s.funnel_angle);
    get_float("hopper.reflect_probability", s.reflect_probability);
    get_string("hopper.reinsert_velocity", reinsert);
    s.reinsert_velocity = choose<ReinsertVelocity>(
        "hopper.reinsert_velocity", reinsert,
        {{"keep", ReinsertVelocity::Keep}, {"zero", ReinsertVelocity::Zero}, {"column", ReinsertVelocity::Column}});
    get_float("hopper.insert_height", s.insert_height);

    std::vector<double> g;
    if (get_floats("gravity", g)) {
      if (g.size() != 2) fail("gravity", fmt::format("must be [gx, gy] (2 numbers), got {}", g.size()));
      s.gravity = {g[0], g[1]};
    }

    get_float("collisions.restitution", s.restitution);
    get_float("collisions.u_cut", s.u_cut);
    get_float("collisions.wall_tangential", s.wall_tangential);
    s.wall_normal = s.restitution;
    s.wall_normal_given = get_float("collisions.wall_normal", s.wall_normal);

    get_string("init.kind", init);
    s.init = choose<InitKind>("init.kind", init, {{"lattice", InitKind::Lattice}, {"random", InitKind::Random}});
    get_float("init.temperature", s.temperature);
    get_float("init.fill_height", s.fill_height);

    get_float("run.duration", s.duration);
    get_float("run.tau", s.tau);
    std::int64_t seed = static_cast<std::int64_t>(s.seed);
    get_int("run.seed", seed);
    if (seed < 0) fail("run.seed", fmt::format("= {} must be >= 0", seed));
    s.seed = static_cast<std::uint64_t>(seed);
    get_float("run.max_wall_seconds", s.max_wall_seconds);
    get_float("run.stop_when_clogged", s.stop_when_clogged);
    get_float("run.neighbour_box", s.neighbour_box);
    if (get_float("run.checkpoint_every", s.checkpoint_every) &&
        !(std::isfinite(s.checkpoint_every) && s.checkpoint_every >= 0))
      fail("run.checkpoint_every", fmt::format("= {} must be >= 0 (0 = no checkpoints)", s.checkpoint_every));

    get_int("output.trajectory_every", s.trajectory_every);
    get_int("output.pairs_every", s.pairs_every);
    get_float("fields.box", s.field_box);

    get_float("analysis.discard", s.discard);
    std::vector<double> region;
    if (get_floats("analysis.region_y", region)) {
      if (region.size() != 2) fail("analysis.region_y", fmt::format("must be [y0, y1] (2 numbers), got {}", region.size()));
      s.region_y0 = region[0], s.region_y1 = region[1];
    } else if (s.region_y1 > s.height) {
      // The paper's region [35, 70] of H = 76.5 does not fit a lower box:
      // take the same fractions of this box's height instead of refusing a
      // scene whose only fault is a default it never asked for.
      const SceneDesc paper;
      s.region_y0 = paper.region_y0 / paper.height * s.height;
      s.region_y1 = paper.region_y1 / paper.height * s.height;
    }
    // Likewise the default shear-layer margin (2 d) in a box too narrow for two of them.
    if (!get_float("analysis.wall_margin", s.wall_margin) && 2 * s.wall_margin >= s.width) s.wall_margin = s.width / 4;

    validate(s);
    return s;
  }

 private:
  // "file:line" of a key, "--set key" for an override, "file" if absent.
  std::string where(std::string_view key) const {
    if (overridden_.count(std::string(key))) return fmt::format("{} (--set {})", source_, key);
    auto node = table_.at_path(key).node();
    if (node && node->source().begin.line > 0) return fmt::format("{}:{}", source_, node->source().begin.line);
    return source_;
  }
  bool present(std::string_view key) const { return static_cast<bool>(table_.at_path(key)); }

  [[noreturn]] void fail(std::string_view key, std::string_view what) const {
    throw Error(fmt::format("{}: {} {}", where(key), key, what));
  }

  void check_keys() const {
    for (const auto& [k, node] : table_) {
      std::string top(k.str());
      if (const auto* sub = node.as_table(); sub && !find_spec(top)) {
        bool known_table = std::any_of(std::begin(kKeys), std::end(kKeys),
                                       [&](const KeySpec& s) { return s.key.starts_with(top + "."); });
        if (!known_table) unknown(top, node);
        for (const auto& [k2, node2] : *sub) {
          std::string dotted = top + "." + std::string(k2.str());
          if (!find_spec(dotted)) unknown(dotted, node2);
        }
      } else if (!find_spec(top)) {
        unknown(top, node);
      }
    }
  }
  [[noreturn]] void unknown(const std::string& key, const toml::node& node) const {
    std::string at = overridden_.count(key) ? fmt::format("{} (--set {})", source_, key)
                     : node.source().begin.line > 0 ? fmt::format("{}:{}", source_, node.source().begin.line)
                                                    : source_;
    throw Error(fmt::format("{}: unknown key '{}'{}", at, key, suggestion(key)));
  }

  void check_version() const {
    auto v = table_["version"];
    if (!v) throw Error(fmt::format("{}: missing 'version = 1' (top-level key, before any [table])", source_));
    auto i = v.value_exact<std::int64_t>();
    if (!i) fail("version", "must be an integer (version = 1)");
    if (*i != 1) fail("version", fmt::format("= {} is not supported (this hopperflow reads version 1)", *i));
  }

  const toml::node* node_of(std::string_view key) const {
    auto n = table_.at_path(key).node();
    if (n && n->is_table()) fail(key, fmt::format("must be {}, not a table", kind_name(find_spec(key)->kind)));
    return n;
  }
  [[noreturn]] void wrong_type(std::string_view key) const {
    fail(key, fmt::format("must be {}", kind_name(find_spec(key)->kind)));
  }
  bool get_float(std::string_view key, double& out) const {
    const toml::node* n = node_of(key);
    if (!n) return false;
    if (auto d = n->value_exact<double>()) out = *d;
    else if (auto i = n->value_exact<std::int64_t>()) out = static_cast<double>(*i);
    else wrong_type(key);
    if (!std::isfinite(out)) fail(key, "must be a finite number");
    return true;
  }
  // Integers, booleans and strings must have exactly their TOML type.
  template <class T>
  bool get_exact(std::string_view key, T& out) const {
    const toml::node* n = node_of(key);
    if (!n) return false;
    auto v = n->value_exact<T>();
    if (!v) wrong_type(key);
    out = *v;
    return true;
  }
  bool get_int(std::string_view key, std::int64_t& out) const { return get_exact(key, out); }
  bool get_bool(std::string_view key, bool& out) const { return get_exact(key, out); }
  bool get_string(std::string_view key, std::string& out) const { return get_exact(key, out); }
  bool get_floats(std::string_view key, std::vector<double>& out) const {
    const toml::node* n = node_of(key);
    if (!n) return false;
    const toml::array* a = n->as_array();
    if (!a) wrong_type(key);
    out.clear();
    for (const auto& e : *a) {
      if (auto d = e.value_exact<double>()) out.push_back(*d);
      else if (auto i = e.value_exact<std::int64_t>()) out.push_back(static_cast<double>(*i));
      else wrong_type(key);
      if (!std::isfinite(out.back())) fail(key, "must hold finite numbers");
    }
    return true;
  }
  template <class T>
  T choose(std::string_view key, const std::string& value,
           std::initializer_list<std::pair<std::string_view, T>> options) const {
    std::vector<std::string> names;
    for (const auto& [name, v] : options) {
      if (name == value) return v;
      names.push_back(fmt::format("\"{}\"", name));
    }
    fail(key, fmt::format("= \"{}\" must be one of {}", value, fmt::join(names, ", ")));
  }

  void read_species(SceneDesc& s, bool have_d, const std::vector<double>& d, bool have_f,
                    std::vector<double> f) const {
    if (!have_d && !have_f) return;
    if (!have_d) fail("particles.fractions", "given without particles.diameters");
    if (d.empty()) fail("particles.diameters", "must list at least one diameter");
    if (!have_f) f.assign(d.size(), 1.0);  // equal fractions by default
    if (f.size() != d.size())
      fail("particles.fractions", fmt::format("has {} entries but particles.diameters has {}", f.size(), d.size()));
    double sum = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d[i] <= 0) fail("particles.diameters", fmt::format("must be > 0 (entry {} is {})", i + 1, d[i]));
      if (f[i] < 0) fail("particles.fractions", fmt::format("must be >= 0 (entry {} is {})", i + 1, f[i]));
      sum += f[i];
    }
    if (!(sum > 0)) fail("particles.fractions", "must sum to more than 0");
    s.species.clear();
    for (std::size_t i = 0; i < d.size(); ++i) s.species.push_back({d[i], f[i] / sum});
  }

  void validate(const SceneDesc& s) const {
    try {
      scene::validate(s, [this](std::string_view key) { return present(key); });
    } catch (const SceneError& e) {
      throw Error(fmt::format("{}: {}", where(e.key()), e.what()));
    }
  }

  toml::table table_;
  std::string source_;
  std::set<std::string> overridden_;
};

// Applies one "a.b=value" override to `table`; returns the dotted key.
std::string apply_override(toml::table& table, const std::string& text, std::string_view source) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(fmt::format("{}: --set '{}' must look like key=value (e.g. --set hopper.opening=4.5)", source, text));
  std::string key = text.substr(0, eq);
  key.erase(key.find_last_not_of(" \t") + 1);
  key.erase(0, key.find_first_not_of(" \t"));
  toml::table holder;
  auto value = parse_override_value(holder, std::string_view(text).substr(eq + 1));
  toml::table* at = &table;
  std::size_t start = 0;
  for (;;) {
    auto dot = key.find('.', start);
    std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw Error(fmt::format("{}: --set '{}': empty key part", source, text));
    if (dot == std::string::npos) {
      at->insert_or_assign(part, *value.node());
      break;
    }
    auto* next = (*at)[part].as_table();
    if (!next) {
      if ((*at).contains(part))
        throw Error(fmt::format("{}: --set '{}': '{}' is not a table", source, text, key.substr(0, dot)));
      next = at->insert_or_assign(part, toml::table{}).first->second.as_table();
    }
    at = next;
    start = dot + 1;
  }
  return key;
}

}  // namespace

const std::vector<std::string_view>& known_keys() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> k;
    for (const auto& s : kKeys) k.push_back(s.key);
    return k;
  }();
  return keys;
}

SceneDesc parse_scene_text(std::string_view text, std::string_view source_name,
                           const std::vector<std::string>& overrides) {
  std::string source(source_name);
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw Error(fmt::format("{}:{}:{}: TOML syntax error: {}", source, b.line, b.column, e.description()));
  }
  std::set<std::string> overridden;
  for (const auto& o : overrides) overridden.insert(apply_override(table, o, source));

  std::string stored(text);
  if (!overrides.empty()) {
    std::ostringstream out;
    out << "# " << source << " with";
    for (const auto& o : overrides) out << " --set " << o;
    out << "\n" << table << "\n";
    stored = out.str();
  }
  // Moved, not copied: a copied toml++ node forgets its source line.
  SceneDesc s = SceneReader(std::move(table), source, overridden).read();
  s.source_path = source;
  s.toml_text = std::move(stored);
  return s;
}

SceneDesc parse_scene_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open scene file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene_text(text.str(), path.string(), overrides);
}

}  // namespace hopperflow::scene
