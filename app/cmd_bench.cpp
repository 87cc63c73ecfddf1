// Placeholder until the owner of `hopper bench` lands it.
#include "app/commands.h"
#include "core/error.h"

namespace hopperflow::app {
void add_bench_command(CLI::App& app) {
  app.add_subcommand("bench", "(not yet available)")->callback([] { throw Error("'hopper bench' is not implemented yet"); });
}
}  // namespace hopperflow::app
