#include "option_values.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace octometric::app {

std::string number_text(double v) {
  // Exponents only for what a person would write so (1e-07, 1e+20), not 4e+01 for 40.
  const bool exponent_ok = std::abs(v) < 1e-4 || std::abs(v) >= 1e16;
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v && (exponent_ok || !std::strchr(text, 'e'))) break;
  }
  return text;
}

}  // namespace octometric::app
