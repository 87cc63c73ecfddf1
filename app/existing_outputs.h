#pragma once
// Outputs a command is about to write but that already exist: refused unless
// --force, so an earlier result is never replaced silently. (Run files have
// their own rule: io/run_writer.h.)
//
//   refuse_existing({"flow.mp4", "flow.panels.csv"}, force);
//   refuse_existing_in("out/tables", analysis::table_file_names(), "analysis tables", force);
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hopperflow::app {

// Throws Error "<path>: exists (not replaced; pass --force to replace it)" for
// the first of `paths` that exists, unless `force`.
void refuse_existing(const std::vector<std::filesystem::path>& paths, bool force);

// The same for a directory of outputs: throws if `dir` holds an entry whose
// name is in `names` (or, with `prefix`, starts with one of them), naming
// the entry and `what` the directory holds.
void refuse_existing_in(const std::filesystem::path& dir, const std::vector<std::string>& names, std::string_view what,
                        bool force, bool prefix = false);

}  // namespace hopperflow::app
