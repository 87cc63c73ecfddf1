// Placeholder until the owner of `hopper figures` lands it.
#include "app/commands.h"
#include "core/error.h"

namespace hopperflow::app {
void add_figures_command(CLI::App& app) {
  app.add_subcommand("figures", "(not yet available)")->callback([] { throw Error("'hopper figures' is not implemented yet"); });
}
}  // namespace hopperflow::app
