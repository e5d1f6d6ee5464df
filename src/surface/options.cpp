#include "surface/options.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace octometric::surface {

void Options::validate() const {
  auto bad = [](const std::string& key, double v, const std::string& range) {
    throw BadOption("--surface." + key + " = " + std::to_string(v) + ": must be " + range);
  };
  if (!(weld_tolerance >= 0 && weld_tolerance < 0.1))
    bad("weld-tolerance", weld_tolerance, "in [0, 0.1) (relative to the bounding-box diagonal)");
  if (!(area_tolerance >= 0 && area_tolerance < 0.1))
    bad("area-tolerance", area_tolerance, "in [0, 0.1)");
  if (!(feature_angle_deg >= 0 && feature_angle_deg <= 180))
    bad("feature-angle", feature_angle_deg, "in [0, 180] degrees");
}

}  // namespace octometric::surface
