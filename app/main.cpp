// hopper — the one executable. main() is the only place that exits.
#include <fmt/core.h>

#include <cstdio>

#include "app/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"hopper: event-driven simulation, analysis and rendering of dense granular hopper flow"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hopperflow 0.1.0");
  using namespace hopperflow::app;
  add_run_command(app);
  add_info_command(app);
  add_bench_command(app);
  add_analyze_command(app);
  add_render_command(app);
  add_figures_command(app);
  add_reproduce_command(app);
  add_export_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ExitCode& e) {
    return e.code;
  } catch (const hopperflow::Error& e) {
    fmt::print(stderr, "hopper: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hopper: internal error: {}\n", e.what());
    return 2;
  }
  return 0;
}
