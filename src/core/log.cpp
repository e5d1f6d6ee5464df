#include "core/log.hpp"

#include <atomic>
#include <cstdio>
#include <string>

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
  std::string line = "[" + std::string(stage) + "] " + std::string(message) + "\n";
  std::fputs(line.c_str(), stderr);
}

}  // namespace octometric
