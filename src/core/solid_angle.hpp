#pragma once
// Signed solid angle of a triangle (Van Oosterom & Strackee 1983), the term of the
// generalized winding number w(p) = Σ Ω / 4π (Jacobson et al. 2013).
#include "core/types.hpp"

namespace octometric {

/// Signed solid angle in [-2π, 2π] subtended at p by triangle (a, b, c): positive when p
/// sees the triangle clockwise, i.e. p is behind it (on the side opposite to its
/// counter-clockwise normal), so a closed outward surface gives 4π inside, 0 outside.
/// ~0 for degenerate triangles and for p in the triangle's plane outside it;
/// meaningless for p on the triangle itself.
double triangle_solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace octometric
