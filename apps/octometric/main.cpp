// octometric command-line tool: parse, call the library, map errors to exit codes.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>

#include "command_line.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/run_export.hpp"
#include "pipeline/run_hex.hpp"
#include "pipeline/run_metric.hpp"
#include "pipeline/run_octree.hpp"
#include "pipeline/run_skeleton.hpp"
#include "pipeline/run_surface.hpp"
#include "pipeline/run_tet.hpp"

namespace {

int fail(octometric::ExitCode code, const char* message) {
  std::cerr << "octometric: error: " << message << std::endl;
  return static_cast<int>(code);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace octometric;
  try {
    const app::Invocation inv = app::parse_command_line(argc, argv);
    if (inv.help_text) {
      std::cout << *inv.help_text;
      return 0;
    }
    set_log_quiet(inv.quiet);
    if (inv.command == "surface")
      pipeline::run_surface_command(inv.input, inv.out_dir, inv.options);
    else if (inv.command == "octree")
      pipeline::run_octree_command(inv.input, inv.out_dir, inv.options);
    else if (inv.command == "skeleton")
      pipeline::run_skeleton_command(inv.input, inv.out_dir, inv.options);
    else if (inv.command == "run")
      pipeline::run_command(inv.input, inv.out_dir, inv.options,
                            inv.exports_requested ? &inv.exports : nullptr);
    else if (inv.command == "hex")
      pipeline::run_hex_command(inv.input, inv.surface, inv.out_dir, inv.options);
    else if (inv.command == "export")
      pipeline::export_command(inv.input, inv.out_dir, inv.exports);
    else if (inv.command == "tet")
      pipeline::tet_command(inv.input, inv.field, inv.out_dir, inv.options);
    else if (inv.command == "query") {
      const auto how = inv.interpolation == "cell" ? metric::Interpolation::cell
                                                   : metric::Interpolation::log_euclidean;
      if (inv.points.empty()) {
        pipeline::query_command(inv.input, std::cin, "stdin", how, std::cout);
      } else {
        std::ifstream points(inv.points);
        if (!points) throw BadInput(inv.points + ": cannot open points file");
        pipeline::query_command(inv.input, points, inv.points, how, std::cout);
      }
    }
    return 0;
  } catch (const BadOption& e) {
    return fail(ExitCode::bad_option, e.what());
  } catch (const BadInput& e) {
    return fail(ExitCode::bad_input, e.what());
  } catch (const ResourceLimit& e) {
    return fail(ExitCode::resource_limit, e.what());
  } catch (const std::bad_alloc&) {
    return fail(ExitCode::resource_limit, "out of memory");
  } catch (const std::exception& e) {
    return fail(ExitCode::other, e.what());
  }
}
