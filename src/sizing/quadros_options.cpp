#include "sizing/quadros_options.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/option_error.hpp"

namespace octometric::sizing {
namespace {

constexpr OptionError bad{"sizing"};

bool positive(double v) {
  return std::isfinite(v) && v > 0;
}

}  // namespace

void QuadrosOptions::validate() const {
  if (!positive(skeleton_weight)) bad("skeleton-weight", skeleton_weight, "> 0");
  if (!positive(curvature_weight)) bad("curvature-weight", curvature_weight, "> 0");
  if (!positive(curve_weight)) bad("curve-weight", curve_weight, "> 0");
  if (!positive(overall_scale)) bad("overall-scale", overall_scale, "> 0");
  if (!(std::isfinite(d_min) && d_min >= 0)) bad("d-min", d_min, ">= 0 (0: the octree's h_min)");
  if (!(std::isfinite(d_max) && d_max >= 0)) bad("d-max", d_max, ">= 0 (0: the octree's h_max)");
  if (d_min > 0 && d_max > 0 && d_min > d_max)
    bad("d-min", d_min, "<= sizing.d-max = " + std::to_string(d_max));
  if (!positive(cells_across)) bad("cells-across", cells_across, "> 0");
  if (!positive(skeleton_scope)) bad("skeleton-scope", skeleton_scope, "> 0");
  if (!(curvature_angle > 0 && curvature_angle <= std::numbers::pi))
    bad("curvature-sources-angle", to_degrees(curvature_angle), "in (0, 180] degrees");
  if (!positive(curvature_scope)) bad("curvature-scope", curvature_scope, "> 0");
  if (!(std::isfinite(curve_divisions) && curve_divisions >= 1))
    bad("curve-divisions", curve_divisions, ">= 1");
  if (!positive(curve_scope)) bad("curve-scope", curve_scope, "> 0");
  if (!(end_factor >= 0 && end_factor < 1)) bad("end-factor", end_factor, "in [0, 1)");
  if (!positive(lipschitz)) bad("lipschitz", lipschitz, "> 0");
  if (median_passes < 0) bad("median-passes", median_passes, ">= 0");
  if (mean_sweeps < 1) bad("mean-sweeps", mean_sweeps, ">= 1");
  if (max_filter_rounds < 0) bad("max-filter-rounds", max_filter_rounds, ">= 0");
}

}  // namespace octometric::sizing
