// octometric command-line tool: parse, run the command, map errors to exit codes.
#include <omp.h>

#include <exception>
#include <iostream>
#include <new>

#include "command_line.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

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
    if (inv.options.threads > 0) omp_set_num_threads(inv.options.threads);
    inv.command->run(inv);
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
