#pragma once
// One function per `hopper` subcommand; each registers its options and a
// callback on the CLI11 app. Callbacks report failure by throwing
// hopperflow::Error (or ExitCode); only main() turns that into an exit status.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

namespace hopperflow::app {

// Exit statuses of `hopper` (docs/cli.md).
struct ExitStatus {
  static constexpr int kOk = 0;
  static constexpr int kError = 1;         // runtime error: bad input file, scene, I/O
  static constexpr int kUsage = 2;         // bad command line
  static constexpr int kInternal = 70;     // a bug (EX_SOFTWARE)
  static constexpr int kInterrupted = 130; // SIGINT/SIGTERM: partial results kept
};

// Thrown by a command that must end with a specific exit status (e.g. 130
// after SIGINT) once it has already printed what happened.
struct ExitCode {
  int code;
};

// This binary's provenance: "hopperflow 0.1.0+g<commit> ..." for --version,
// and {version, commit, dirty, build_flags} for --json outputs (app/main.cpp).
std::string version_text();
nlohmann::json build_info_json();

void add_run_command(CLI::App& app);        // app/cmd_run.cpp
void add_info_command(CLI::App& app);       // app/cmd_info.cpp
void add_bench_command(CLI::App& app);      // app/cmd_bench.cpp
void add_analyze_command(CLI::App& app);    // app/cmd_analyze.cpp
void add_render_command(CLI::App& app);     // app/cmd_render.cpp
void add_figures_command(CLI::App& app);    // app/cmd_figures.cpp
void add_reproduce_command(CLI::App& app);  // app/cmd_reproduce.cpp
void add_export_command(CLI::App& app);     // app/cmd_export.cpp

}  // namespace hopperflow::app
