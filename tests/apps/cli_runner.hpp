#pragma once
// Runs the octometric command-line tool in a child process for end-to-end tests.
#include <filesystem>
#include <string>

#include "temp_dir.hpp"

namespace octometric::testing {

struct CliResult {
  int exit_code = -1;
  std::string err;  ///< everything the tool wrote on stderr
  std::string out;  ///< everything the tool wrote on stdout
};

/// Runs `octometric ARGS` (ARGS already shell-quoted as needed).
CliResult run_cli(const std::string& args);

/// Single-quotes a path for /bin/sh.
std::string quote(const std::filesystem::path& p);

}  // namespace octometric::testing
