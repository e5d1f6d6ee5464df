#pragma once
// Element quality of a hex mesh: the scaled Jacobian at the 8 corners (the determinant of
// the three unit edge vectors leaving the corner, in the right-handed order of VTK's
// hexahedron, so 1 for a cube, ≤ 0 for a corner folded over or degenerate).
#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

/// The smallest of hex h's eight corner scaled Jacobians, in [-1, 1]; 0 when an edge at a
/// corner has zero length.
double min_scaled_jacobian(const HexMesh& mesh, Index h);

/// The Jacobian of hex h's trilinear map at its centre, J = [x_ξ, x_η, x_ζ] with
/// x_ξ = (x1 + x2 + x5 + x6 − x0 − x3 − x4 − x7) / 4 and so on (det J: the volume of a
/// parallelepiped, the hex's own axes as columns).
Mat3 centre_jacobian(const HexMesh& mesh, Index h);

/// min_scaled_jacobian of every hex (#H), in parallel.
std::vector<double> min_scaled_jacobians(const HexMesh& mesh);

}  // namespace octometric::hexmesh
