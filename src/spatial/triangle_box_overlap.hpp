#pragma once
// Triangle–axis-aligned-box overlap by the separating axis theorem (Akenine-Möller,
// "Fast 3D Triangle-Box Overlap Testing", 2001): 13 axes. Touching counts as overlap.
#include "core/types.hpp"

namespace octometric::spatial {

bool triangle_box_overlap(const Vec3& a, const Vec3& b, const Vec3& c, const Box3& box);

}  // namespace octometric::spatial
