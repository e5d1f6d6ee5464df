#pragma once
// Options of the metric stage; keys `metric.<name>` (dashes for underscores).
#include <string>

#include "core/angles.hpp"

namespace octometric::metric {

/// How the boundary metrics are diffused into the interior (Tchon Eq. 4).
enum class Diffusion {
  euclidean,      ///< the paper: each of the six components diffused on its own
  log_euclidean,  ///< log M diffused, mapped back by exp: SPD by construction, no swelling
};
const char* to_string(Diffusion d);  ///< "euclidean", "log-euclidean"
/// Inverse of to_string; throws BadOption naming the key for anything else.
Diffusion parse_diffusion(const std::string& text);

struct Options {
  /// c_τ of h_τ = τ / c_τ: cells across the thickness.
  double cells_across = 3;
  /// θ of h_κ = θ / |κ| (radians; 22.5°).
  double curvature_angle = to_radians(22.5);
  Diffusion diffusion = Diffusion::log_euclidean;
  /// Largest growth of sizes per unit of length between neighbouring cells (0: off).
  double gradation = 0;
  /// Size at infinity, given to exterior cells (I / h_inf²); 0: the bounding-box diagonal.
  double h_inf = 0;
  /// Diffusion solved until one more sweep of Eq. 4 would change no component by more
  /// than this fraction of its row's scale (skeleton/laplacian.hpp).
  double solver_tolerance = 1e-8;

  /// Throws BadOption naming the key of an out-of-range value.
  void validate() const;
};

}  // namespace octometric::metric
