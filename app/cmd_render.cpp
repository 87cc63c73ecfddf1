// Placeholder until the owner of `hopper render` lands it.
#include "app/commands.h"
#include "core/error.h"

namespace hopperflow::app {
void add_render_command(CLI::App& app) {
  app.add_subcommand("render", "(not yet available)")->callback([] { throw Error("'hopper render' is not implemented yet"); });
}
}  // namespace hopperflow::app
