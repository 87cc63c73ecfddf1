#include "sweep/plan.h"

#include <fmt/core.h>

#include <fstream>
#include <system_error>

#include "core/error.h"
#include "scene/scene_parser.h"

namespace hopperflow::sweep {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "hopperflow-sweep-plan";
constexpr int kVersion = 1;

std::string number(double v) { return fmt::format("{}", v); }

}  // namespace

std::string PlanItem::label() const { return fmt::format("opening {:g}, seed {}", opening, seed); }

Plan make_plan(const SweepSpec& spec) {
  if (!fs::exists(spec.scene)) throw Error(fmt::format("{}: scene file not found (--scene)", spec.scene.string()));
  if (!(spec.stop_clogged >= 0))
    throw Error(fmt::format("--stop-clogged = {:g} must be >= 0 (0 = never)", spec.stop_clogged));
  if (!(spec.duration >= 0)) throw Error(fmt::format("--duration = {:g} must be > 0", spec.duration));
  if (spec.openings.empty() || spec.seeds.empty()) throw Error("--openings and --seeds must name at least one value");
  if (spec.out_dir.empty()) throw Error("no output directory (-o)");
  Plan plan;
  plan.dir = fs::absolute(spec.out_dir).lexically_normal();
  plan.scene = fs::absolute(spec.scene).lexically_normal();
  plan.stop_clogged = spec.stop_clogged;
  for (double a : spec.openings)
    for (std::uint64_t seed : spec.seeds) {
      PlanItem it;
      it.index = plan.items.size();
      it.opening = a;
      it.seed = seed;
      it.output = plan.dir / "runs" / fmt::format("A{:g}_seed{}.h5", a, seed);
      it.sets = {fmt::format("hopper.opening={}", number(a)), fmt::format("run.seed={}", seed),
                 // one name per opening: seeds of an opening are one ensemble
                 fmt::format("name=\"A{:g}\"", a), fmt::format("run.stop_when_clogged={}", number(spec.stop_clogged))};
      if (spec.duration > 0) {
        it.sets.push_back(fmt::format("run.duration={}", number(spec.duration)));
        it.sets.push_back(fmt::format("analysis.discard={}", number(spec.duration / 2)));
      }
      for (const auto& other : plan.items)
        if (other.output == it.output)
          throw Error(fmt::format("opening {:g} and seed {} are listed twice (--openings, --seeds)", a, seed));
      item_scene(plan, it);  // a bad scene or opening fails here, before any run
      plan.items.push_back(std::move(it));
    }
  return plan;
}

SceneDesc item_scene(const Plan& plan, const PlanItem& item) {
  return scene::parse_scene_file(plan.scene.string(), item.sets);
}

std::vector<std::string> run_arguments(const Plan& plan, const PlanItem& item) {
  std::vector<std::string> args{"run", plan.scene.string(), "-o", item.output.string()};
  for (const auto& s : item.sets) args.insert(args.end(), {"--set", s});
  // Safe to repeat (a launcher's retry, a job array resubmitted after a
  // wall-time limit): an interrupted run is continued, a complete one kept.
  args.push_back("--continue");
  return args;
}

std::string shell_command(const std::string& executable, const std::vector<std::string>& args) {
  auto quote = [](const std::string& a) {
    if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,/:@%") ==
                          std::string::npos)
      return a;
    std::string q(1, '\'');
    for (char c : a) {
      if (c == '\'') q.append("'\\''");  // close, escaped quote, reopen
      else q.push_back(c);
    }
    q.push_back('\'');
    return q;
  };
  std::string line = quote(executable);
  for (const auto& a : args) {
    line.push_back(' ');
    line.append(quote(a));
  }
  return line;
}

nlohmann::json plan_json(const Plan& plan) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& it : plan.items)
    runs.push_back({{"index", it.index},
                    {"opening", it.opening},
                    {"seed", it.seed},
                    {"scene", plan.scene.string()},
                    {"set", it.sets},
                    {"output", it.output.string()}});
  return {{"format", kFormat},
          {"version", kVersion},
          {"dir", plan.dir.string()},
          {"scene", plan.scene.string()},
          {"stop_clogged", plan.stop_clogged},
          {"runs", runs}};
}

Plan plan_from_json(const nlohmann::json& j, const std::string& ctx) {
  auto need = [&](const nlohmann::json& o, const char* key, const std::string& where) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw Error(fmt::format("{}: {} has no \"{}\"", ctx, where, key));
    return o.at(key);
  };
  try {
    if (!j.is_object() || j.value("format", "") != kFormat)
      throw Error(fmt::format("{}: not a hopperflow sweep plan (no \"format\": \"{}\")", ctx, kFormat));
    if (j.value("version", 0) != kVersion)
      throw Error(fmt::format("{}: plan version {} is not supported (this hopperflow reads {})", ctx,
                              j.value("version", 0), kVersion));
    Plan plan;
    plan.dir = need(j, "dir", "the plan").get<std::string>();
    plan.scene = need(j, "scene", "the plan").get<std::string>();
    plan.stop_clogged = need(j, "stop_clogged", "the plan").get<double>();
    const auto& runs = need(j, "runs", "the plan");
    if (!runs.is_array()) throw Error(fmt::format("{}: \"runs\" must be a list", ctx));
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string where = fmt::format("runs[{}]", i);
      PlanItem it;
      it.index = need(runs[i], "index", where).get<std::size_t>();
      if (it.index != i) throw Error(fmt::format("{}: {} has index {} (must be {})", ctx, where, it.index, i));
      it.opening = need(runs[i], "opening", where).get<double>();
      it.seed = need(runs[i], "seed", where).get<std::uint64_t>();
      it.sets = need(runs[i], "set", where).get<std::vector<std::string>>();
      it.output = need(runs[i], "output", where).get<std::string>();
      if (need(runs[i], "scene", where).get<std::string>() != plan.scene.string())
        throw Error(fmt::format("{}: {} has another scene than the plan's", ctx, where));
      plan.items.push_back(std::move(it));
    }
    return plan;
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: malformed plan: {}", ctx, e.what()));
  }
}

void write_plan(const Plan& plan, std::string* note) {
  std::error_code ec;
  fs::create_directories(plan.dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create directory: {}", plan.dir.string(), ec.message()));
  const fs::path file = plan.file();
  const std::string text = plan_json(plan).dump(2) + "\n";
  if (fs::exists(file)) {
    std::ifstream in(file);
    std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (old == text) return;
    fs::rename(file, fs::path(file.string() + ".old"), ec);
    if (ec) throw Error(fmt::format("{}: cannot keep the earlier plan as plan.json.old: {}", file.string(), ec.message()));
    if (note) *note = fmt::format("{}: replaced an earlier, different plan (kept as plan.json.old)", file.string());
  }
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    out.flush();
    if (!out) throw Error(fmt::format("{}: cannot be written", tmp.string()));
  }
  fs::rename(tmp, file, ec);
  if (ec) throw Error(fmt::format("{}: cannot be written: {}", file.string(), ec.message()));
}

Plan read_plan(const fs::path& dir) {
  const fs::path file = fs::absolute(dir) / "plan.json";
  std::ifstream in(file);
  if (!in)
    throw Error(fmt::format("{}: no sweep plan here (make one with `hopper reproduce --plan -o {}`)", file.string(),
                            dir.string()));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
  return plan_from_json(j, file.string());
}

}  // namespace hopperflow::sweep
