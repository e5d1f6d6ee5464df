#include "surface/text_scanner.hpp"

#include <cstdlib>
#include <string>

namespace octometric::surface::detail::scanner_internal {

// from_chars reports underflow ("1e-400") and overflow ("1e400") alike; strtod tells them
// apart. Cold path: real files almost never get here.
NumberParse parse_out_of_range(std::string_view token, double& value) {
  const std::string copy(token);
  char* end = nullptr;
  const double v = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size()) return NumberParse::not_a_number;
  if (!std::isfinite(v)) return NumberParse::not_finite;
  value = v;
  return NumberParse::ok;
}

}  // namespace octometric::surface::detail::scanner_internal
