#pragma once
// Command-line and INI parsing for the octometric tool (Boost.Program_options).
// Keys mirror the option structs: --surface.feature-angle, or `feature-angle = 30`
// under `[surface]` in a --config file. The command line wins over the file.
#include <filesystem>
#include <optional>
#include <string>

#include "pipeline/pipeline_options.hpp"
#include "pipeline/run_export.hpp"

namespace octometric::app {

struct Invocation {
  std::string command;  ///< "surface", "octree", "skeleton", "run", "hex", "tet", "export",
                        ///< "query", or empty for top-level --help / --version
  std::filesystem::path input;  ///< INPUT surface, or FIELD for hex and query
  std::filesystem::path out_dir;
  pipeline::PipelineOptions options;
  bool quiet = false;
  std::filesystem::path surface;         ///< hex: the solid's surface (required)
  std::filesystem::path field;           ///< tet: the field (required)
  std::string points;                    ///< query: file of points (empty: stdin)
  std::string interpolation = "cell";    ///< query: cell or log-euclidean
  pipeline::ExportOptions exports;       ///< export, and run with --export.formats
  bool exports_requested = false;        ///< run: --export.formats was given
  std::optional<std::string> help_text;  ///< set when --help was asked: print it and exit 0
};

/// Throws octometric::BadOption (exit code 2) for unknown commands, options or keys,
/// malformed values and missing required arguments.
Invocation parse_command_line(int argc, const char* const argv[]);

}  // namespace octometric::app
