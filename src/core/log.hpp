#pragma once
// Progress lines on stderr tagged by stage ("[surface] welded 123 vertices").
// Quiet mode silences them; errors are reported by the caller, not here.
#include <string_view>

namespace octometric {

void set_log_quiet(bool quiet);
bool log_quiet();
void log_line(std::string_view stage, std::string_view message);

}  // namespace octometric
