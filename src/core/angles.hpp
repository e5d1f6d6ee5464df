#pragma once
// Angles are radians everywhere in the library; degrees exist only at the command line
// and in INI files (apps/octometric) and in summary keys ending in _deg. These two
// functions are the one conversion between them.
#include <cmath>
#include <numbers>

namespace octometric {

/// Degrees to radians, computed as deg · π / 180 (in that order: every option given in
/// degrees has always been converted so, and the figures depend on the last bit).
constexpr double to_radians(double degrees) {
  return degrees * std::numbers::pi / 180;
}

/// Radians to degrees, rounded to 1e-9° so that to_radians(120) prints as 120. For any
/// angle in [-360, 360] with at most nine decimals, to_degrees(to_radians(d)) == d exactly
/// (code that still works in degrees gets back the value that was given).
inline double to_degrees(double radians) {
  return std::round(radians * (180 / std::numbers::pi) * 1e9) / 1e9;
}

}  // namespace octometric
