#pragma once
// The box fields of a Frame (core/frame.h BoxFields), one entry each: the name
// stored under /observables/field_<name>, a label and unit as rich text
// (render/plot/rich_text.h markup: "σ_{xy}", "√(gd)"), whether the field
// can take both signs and whether it changes sign under the hopper's mirror
// x -> W - x, and how a time mean of it is taken. io, analysis,
// render and every error message that lists fields read them from here.
//
//   const FieldInfo& f = field_info("syy");          // throws, listing the names
//   std::string axis = labelled(f);                  // "σ_{yy}  (mg/d)"
//   if (const FieldInfo* g = find_field("vy")) ...   // nullptr if unknown
//   for (std::string_view n : kFieldNames) ...       // storage order
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "core/error.h"

namespace hopperflow {

// Storage order of the fields (the order of the BoxFields members).
enum class FieldId { count, vx, vy, phi, sxx, sxy, syx, syy, ncoll };

// How a time mean over windows is taken: velocities are means over the disks
// in the box, so windows weigh by the box's disk count (an empty box holds 0
// by convention and must not pull the mean to 0); the others are per window.
enum class FieldMean { per_window, per_disk };

struct FieldInfo {
  FieldId id;
  std::string_view name;         // stored name, command-line name
  std::string_view label;        // rich text symbol, e.g. "σ_{xy}"
  std::string_view unit;         // rich text unit in the paper's units ("" = dimensionless or a count)
  std::string_view description;  // a few words for help and error texts
  bool can_be_negative;          // both signs occur (velocities, shear stress)
  bool mirror_odd;               // odd under x -> W - x (v_x, σ_xy, σ_yx): a map of a hopper's mean takes both signs
  FieldMean mean;
};

// Units: lengths in small-disk diameters d, times in √(d/g), so velocities in
// √(gd) and the collisional stress in m g / d (compressive > 0).
inline constexpr FieldInfo kFields[] = {
    {FieldId::count, "count", "N", "", "disks in the box", false, false, FieldMean::per_window},
    {FieldId::vx, "vx", "v_x", "√(gd)", "horizontal velocity", true, true, FieldMean::per_disk},
    {FieldId::vy, "vy", "v_y", "√(gd)", "vertical velocity", true, false, FieldMean::per_disk},
    {FieldId::phi, "phi", "φ", "", "area fraction", false, false, FieldMean::per_window},
    {FieldId::sxx, "sxx", "σ_{xx}", "mg/d", "collisional normal stress xx", false, false, FieldMean::per_window},
    {FieldId::sxy, "sxy", "σ_{xy}", "mg/d", "collisional shear stress xy", true, true, FieldMean::per_window},
    {FieldId::syx, "syx", "σ_{yx}", "mg/d", "collisional shear stress yx", true, true, FieldMean::per_window},
    {FieldId::syy, "syy", "σ_{yy}", "mg/d", "collisional normal stress yy", false, false, FieldMean::per_window},
    {FieldId::ncoll, "ncoll", "N_{coll}", "", "disk-disk collisions in the window", false, false, FieldMean::per_window},
};
inline constexpr std::size_t kFieldCount = std::size(kFields);

namespace detail {
constexpr std::array<std::string_view, kFieldCount> field_names() {
  std::array<std::string_view, kFieldCount> n{};
  for (std::size_t k = 0; k < kFieldCount; ++k) n[k] = kFields[k].name;
  return n;
}
constexpr bool ids_in_order() {
  for (std::size_t k = 0; k < kFieldCount; ++k)
    if (static_cast<std::size_t>(kFields[k].id) != k) return false;
  return true;
}
}  // namespace detail
static_assert(detail::ids_in_order(), "kFields must list the fields in FieldId order");

// Names in storage order, as stored in /observables/field_<name>.
inline constexpr std::array<std::string_view, kFieldCount> kFieldNames = detail::field_names();

constexpr const FieldInfo& field_info(FieldId id) { return kFields[static_cast<std::size_t>(id)]; }

inline const FieldInfo* find_field(std::string_view name) {
  for (const FieldInfo& f : kFields)
    if (f.name == name) return &f;
  return nullptr;
}

// "count, vx, vy, ..." for error messages.
inline std::string field_name_list() {
  std::string s;
  for (const FieldInfo& f : kFields) s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}

// The field called `name`; throws hopperflow::Error naming it and listing the known ones.
inline const FieldInfo& field_info(std::string_view name) {
  if (const FieldInfo* f = find_field(name)) return *f;
  throw Error("'" + std::string(name) + "' is not a field (fields: " + field_name_list() + ")");
}

// Label with its unit in parentheses, the axis-label convention of the figures: "v_y  (√(gd))".
inline std::string labelled(const FieldInfo& f) {
  std::string s(f.label);
  if (!f.unit.empty()) s += "  (" + std::string(f.unit) + ")";
  return s;
}

}  // namespace hopperflow
