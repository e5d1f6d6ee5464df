#include "spatial/closest_point.hpp"

#include <algorithm>

namespace octometric::spatial {
namespace {

// |ab × ac|^2 below this fraction of (longest edge)^4 (sine of the largest angle below
// ~1e-4) marks a sliver whose face-region barycentrics are not trusted.
constexpr double kSliverRatio = 1e-8;

}  // namespace

// Voronoi-region walk of Ericson §5.1.5; every branch returns exact barycentrics.
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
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
  // va + vb + vc = |ab × ac|^2. For a well-shaped triangle the face region is exact. For
  // a sliver (near-collinear vertices) va, vb, vc are dominated by rounding: the region
  // tests may fall through to here and vb / sum, vc / sum then name an arbitrary point of
  // the triangle (seen: 0.39 away where the nearest edge is 5.5e-4). So slivers compare
  // the face candidate, if it is a convex combination at all, with their three edges.
  const double sum = va + vb + vc;
  const double longest2 = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (sum > kSliverRatio * longest2 * longest2) {
    const double v = vb / sum, w = vc / sum;
    return finish(1 - v - w, v, w);
  }
  auto on_segment = [&](const Vec3& s0, const Vec3& s1, double& t) {
    const Vec3 d = s1 - s0;
    const double len2 = d.squaredNorm();
    t = len2 > 0 ? std::clamp((p - s0).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (s0 + t * d)).squaredNorm();
  };
  double tab, tbc, tca;
  const double dab = on_segment(a, b, tab), dbc = on_segment(b, c, tbc),
               dca = on_segment(c, a, tca);
  ClosestPoint best;
  if (dab <= dbc && dab <= dca) {
    best = finish(1 - tab, tab, 0);
  } else if (dbc <= dca) {
    best = finish(0, 1 - tbc, tbc);
  } else {
    best = finish(tca, 0, 1 - tca);
  }
  if (sum > 0 && va >= 0 && vb >= 0 && vc >= 0) {
    const double v = vb / sum, w = vc / sum;
    const ClosestPoint face = finish(std::max(0.0, 1 - v - w), v, w);
    if (face.squared_distance < best.squared_distance) return face;
  }
  return best;
}

}  // namespace octometric::spatial
