#include "core/log.hpp"

#include <atomic>
#include <cstdio>

namespace octometric {
namespace {
std::atomic<bool> g_quiet{false};
}

void set_log_quiet(bool quiet) {
  g_quiet = quiet;
}
bool log_quiet() {
  return g_quiet;
}

void log_line(std::string_view stage, std::string_view message) {
  if (g_quiet) return;
  // One fprintf per line so lines from different threads do not interleave.
  std::fprintf(stderr, "[%.*s] %.*s\n", int(stage.size()), stage.data(), int(message.size()),
               message.data());
}

}  // namespace octometric
