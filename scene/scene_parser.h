#pragma once
// Scene parsing: TOML text -> validated SceneDesc (keys: scenes/README.md).
// Unknown keys, wrong types and impossible values throw hopperflow::Error
// naming the file, the line and the key, e.g.
//   "scenes/x.toml:12: unknown key 'hopper.openng' (did you mean 'hopper.opening'?)"
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/scene.h"

namespace hopperflow::scene {

// Parses a scene file. `overrides` are "dotted.key=value" strings (the
// --set options); each value is parsed as TOML (a bare word that is not
// valid TOML is taken as a string), applied before validation, and the
// resulting text is kept in SceneDesc::toml_text.
//
//   auto s = scene::parse_scene_file("scenes/paper.toml", {"hopper.opening=4.5", "run.seed=7"});
SceneDesc parse_scene_file(const std::filesystem::path& path,
                           const std::vector<std::string>& overrides = {});

// Same for text already in memory; `source_name` is used in error messages.
//
//   auto s = scene::parse_scene_text("version = 1\n[box]\nwidth = 10\n", "inline");
SceneDesc parse_scene_text(std::string_view text, std::string_view source_name,
                           const std::vector<std::string>& overrides = {});

// Every key a scene may contain, as "table.key" ("version", "name" and
// "gravity" at top level).
const std::vector<std::string_view>& known_keys();

}  // namespace hopperflow::scene
