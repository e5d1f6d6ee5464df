#include "core/memory.hpp"

#include <unistd.h>

#include <fstream>
#include <string>

namespace octometric {
namespace {
double status_field_mb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      // "VmHWM:     12345 kB"
      const double kb = std::stod(line.substr(key.size()));
      return kb / 1024.0;
    }
  }
  return 0.0;
}
}  // namespace

double peak_rss_mb() {
  return status_field_mb("VmHWM:");
}
double current_rss_mb() {
  return status_field_mb("VmRSS:");
}

double physical_memory_mb() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return 0.0;
  return static_cast<double>(pages) * static_cast<double>(page_size) / (1024.0 * 1024.0);
}

}  // namespace octometric
