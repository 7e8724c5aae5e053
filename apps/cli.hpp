#pragma once
// Shared pieces of the `safeset` command-line tool. Each subcommand lives in its own
// apps/<name>_command.cpp: `add<Name>Command` registers its options on the top-level app and
// returns the function that runs it once parsed. The commands stay thin: their logic is a job
// (include/safeset/jobs/, tested in tests/jobs/) and their figures come from plot/.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace safeset::cli {

/// Runs a parsed subcommand; returns the process exit code (docs/cli.md "Exit codes").
using CommandRunner = std::function<int()>;

struct Command {
  CLI::App* app = nullptr;
  CommandRunner run;
};

enum class Verbosity { Quiet, Normal, Verbose };

/// Adds --quiet/-q and --verbose/-v (mutually exclusive) to `sub`; `verbosity` is set on parse.
void addVerbosityFlags(CLI::App& sub, Verbosity& verbosity, const std::string& verbose_help);

/// Prints "safeset: error: <message>" (one line) on stderr and returns `code`.
int printError(const std::string& message, int code);

Command addReachCommand(CLI::App& app);
Command addSynthCommand(CLI::App& app);
Command addSimulateCommand(CLI::App& app);
Command addPlotCommand(CLI::App& app);
Command addTrafficCommand(CLI::App& app);
Command addIdentifyCommand(CLI::App& app);
Command addMpcCommand(CLI::App& app);
/// `batch` hands its arguments to the Python package safeset.batch (apps/batch_command.cpp).
Command addBatchCommand(CLI::App& app);
Command addFilterCommand(CLI::App& app);

}  // namespace safeset::cli
