#include "tetmesh/options.hpp"

#include <cmath>
#include <numbers>

#include "core/option_error.hpp"

namespace octometric::tetmesh {

void Options::validate() const {
  const OptionError bad{"tet"};
  // Below about 1 TetGen's refinement need not stop (every tet with a vertex nearer than
  // its circumradius would be split again).
  if (!(std::isfinite(radius_edge) && radius_edge >= 1)) bad("radius-edge", radius_edge, ">= 1");
  if (!(std::isfinite(size_factor) && size_factor > 0.05 && size_factor <= 20))
    bad("size-factor", size_factor, "in (0.05, 20]");
  if (!(coarsen_angle > 0 && coarsen_angle < std::numbers::pi / 2))
    bad("coarsen-angle", to_degrees(coarsen_angle), "in (0, 90) degrees");
  if (max_elements < 1) bad("max-elements", max_elements, ">= 1");
}

}  // namespace octometric::tetmesh
