#pragma once
// Conformity and validity scan of an all-hex mesh (doc/design.md §8: check conformity
// and validity after each step): every quad shared by at most two hexes, the two seeing
// it in opposite orientations, the mesh's boundary made only of quads on the grid's box,
// no degenerate or duplicated hexes, no unused vertex; and the hexes whose smallest
// corner scaled Jacobian is ≤ 0. O(#H log #H) (build_faces plus one sort), parallel
// Jacobians.
#include <string>

#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

struct ConformityReport {
  Index vertices = 0;
  Index hexes = 0;
  Index quads = 0;           ///< unique quads
  Index boundary_quads = 0;  ///< quads with a single hex

  Index overshared_quads = 0;   ///< quads of more than two hexes
  Index misoriented_quads = 0;  ///< shared quads not seen in opposite orientations
  Index off_box_quads = 0;      ///< boundary quads whose 4 vertices share no on_box bit
  Index degenerate_hexes = 0;   ///< a vertex id repeated among the 8 corners
  Index duplicate_hexes = 0;    ///< hexes with the same 8 vertices as an earlier one
  Index unused_vertices = 0;    ///< vertices of no hex
  Index inverted_hexes = 0;     ///< min_scaled_jacobian ≤ 0
  double min_scaled_jacobian = 1;

  /// Topology only: a conformal all-hex mesh of the box.
  bool conformal() const {
    return overshared_quads == 0 && misoriented_quads == 0 && off_box_quads == 0 &&
           degenerate_hexes == 0 && duplicate_hexes == 0 && unused_vertices == 0;
  }
  /// Conformal and no hex inverted or degenerate.
  bool ok() const { return conformal() && inverted_hexes == 0; }
  /// One line naming every non-zero defect count (for messages and logs).
  std::string describe() const;
};

/// Scans `mesh` (any hex mesh; nothing is assumed valid). Vertex ids must be in
/// [0, #V) (checked: InternalError otherwise).
ConformityReport check_conformity(const HexMesh& mesh);

}  // namespace octometric::hexmesh
