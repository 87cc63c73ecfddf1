// Placeholder until the owner of `hopper run` lands it.
#include "app/commands.h"
#include "core/error.h"

namespace hopperflow::app {
void add_run_command(CLI::App& app) {
  app.add_subcommand("run", "(not yet available)")->callback([] { throw Error("'hopper run' is not implemented yet"); });
}
}  // namespace hopperflow::app
