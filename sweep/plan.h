#pragma once
// sweep::Plan — a sweep of openings and seeds as a list of independent runs,
// each a scene file plus key overrides, a seed and an output path. The plan is
// what a scheduler indexes: written as DIR/plan.json, executed item by item
// (locally, as a job array task, or by MPI ranks), then merged.
//
//   sweep::Plan plan = sweep::make_plan({.scene = "scenes/paper.toml", .openings = {4, 5}, .out_dir = "out"});
//   sweep::write_plan(plan);                 // out/plan.json
//   auto args = sweep::run_arguments(plan, plan.items[0]);  // {"run", scene, "-o", ..., "--set", ...}
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scene.h"

namespace hopperflow::sweep {

// What a user asks for (hopper reproduce's options).
struct SweepSpec {
  std::filesystem::path scene;                 // base scene file
  std::vector<double> openings{4, 5, 6, 7, 8};
  std::vector<std::uint64_t> seeds{1};
  double duration = 0;       // > 0: run.duration of every run (and analysis.discard = half); 0 = the scene's
  double stop_clogged = 10;  // run.stop_when_clogged of every run (= analyze's --clog-time)
  std::filesystem::path out_dir;
};

struct PlanItem {
  std::size_t index = 0;    // position in the plan (--task I)
  double opening = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> sets;   // --set overrides of the base scene, "key=value" (TOML value)
  std::filesystem::path output;    // run file, absolute
  std::string label() const;       // "opening 5, seed 1"
};

struct Plan {
  std::filesystem::path dir;    // absolute: plan.json, runs/, tables/, figures/
  std::filesystem::path scene;  // absolute path of the base scene
  double stop_clogged = 10;
  std::vector<PlanItem> items;

  std::filesystem::path file() const { return dir / "plan.json"; }
  std::filesystem::path tables_dir() const { return dir / "tables"; }
  std::filesystem::path figures_dir() const { return dir / "figures"; }
};

// Builds the plan; parses every item's scene, so a bad scene file, key or
// opening fails here (hopperflow::Error naming it) before anything runs.
Plan make_plan(const SweepSpec& spec);

// The scene a run of `item` simulates (base scene + overrides).
SceneDesc item_scene(const Plan& plan, const PlanItem& item);

// `hopper` arguments that run `item` on their own: {"run", SCENE, "-o", OUT, "--set", k=v, ..., "--continue"}
// (repeating them continues an interrupted run and keeps a complete one).
std::vector<std::string> run_arguments(const Plan& plan, const PlanItem& item);
// The same as one shell line, arguments quoted where needed.
std::string shell_command(const std::string& executable, const std::vector<std::string>& args);

nlohmann::json plan_json(const Plan& plan);
Plan plan_from_json(const nlohmann::json& j, const std::string& context);

// Writes DIR/plan.json atomically (temporary file, then rename). An earlier,
// different plan is kept as plan.json.old and `note` says so; an identical
// one is left alone. Throws Error naming the file if it cannot be written.
void write_plan(const Plan& plan, std::string* note = nullptr);
// Reads DIR/plan.json; the Error says to run `hopper reproduce --plan -o DIR` if it is missing.
Plan read_plan(const std::filesystem::path& dir);

}  // namespace hopperflow::sweep
