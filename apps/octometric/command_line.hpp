#pragma once
// Command-line and INI parsing for the octometric tool (Boost.Program_options). The
// commands and the stages each reads are in commands.hpp, each stage's keys in
// stage_options.hpp: --surface.feature-angle, or `feature-angle = 30` under `[surface]` in
// a --config file. The command line wins over the file.
#include <filesystem>
#include <optional>
#include <string>

#include "commands.hpp"
#include "pipeline/pipeline_options.hpp"
#include "stage_options.hpp"

namespace octometric::app {

struct Invocation {
  const Command* command = nullptr;  ///< nullptr for top-level --help / --version
  std::filesystem::path input;       ///< INPUT surface, or FIELD for hex, export and query
  std::filesystem::path out_dir;
  pipeline::PipelineOptions options;
  bool quiet = false;
  std::filesystem::path surface;  ///< hex: the solid's surface (required)
  std::filesystem::path field;    ///< tet: the field (required)
  std::string points;             ///< query: file of points (empty: stdin)
  metric::Interpolation interpolation = metric::Interpolation::cell;  ///< query
  ExportOptions exports;                 ///< export, and run with --export.formats
  bool exports_requested = false;        ///< run: --export.formats was given
  std::optional<std::string> help_text;  ///< set when --help was asked: print it and exit 0
};

/// Throws octometric::BadOption (exit code 2) for unknown commands, options or keys (with
/// the nearest known name), options the command does not read, malformed values and
/// missing required arguments. A --config file may hold the keys of any stage: those of
/// stages the command does not run are ignored.
Invocation parse_command_line(int argc, const char* const argv[]);

}  // namespace octometric::app
