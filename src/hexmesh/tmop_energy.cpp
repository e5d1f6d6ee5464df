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

CornerEnergy tmop_corner_energy(const Mat3& t, const Mat3& w_inv, const Vec3& b, double delta,
                                double size_weight) {
  const double sigma = t.determinant();
  const RegularisedDet h = regularised_det(sigma, delta);
  CornerEnergy out;
  if (!(h.value > 0 && std::isfinite(h.value))) {
    out.value = std::numeric_limits<double>::infinity();
    return out;
  }
  Mat3 cof;  // ∂ det T / ∂T
  cof.col(0) = t.col(1).cross(t.col(2));
  cof.col(1) = t.col(2).cross(t.col(0));
  cof.col(2) = t.col(0).cross(t.col(1));
  const double f = t.squaredNorm(), hv = h.value, h23 = std::cbrt(hv * hv);
  const Vec3 grad_f = 2 * (w_inv.transpose() * (t * b));
  const Vec3 grad_sigma = w_inv.transpose() * (cof * b);
  const double phi_f = 1 / (3 * h23);
  const double phi_h = -2 * f / (9 * h23 * hv) + 0.5 * size_weight * (1 - 1 / (hv * hv));
  const double phi_fh = -2 / (9 * h23 * hv);
  const double phi_hh = 10 * f / (27 * h23 * hv * hv) + size_weight / (hv * hv * hv);
  const double r = std::sqrt(sigma * sigma + 4 * delta * delta);
  const double h1 = h.slope, h2 = r > 0 ? hv * (r - sigma) / (r * r * r) : 0.0;
  out.value = f * phi_f - 1 + size_weight * (0.5 * (hv + 1 / hv) - 1);
  out.gradient = phi_f * grad_f + (phi_h * h1) * grad_sigma;
  const Mat3 cross = grad_f * grad_sigma.transpose();
  out.hessian = (2 * phi_f * b.squaredNorm()) * (w_inv.transpose() * w_inv) +
                (phi_h * h2 + phi_hh * h1 * h1) * (grad_sigma * grad_sigma.transpose()) +
                (phi_fh * h1) * (cross + cross.transpose());
  return out;
}

}  // namespace octometric::hexmesh
