#include "cli.hpp"

#include <algorithm>
#include <iostream>

namespace safeset::cli {

void addVerbosityFlags(CLI::App& sub, Verbosity& verbosity, const std::string& verbose_help) {
  CLI::Option* quiet = sub.add_flag_callback(
      "--quiet,-q", [&verbosity] { verbosity = Verbosity::Quiet; }, "print nothing but errors");
  sub.add_flag_callback("--verbose,-v", [&verbosity] { verbosity = Verbosity::Verbose; }, verbose_help)
      ->excludes(quiet);
}

int printError(const std::string& message, int code) {
  std::string line = message;
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::cerr << "safeset: error: " << line << std::endl;
  return code;
}

}  // namespace safeset::cli
