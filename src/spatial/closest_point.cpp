#include "spatial/closest_point.hpp"

#include <algorithm>

namespace octometric::spatial {

// Voronoi-region walk of Ericson §5.1.5; every branch returns exact barycentrics.
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                       const Vec3& c) {
  ClosestPoint r;
  auto finish = [&](double u, double v, double w) {
    r.barycentric = Vec3(u, v, w);
    r.point = u * a + v * b + w * c;
    r.squared_distance = (p - r.point).squaredNorm();
    return r;
  };
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return finish(1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return finish(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {
    const double v = d1 / (d1 - d3);
    return finish(1 - v, v, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return finish(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {
    const double w = d2 / (d2 - d6);
    return finish(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return finish(0, 1 - w, w);
  }
  const double sum = va + vb + vc;
  if (sum > 0) {
    const double v = vb / sum, w = vc / sum;
    return finish(1 - v - w, v, w);
  }
  // Degenerate (collinear) triangle that fell through: best of its three edges.
  auto on_segment = [&](const Vec3& s0, const Vec3& s1, double& t) {
    const Vec3 d = s1 - s0;
    const double len2 = d.squaredNorm();
    t = len2 > 0 ? std::clamp((p - s0).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (s0 + t * d)).squaredNorm();
  };
  double tab, tbc, tca;
  const double dab = on_segment(a, b, tab), dbc = on_segment(b, c, tbc), dca = on_segment(c, a, tca);
  if (dab <= dbc && dab <= dca) return finish(1 - tab, tab, 0);
  if (dbc <= dca) return finish(0, 1 - tbc, tbc);
  return finish(tca, 0, 1 - tca);
}

}  // namespace octometric::spatial
