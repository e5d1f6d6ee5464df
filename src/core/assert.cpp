#include "core/assert.hpp"

namespace octometric::detail {

void assertion_failed(const char* condition, const char* file, int line,
                      const std::string& message) {
  throw InternalError(std::string("internal error: ") + message + " [" + condition + "] at " +
                      file + ":" + std::to_string(line));
}

}  // namespace octometric::detail
