#include "metric/provenance.hpp"

namespace octometric::metric {

std::string_view to_string(Provenance p) {
  switch (p) {
    case Provenance::curvature:
      return "curvature";
    case Provenance::thickness:
      return "thickness";
    case Provenance::fixed:
      return "fixed";
    case Provenance::proximity:
      return "proximity";
    case Provenance::skeleton_source:
      return "skeleton-source";
    case Provenance::clamp:
      return "clamp";
    case Provenance::gradation:
      return "gradation";
    case Provenance::exterior:
      return "exterior";
    case Provenance::unknown:
      break;
  }
  return "unknown";
}

}  // namespace octometric::metric
