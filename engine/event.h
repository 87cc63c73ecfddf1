#pragma once
// engine::Event — a disk's scheduled event: what it hits next. Its time is
// kept in the EventQueue and in the disk's record. A disk–disk event carries
// the partner's event counter at prediction time: if the partner has changed
// since, the event is stale (lazy invalidation).
//
//   Event ev{j, counter_of_j, Kind::Disk, 0};
//   kind_name(ev.kind);   // "disk"
#include <cstdint>

namespace hopperflow::engine {

// Disk: another disk; BoxExit: the edge of its neighbour box; Wall, Corner,
// Outlet: the container (engine/boundary.h, aux = which wall or corner);
// Reinsert: a pending re-insertion at the top.
enum class Kind : std::uint8_t { None, Disk, BoxExit, Wall, Corner, Outlet, Reinsert };

struct Event {
  std::uint32_t partner = 0;
  std::uint32_t partner_counter = 0;
  Kind kind = Kind::None;
  std::uint8_t aux = 0;
};

inline const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Disk: return "disk";
    case Kind::BoxExit: return "neighbour-box exit";
    case Kind::Wall: return "wall";
    case Kind::Corner: return "corner";
    case Kind::Outlet: return "outlet";
    case Kind::Reinsert: return "re-insertion";
    default: return "none";
  }
}

}  // namespace hopperflow::engine
