#include "metric/options.hpp"

#include <cmath>

#include "core/option_error.hpp"

namespace octometric::metric {
namespace {

constexpr OptionError bad{"metric"};

constexpr EnumName<Diffusion> kDiffusions[] = {{Diffusion::euclidean, "euclidean"},
                                               {Diffusion::log_euclidean, "log-euclidean"}};

}  // namespace

const char* to_string(Diffusion d) {
  return enum_name(kDiffusions, d);
}

Diffusion parse_diffusion(const std::string& text) {
  return parse_enum(kDiffusions, bad, "diffusion", text);
}

void Options::validate() const {
  if (!(std::isfinite(cells_across) && cells_across > 0)) bad("cells-across", cells_across, "> 0");
  if (!(curvature_angle > 0 && curvature_angle <= std::numbers::pi))
    bad("curvature-angle", to_degrees(curvature_angle), "in (0, 180] degrees");
  if (!(std::isfinite(gradation) && gradation >= 0)) bad("gradation", gradation, ">= 0 (0: off)");
  if (!(std::isfinite(h_inf) && h_inf >= 0)) bad("h-inf", h_inf, ">= 0 (0: the diagonal)");
  if (!(solver_tolerance > 0 && solver_tolerance < 1))
    bad("solver-tolerance", solver_tolerance, "in (0, 1)");
}

}  // namespace octometric::metric
