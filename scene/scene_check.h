#pragma once
// What a valid scene is: the one set of rules the parser applies after
// reading a file and the engine applies before building a simulation, and an
// estimate of the memory a scene needs before anything is allocated.
// Links only core and fmt (no TOML), so the engine can call it.
//
//   scene::validate(s);                                 // throws SceneError
//   scene::check_memory(s, scene::machine_memory());    // throws SceneError
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/scene.h"

namespace hopperflow::scene {

// A value outside its bounds. what() is "<key> <what is wrong>", e.g.
// "run.tau = 0 must be > 0"; key() lets the parser add the file and line.
class SceneError : public Error {
 public:
  SceneError(std::string key, const std::string& what) : Error(what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// Whether the scene text gave `key` (messages then omit "(default)").
using KeyGiven = std::function<bool(std::string_view key)>;

// Which rules: all of them (a scene from a file), or only those without
// which the engine cannot run (a scene built in code may be pathological on
// purpose, e.g. to test the watchdog: an opening no disk passes, a u_cut far
// above the scene's speeds).
enum class Rules { All, Runnable };

// Every value against its physical bounds (scenes/README.md, "Bounds").
// Throws SceneError naming the first key out of bounds and the bound.
void validate(const SceneDesc& s, const KeyGiven& given = {}, Rules rules = Rules::All);

// What a scene costs in memory before its first event: disks, neighbour cells,
// the initial lattice and the coarse-graining grid.
struct MemoryEstimate {
  double disks = 0, cells = 0, lattice = 0, fields = 0;  // bytes
  double total() const { return disks + cells + lattice + fields; }
};
MemoryEstimate memory_estimate(const SceneDesc& s);

// Physical memory of this machine in bytes (0 if unknown).
double machine_memory();

// Throws SceneError (naming the key that dominates the estimate, and the
// estimate) if the scene needs more than `available` bytes.
void check_memory(const SceneDesc& s, double available);

}  // namespace hopperflow::scene
