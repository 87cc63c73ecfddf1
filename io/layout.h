#pragma once
// Names and paths of the run-file layout (io/RUNFILE.md), shared by the
// writer and the reader so the two cannot drift apart. Private to io/.
#include <string_view>

namespace hopperflow::io::layout {

inline constexpr std::string_view kFormat = "hopperflow-run";
// 3: H5MD 1.1 throughout (box fields as /observables/field_<f>, pairs in
//    /hopperflow/pairs, units module, image); 2: fields in /observables/fields,
//    pairs in /observables/pairs, stress [n][4]; 1: pairs as value [rows][3].
inline constexpr int kFormatVersion = 3;
inline constexpr int kOldestReadableVersion = 2;

inline constexpr const char* kParticles = "/particles/hopper";
inline constexpr const char* kPosition = "/particles/hopper/position";
inline constexpr const char* kVelocity = "/particles/hopper/velocity";
inline constexpr const char* kCollisions = "/particles/hopper/collisions";
inline constexpr const char* kRadius = "/particles/hopper/radius";
inline constexpr const char* kSpecies = "/particles/hopper/species";
inline constexpr const char* kImage = "/particles/hopper/image";
inline constexpr const char* kUnits = "/h5md/modules/units";
inline constexpr const char* kObservables = "/observables";
inline constexpr const char* kSystemStress = "/observables/system_stress";
inline constexpr const char* kProject = "/hopperflow";  // the project's own data, outside H5MD's groups
inline constexpr const char* kPairs = "/hopperflow/pairs";
// Box field `name` is the observable /observables/field_<name>.
inline constexpr const char* kFieldPrefix = "/observables/field_";
// Format version 2 paths (still read).
inline constexpr const char* kFieldsV2 = "/observables/fields";
inline constexpr const char* kPairsV2 = "/observables/pairs";
inline constexpr const char* kParameters = "/parameters";
inline constexpr const char* kStatus = "/parameters/status";
inline constexpr const char* kSceneToml = "/parameters/scene_toml";

// Global series under /observables/<name>, one float64 per frame.
inline constexpr std::string_view kSeriesNames[] = {
    "kinetic_energy", "potential_energy", "events",       "collisions",       "wall_collisions",
    "exits",          "reflections",      "reinsertions", "window_collisions"};

// H5MD units module: the unit system and the unit strings of every dimensional
// quantity (lengths in small-disk diameters d, masses in small-disk masses m_d,
// times in t_g = sqrt(d/g); see io/RUNFILE.md).
inline constexpr const char* kUnitSystem = "hopperflow";
inline constexpr const char* kUnitLength = "d";
inline constexpr const char* kUnitTime = "t_g";
inline constexpr const char* kUnitVelocity = "d t_g-1";
inline constexpr const char* kUnitEnergy = "m_d d+2 t_g-2";
inline constexpr const char* kUnitStress = "m_d t_g-2";  // 2D stress: force per length
inline constexpr const char* kUnitFrequency = "t_g-1";

// Frames between flushes of buffered data and status (a killed run loses at most this many).
inline constexpr long kFlushEveryFrames = 50;
// Target size of one compressed chunk before compression.
// 64 KiB: the smallest files at a moderate write time, as partial chunks are
// recompressed at every flush (measurements in docs/run-file.md).
inline constexpr unsigned long kChunkBytes = 64 * 1024;
inline constexpr unsigned kDeflateLevel = 4;

}  // namespace hopperflow::io::layout
