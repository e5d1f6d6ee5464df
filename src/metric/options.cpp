#include "metric/options.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace octometric::metric {
namespace {

template <typename T>
[[noreturn]] void bad(const std::string& key, T value, const std::string& range) {
  std::ostringstream s;
  s << "--metric." << key << " = " << value << ": must be " << range;
  throw BadOption(s.str());
}

}  // namespace

const char* to_string(Diffusion d) {
  return d == Diffusion::euclidean ? "euclidean" : "log-euclidean";
}

Diffusion parse_diffusion(const std::string& text) {
  for (auto d : {Diffusion::euclidean, Diffusion::log_euclidean})
    if (text == to_string(d)) return d;
  throw BadOption("--metric.diffusion = " + text + ": must be euclidean or log-euclidean");
}

void Options::validate() const {
  if (!(std::isfinite(cells_across) && cells_across > 0)) bad("cells-across", cells_across, "> 0");
  if (!(curvature_angle > 0 && curvature_angle <= std::numbers::pi))
    bad("curvature-angle", curvature_angle * 180 / std::numbers::pi, "in (0, 180] degrees");
  if (!(std::isfinite(gradation) && gradation >= 0)) bad("gradation", gradation, ">= 0 (0: off)");
  if (!(std::isfinite(h_inf) && h_inf >= 0)) bad("h-inf", h_inf, ">= 0 (0: the diagonal)");
  if (!(solver_tolerance > 0 && solver_tolerance < 1))
    bad("solver-tolerance", solver_tolerance, "in (0, 1)");
}

}  // namespace octometric::metric
