#include "core/solid_angle.hpp"

#include <cmath>

namespace octometric {

// tan(Ω / 2) = a·(b × c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|), a, b, c relative
// to p. atan2 keeps the right branch when the denominator is negative (|Ω| > π).
double triangle_solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 pa = a - p, pb = b - p, pc = c - p;
  const double la = pa.norm(), lb = pb.norm(), lc = pc.norm();
  const double numerator = pa.dot(pb.cross(pc));
  const double denominator = la * lb * lc + pa.dot(pb) * lc + pb.dot(pc) * la + pc.dot(pa) * lb;
  return 2.0 * std::atan2(numerator, denominator);
}

}  // namespace octometric
