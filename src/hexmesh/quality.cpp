#include "hexmesh/quality.hpp"

#include <algorithm>

namespace octometric::hexmesh {
namespace {

// The three neighbours of each corner along the hex's edges, ordered so that
// (e1, e2, e3) is right-handed for a positively oriented hex.
constexpr int kCornerNeighbours[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                         {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

}  // namespace

double min_scaled_jacobian(const HexMesh& mesh, Index h) {
  double worst = 1;
  for (int c = 0; c < 8; ++c) {
    const Vec3 x = mesh.V.row(mesh.H(h, c)).transpose();
    Vec3 e[3];
    bool degenerate = false;
    for (int k = 0; k < 3; ++k) {
      e[k] = mesh.V.row(mesh.H(h, kCornerNeighbours[c][k])).transpose() - x;
      const double n = e[k].norm();
      if (!(n > 0))
        degenerate = true;
      else
        e[k] /= n;
    }
    worst = std::min(worst, degenerate ? 0.0 : e[0].dot(e[1].cross(e[2])));
  }
  return worst;
}

Mat3 centre_jacobian(const HexMesh& mesh, Index h) {
  auto x = [&](int c) -> Vec3 { return mesh.V.row(mesh.H(h, c)).transpose(); };
  Mat3 J;
  J.col(0) = (x(1) + x(2) + x(5) + x(6) - x(0) - x(3) - x(4) - x(7)) / 4;
  J.col(1) = (x(2) + x(3) + x(6) + x(7) - x(0) - x(1) - x(4) - x(5)) / 4;
  J.col(2) = (x(4) + x(5) + x(6) + x(7) - x(0) - x(1) - x(2) - x(3)) / 4;
  return J;
}

std::vector<double> min_scaled_jacobians(const HexMesh& mesh) {
  std::vector<double> out(size_t(mesh.hexes()));
#pragma omp parallel for schedule(static) if (mesh.hexes() >= 4096)
  for (std::ptrdiff_t h = 0; h < std::ptrdiff_t(mesh.hexes()); ++h)
    out[size_t(h)] = min_scaled_jacobian(mesh, Index(h));
  return out;
}

}  // namespace octometric::hexmesh
