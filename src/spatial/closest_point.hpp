#pragma once
// Closest point on a triangle (Ericson, Real-Time Collision Detection, §5.1.5), with
// barycentric coordinates. Degenerate triangles are handled (falls back to edges).
#include "core/types.hpp"

namespace octometric::spatial {

struct ClosestPoint {
  Vec3 point = Vec3::Zero();
  Vec3 barycentric = Vec3::Zero();  ///< weights of a, b, c; sum to 1
  double squared_distance = 0.0;
};

ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                       const Vec3& c);

}  // namespace octometric::spatial
