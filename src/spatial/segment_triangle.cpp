#include "spatial/segment_triangle.hpp"

#include <cmath>

namespace octometric::spatial {

bool segment_crosses_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                              const Vec3& c) {
  const Vec3 d = q - p, e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (!(std::abs(det) > 1e-14 * d.norm() * e1.norm() * e2.norm())) return false;
  const Vec3 s = p - a;
  const double u = s.dot(h) / det;
  if (u < 0 || u > 1) return false;
  const Vec3 k = s.cross(e1);
  const double v = d.dot(k) / det, t = e2.dot(k) / det;
  return v >= 0 && u + v <= 1 && t >= 0 && t <= 1;
}

}  // namespace octometric::spatial
