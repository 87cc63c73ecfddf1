// hopper — the one executable. main() is the only place that exits.
// Exit statuses (docs/cli.md): 0 success, 1 runtime error (bad input, I/O),
// 2 usage error, 70 internal error, 130 interrupted. Every error line starts
// "hopper <command>: error:".
#include <fmt/core.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/build_info.h"
#include "core/error.h"


namespace {

using hopperflow::app::ExitStatus;

std::vector<std::string> command_names(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

// The command named on the command line ("" if none): the first argument that is not an option.
std::string command_of(CLI::App& app, int argc, char** argv, std::string* first_word) {
  const auto names = command_names(app);
  for (int k = 1; k < argc; ++k) {
    std::string a = argv[k];
    if (a.empty() || a[0] == '-') continue;
    if (first_word) *first_word = a;
    for (const auto& n : names)
      if (n == a) return a;
    return "";
  }
  return "";
}

int usage_error(CLI::App& app, const std::string& command, const std::string& first_word, const CLI::ParseError& e) {
  const std::string prefix = command.empty() ? "hopper" : "hopper " + command;
  std::string what = e.what();
  std::string names;
  for (const auto& n : command_names(app)) names += (names.empty() ? "" : ", ") + n;
  if (command.empty() && !first_word.empty())
    what = fmt::format("unknown command '{}' (commands: {})", first_word, names);
  else if (command.empty())
    what = fmt::format("no command given (commands: {})", names);
  fmt::print(stderr, "{}: error: {}\nRun '{} --help' for usage.\n", prefix, what, prefix);
  return ExitStatus::kUsage;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hopper: event-driven simulation, analysis and rendering of dense granular hopper flow"};
  app.require_subcommand(1);
  app.set_version_flag("--version", hopperflow::app::version_text());
  app.footer(
      "Exit status: 0 success, 1 runtime error (bad input file, scene or I/O), 2 usage error, 70 internal error, "
      "130 interrupted (SIGINT/SIGTERM).");
  using namespace hopperflow::app;
  add_run_command(app);
  add_info_command(app);
  add_bench_command(app);
  add_analyze_command(app);
  add_render_command(app);
  add_figures_command(app);
  add_reproduce_command(app);
  add_export_command(app);
  // HOPPER_INTERNAL_ERROR (docs/cli.md): a command line that parses fails as a bug would, with an
  // exception that is not a hopperflow::Error, before its command runs; scripts can test status 70.
  app.parse_complete_callback([] {
    if (const char* v = std::getenv("HOPPER_INTERNAL_ERROR"); v && *v)
      throw std::logic_error(fmt::format("HOPPER_INTERNAL_ERROR={} is set: failing as on a bug", v));
  });
  std::string first_word;
  const std::string command = command_of(app, argc, argv, &first_word);
  const std::string prefix = command.empty() ? "hopper" : "hopper " + command;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return usage_error(app, command, first_word, e);
  } catch (const ExitCode& e) {
    return e.code;
  } catch (const hopperflow::Error& e) {
    fmt::print(stderr, "{}: error: {}\n", prefix, e.what());
    return ExitStatus::kError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: error: internal error: {}\n", prefix, e.what());
    return ExitStatus::kInternal;
  }
  return ExitStatus::kOk;
}
