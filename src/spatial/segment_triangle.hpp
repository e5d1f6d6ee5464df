#pragma once
// Segment–triangle crossing (Möller and Trumbore, "Fast, minimum storage ray–triangle
// intersection", 1997, restricted to the segment): touching an edge or a corner counts; a
// segment in the triangle's plane, or a degenerate triangle, does not cross.
#include "core/types.hpp"

namespace octometric::spatial {

bool segment_crosses_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                              const Vec3& c);

}  // namespace octometric::spatial
