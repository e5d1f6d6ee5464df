#pragma once
// Numbers as text for progress lines: a fixed count of decimals ("0.913"), a percentage.
#include <cstdio>
#include <string>

namespace octometric {

/// `v` with `digits` decimals (printf's %.*f).
inline std::string decimals(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// `fraction` as a percentage with one decimal ("48.8%").
inline std::string percent(double fraction) {
  return decimals(100 * fraction, 1) + "%";
}

}  // namespace octometric
