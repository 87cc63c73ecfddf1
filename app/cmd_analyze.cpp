// Placeholder until the owner of `hopper analyze` lands it.
#include "app/commands.h"
#include "core/error.h"

namespace hopperflow::app {
void add_analyze_command(CLI::App& app) {
  app.add_subcommand("analyze", "(not yet available)")->callback([] { throw Error("'hopper analyze' is not implemented yet"); });
}
}  // namespace hopperflow::app
