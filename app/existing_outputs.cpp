#include "app/existing_outputs.h"

#include <fmt/core.h>

#include "core/error.h"

namespace hopperflow::app {
namespace fs = std::filesystem;

void refuse_existing(const std::vector<fs::path>& paths, bool force) {
  if (force) return;
  std::error_code ec;
  for (const auto& p : paths)
    if (fs::exists(fs::symlink_status(p, ec)))
      throw Error(fmt::format("{}: exists (not replaced; pass --force to replace it)", p.string()));
}

void refuse_existing_in(const fs::path& dir, const std::vector<std::string>& names, std::string_view what, bool force,
                        bool prefix) {
  std::error_code ec;
  if (force || !fs::is_directory(dir, ec)) return;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    for (const auto& n : names)
      if (prefix ? name.starts_with(n) : name == n)
        throw Error(fmt::format("{}: holds earlier {} ({}); not replaced: pass --force to replace them, or choose "
                                "another -o",
                                dir.string(), what, name));
  }
}

}  // namespace hopperflow::app
