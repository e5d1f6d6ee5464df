#include "core/option_error.hpp"
#include "curvature/estimate_curvatures.hpp"

namespace octometric::curvature {

void Options::validate() const {
  const OptionError bad{"curvature"};
  if (smoothing_rings < 0 || smoothing_rings > 8)
    bad("smoothing-rings", smoothing_rings, "in [0, 8]");
}

}  // namespace octometric::curvature
