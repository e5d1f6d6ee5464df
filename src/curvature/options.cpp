#include "core/error.hpp"
#include "curvature/estimate_curvatures.hpp"

namespace octometric::curvature {

void Options::validate() const {
  if (smoothing_rings < 0 || smoothing_rings > 8)
    throw BadOption("--curvature.smoothing-rings = " + std::to_string(smoothing_rings) +
                    ": must be in [0, 8]");
}

}  // namespace octometric::curvature
