#include "hexmesh/tmop_energy.hpp"

#include <cmath>
#include <limits>

namespace octometric::hexmesh {

RegularisedDet regularised_det(double sigma, double delta) {
  const double r = std::sqrt(sigma * sigma + 4 * delta * delta);
  const double h = sigma >= 0 ? 0.5 * (sigma + r) : 2 * delta * delta / (r - sigma);
  return {h, r > 0 ? h / r : 0.0};
}

double tmop_energy(const Mat3& t, double delta, double size_weight, Mat3* gradient) {
  const RegularisedDet h = regularised_det(t.determinant(), delta);
  if (!(h.value > 0 && std::isfinite(h.value))) return std::numeric_limits<double>::infinity();
  const double f = t.squaredNorm(), h23 = std::cbrt(h.value * h.value);
  if (gradient) {
    Mat3 cof;  // ∂ det T / ∂T
    cof.col(0) = t.col(1).cross(t.col(2));
    cof.col(1) = t.col(2).cross(t.col(0));
    cof.col(2) = t.col(0).cross(t.col(1));
    const double dmu_dh =
        -2 * f / (9 * h23 * h.value) + 0.5 * size_weight * (1 - 1 / (h.value * h.value));
    *gradient = (2 / (3 * h23)) * t + (dmu_dh * h.slope) * cof;
  }
  return f / (3 * h23) - 1 + size_weight * (0.5 * (h.value + 1 / h.value) - 1);
}

}  // namespace octometric::hexmesh
