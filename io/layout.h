#pragma once
// Names and paths of the run-file layout (io/RUNFILE.md), shared by the
// writer and the reader so the two cannot drift apart. Private to io/.
#include <string_view>

namespace hopperflow::io::layout {

inline constexpr std::string_view kFormat = "hopperflow-run";
inline constexpr int kFormatVersion = 2;  // 2: pairs as i/j/count columns

inline constexpr const char* kParticles = "/particles/hopper";
inline constexpr const char* kPosition = "/particles/hopper/position";
inline constexpr const char* kVelocity = "/particles/hopper/velocity";
inline constexpr const char* kCollisions = "/particles/hopper/collisions";
inline constexpr const char* kRadius = "/particles/hopper/radius";
inline constexpr const char* kSpecies = "/particles/hopper/species";
inline constexpr const char* kObservables = "/observables";
inline constexpr const char* kFields = "/observables/fields";
inline constexpr const char* kSystemStress = "/observables/system_stress";
inline constexpr const char* kPairs = "/observables/pairs";
inline constexpr const char* kParameters = "/parameters";
inline constexpr const char* kStatus = "/parameters/status";
inline constexpr const char* kSceneToml = "/parameters/scene_toml";

// Global series under /observables/<name>, one float64 per frame.
inline constexpr std::string_view kSeriesNames[] = {
    "kinetic_energy", "potential_energy", "events",       "collisions",       "wall_collisions",
    "exits",          "reflections",      "reinsertions", "window_collisions"};

// Frames between flushes of buffered data and status (a killed run loses at most this many).
inline constexpr long kFlushEveryFrames = 50;
// Target size of one compressed chunk before compression.
// 64 KiB: the smallest files at a moderate write time, as partial chunks are
// recompressed at every flush (measurements in docs/run-file.md).
inline constexpr unsigned long kChunkBytes = 64 * 1024;
inline constexpr unsigned kDeflateLevel = 4;

}  // namespace hopperflow::io::layout
