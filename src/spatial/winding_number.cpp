#include "spatial/winding_number.hpp"

#include <cmath>
#include <numbers>

namespace octometric::spatial {

double winding_number_exact(const surface::TriangleMesh& mesh, const Vec3& p) {
  double sum = 0.0;
  for (Index f = 0; f < mesh.num_triangles(); ++f)
    sum += triangle_solid_angle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
  return sum / (4.0 * std::numbers::pi);
}

}  // namespace octometric::spatial
