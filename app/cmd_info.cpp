// Placeholder until the owner of `hopper info` lands it.
#include "app/commands.h"
#include "core/error.h"

namespace hopperflow::app {
void add_info_command(CLI::App& app) {
  app.add_subcommand("info", "(not yet available)")->callback([] { throw Error("'hopper info' is not implemented yet"); });
}
}  // namespace hopperflow::app
