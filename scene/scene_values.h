#pragma once
// The parsed values of a SceneDesc under their dotted TOML keys: what
// /parameters/scene stores as attributes, what `hopper info` prints, and a
// canonical TOML text for scenes built in code.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "core/scene.h"

namespace hopperflow::scene {

using SceneValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

struct KeyValue {
  std::string key;  // dotted TOML key, e.g. "hopper.opening"
  SceneValue value;
};

// All values of `s`, one per TOML key, in scenes/README.md order.
//
//   for (auto& [key, value] : scene::scene_values(s)) fmt::print("{}\n", key);
std::vector<KeyValue> scene_values(const SceneDesc& s);

// A complete TOML text that parses back to `s` (floats in shortest exact form).
//
//   std::string text = scene::scene_to_toml(s);
std::string scene_to_toml(const SceneDesc& s);

// A value as TOML text: 1.5, "closed", [1.0, 1.2], true.
std::string to_toml_value(const SceneValue& v);

}  // namespace hopperflow::scene
