#pragma once
// Dicing: every hex split into 8 at its edge midpoints, face centres and centre — the
// trilinear split of each hex, conformal by construction since neighbours share their
// edge midpoints and face centres (Tchon §5: the shrink-and-connect mesh "diced in 8";
// doc/design.md §8).
//
// Sizes: #V' = #V + #E + #Q + #H, #H' = 8 #H (for an N³ grid: (2N + 1)³ vertices, 8N³
// hexes). Numbering, deterministic: the old vertices keep their ids, then one midpoint
// per edge in build_edges order (sorted (a < b) pairs), one centre per quad in
// build_faces order, one centre per hex in hex order; hex h becomes hexes 8h + c, child c
// holding old corner c, each positively oriented if h was. A new vertex's on_box bits are
// the AND of its parents' (the box's faces are planes), a child's level is its parent's
// + 1. O(#H log #H).
#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

/// Replaces `mesh` by its 8-fold split (see above).
void dice(HexMesh& mesh);

}  // namespace octometric::hexmesh
