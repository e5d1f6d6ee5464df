#include "surface/options.hpp"

#include <numbers>

#include "core/option_error.hpp"

namespace octometric::surface {

void Options::validate() const {
  const OptionError bad{"surface"};
  if (!(weld_tolerance >= 0 && weld_tolerance < 0.1))
    bad("weld-tolerance", weld_tolerance, "in [0, 0.1) (relative to the bounding-box diagonal)");
  if (!(area_tolerance >= 0 && area_tolerance < 0.1))
    bad("area-tolerance", area_tolerance, "in [0, 0.1)");
  if (!(feature_angle >= 0 && feature_angle <= std::numbers::pi))
    bad("feature-angle", to_degrees(feature_angle), "in [0, 180] degrees");
}

}  // namespace octometric::surface
