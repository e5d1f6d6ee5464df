#pragma once
// OM_ASSERT(cond, message): checks an invariant in every build type and throws
// octometric::InternalError naming the condition, file and line.
#include <string>

#include "core/error.hpp"

namespace octometric::detail {
[[noreturn]] void assertion_failed(const char* condition, const char* file, int line,
                                   const std::string& message);
}

#define OM_ASSERT(cond, message)                                                               \
  do {                                                                                         \
    if (!(cond)) ::octometric::detail::assertion_failed(#cond, __FILE__, __LINE__, (message)); \
  } while (false)
