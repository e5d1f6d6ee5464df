#include "spatial/triangle_box_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace octometric::spatial {

// The three box axes are decided exactly by comparing coordinates with the box's own
// min/max (no centring, so a triangle in a face plane touches bit for bit). The other ten
// axes (triangle normal, nine edge × box-axis crosses) are evaluated in box-centred
// coordinates with all three vertices projected: any axis, even a badly rounded one,
// is a valid separating-axis candidate that way, and zero axes (degenerate triangles:
// zero normal, zero-length edges) separate nothing and are skipped. Their projections
// carry a rounding error of a few ulps of the coordinates' magnitude; a gap below
// kTouchTolerance times that magnitude counts as touching, so the test errs towards
// "overlap" (a boundary cell) and never misses a touching contact. Gaps of 1e-12 of the
// magnitude and more are resolved.
//
// Completeness for degenerate triangles: a segment (collinear vertices) against a box
// is decided by the box axes and the crosses of its direction with the box axes (the
// six axes of the segment–AABB test, Ericson §5.3.3), all of which are among the nine
// edge crosses here; a point by the box axes alone.
namespace {

constexpr double kTouchTolerance = 16.0 * std::numeric_limits<double>::epsilon();

}  // namespace

bool triangle_box_overlap(const Vec3& a, const Vec3& b, const Vec3& c, const Box3& box) {
  if (box.empty()) return false;
  for (int k = 0; k < 3; ++k) {
    if (std::max({a[k], b[k], c[k]}) < box.min[k]) return false;
    if (std::min({a[k], b[k], c[k]}) > box.max[k]) return false;
  }

  const Vec3 centre = box.center();
  const Vec3 half = 0.5 * (box.max - box.min);
  const Vec3 v[3] = {a - centre, b - centre, c - centre};
  const double magnitude = (centre.cwiseAbs() + half).maxCoeff() +
                           std::max({v[0].cwiseAbs().maxCoeff(), v[1].cwiseAbs().maxCoeff(),
                                     v[2].cwiseAbs().maxCoeff()});

  auto separates = [&](const Vec3& axis) {
    const double axis_l1 = axis.cwiseAbs().sum();
    if (!(axis_l1 > 0)) return false;  // zero axis (degenerate): no information
    const double p0 = v[0].dot(axis), p1 = v[1].dot(axis), p2 = v[2].dot(axis);
    const double r = half.dot(axis.cwiseAbs()) + kTouchTolerance * magnitude * axis_l1;
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };

  const Vec3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  // Edge × unit axis k, written out: (e × x) = (0, e_z, -e_y), etc.
  for (const Vec3& ei : e) {
    if (separates(Vec3(0.0, ei.z(), -ei.y()))) return false;
    if (separates(Vec3(-ei.z(), 0.0, ei.x()))) return false;
    if (separates(Vec3(ei.y(), -ei.x(), 0.0))) return false;
  }
  // Plane normal from the two shorter edges: the cross product with the smallest
  // rounding error (same plane, sign irrelevant).
  int longest = 0;
  for (int k = 1; k < 3; ++k)
    if (e[k].squaredNorm() > e[longest].squaredNorm()) longest = k;
  return !separates(e[(longest + 1) % 3].cross(e[(longest + 2) % 3]));
}

}  // namespace octometric::spatial
