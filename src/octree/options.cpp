#include "octree/options.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "core/option_error.hpp"
#include "octree/octant.hpp"

namespace octometric::octree {
namespace {

template <typename T>
std::string text(T v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void Options::validate() const {
  const OptionError bad{"octree"};
  if (!(std::isfinite(h_min) && h_min >= 0))
    bad("h-min", h_min, ">= 0 (0: the bounding-box diagonal / 512)");
  if (!(std::isfinite(h_max) && h_max >= 0))
    bad("h-max", h_max, ">= 0 (0: the bounding-box diagonal / 8)");
  if (h_min > 0 && h_max > 0 && h_min > h_max)
    throw BadOption("--octree.h-min = " + text(h_min) + " exceeds --octree.h-max = " + text(h_max) +
                    ": h-min must be <= h-max");
  if (!(curvature_angle > 0 && curvature_angle <= std::numbers::pi))
    bad("curvature-angle", to_degrees(curvature_angle), "in (0, 180] degrees");
  if (max_level < 0 || max_level > kMaxLevel)
    bad("max-level", max_level, "in [0, " + std::to_string(kMaxLevel) + "] (0: no cap)");
  if (max_leaves < 0) bad("max-leaves", max_leaves, ">= 0 (0: derived from physical memory)");
  // The surface must stay off the root's faces: exterior cells are found from them.
  if (!(padding > 0 && padding <= 1))
    bad("padding", padding, "in (0, 1] (a fraction of the largest extent)");
}

}  // namespace octometric::octree
