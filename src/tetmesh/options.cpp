#include "tetmesh/options.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace octometric::tetmesh {
namespace {

template <typename T>
[[noreturn]] void bad(const std::string& key, T value, const std::string& range) {
  std::ostringstream s;
  s << "--tet." << key << " = " << value << ": must be " << range;
  throw BadOption(s.str());
}

}  // namespace

void Options::validate() const {
  // Below about 1 TetGen's refinement need not stop (every tet with a vertex nearer than
  // its circumradius would be split again).
  if (!(std::isfinite(radius_edge) && radius_edge >= 1)) bad("radius-edge", radius_edge, ">= 1");
  if (!(std::isfinite(size_factor) && size_factor > 0.05 && size_factor <= 20))
    bad("size-factor", size_factor, "in (0.05, 20]");
  if (!(coarsen_angle_deg > 0 && coarsen_angle_deg < 90))
    bad("coarsen-angle", coarsen_angle_deg, "in (0, 90) degrees");
  if (max_elements < 1) bad("max-elements", max_elements, ">= 1");
}

}  // namespace octometric::tetmesh
