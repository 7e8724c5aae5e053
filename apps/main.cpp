// The `safeset` command-line tool: one subcommand per apps/<name>_command.cpp (see cli.hpp).
//
// Exit codes (docs/cli.md "Exit codes"): 0 success; otherwise the safeset::ErrorCode of the failure
// (2 invalid input, including command-line errors; 3 infeasible; 4 solver failure; 5 not
// certified or a simulated violation; 6 I/O; 70 internal). Errors are one line on stderr:
// "safeset: error: <message>".
#include <CLI/CLI.hpp>

#include <exception>
#include <new>
#include <string>
#include <vector>

#include "cli.hpp"
#include "safeset/core/error.hpp"
#include "safeset/formats/version.hpp"

int main(int argc, char** argv) {
  using safeset::ErrorCode;
  using safeset::cli::printError;
  CLI::App app{"safeset: reachable sets and safe sets of linear sampled-data systems"};
  app.set_version_flag("--version", std::string(safeset::safesetVersion()));
  app.require_subcommand(1);

  const std::vector<safeset::cli::Command> commands = {
      safeset::cli::addReachCommand(app),
      safeset::cli::addSynthCommand(app),
      safeset::cli::addSimulateCommand(app),
      safeset::cli::addPlotCommand(app),
      safeset::cli::addTrafficCommand(app),
      safeset::cli::addIdentifyCommand(app),
      safeset::cli::addMpcCommand(app),
      safeset::cli::addBatchCommand(app),
      safeset::cli::addFilterCommand(app),
  };

  // CLI11 would report an unknown command as "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const auto& command : commands) {
      known = known || command.app->check_name(argv[1]);
      names += (names.empty() ? "" : ", ") + command.app->get_name();
    }
    if (!known) {
      return printError(std::string("unknown command '") + argv[1] + "' (commands: " + names + "; see 'safeset --help')",
                        static_cast<int>(ErrorCode::InvalidInput));
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return printError(std::string(e.what()) + " (see 'safeset --help')", static_cast<int>(ErrorCode::InvalidInput));
  }

  try {
    for (const auto& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    return printError("no command given (see 'safeset --help')", static_cast<int>(ErrorCode::InvalidInput));
  } catch (const safeset::Error& e) {
    return printError(e.what(), static_cast<int>(e.code()));
  } catch (const std::bad_alloc&) {
    return printError("out of memory", static_cast<int>(ErrorCode::Internal));
  } catch (const std::exception& e) {
    return printError(std::string("internal error: ") + e.what(), static_cast<int>(ErrorCode::Internal));
  } catch (...) {
    return printError("internal error: unknown exception", static_cast<int>(ErrorCode::Internal));
  }
}
