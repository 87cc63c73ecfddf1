// Placeholder until the owner of `hopper reproduce` lands it.
#include "app/commands.h"
#include "core/error.h"

namespace hopperflow::app {
void add_reproduce_command(CLI::App& app) {
  app.add_subcommand("reproduce", "(not yet available)")->callback([] { throw Error("'hopper reproduce' is not implemented yet"); });
}
}  // namespace hopperflow::app
