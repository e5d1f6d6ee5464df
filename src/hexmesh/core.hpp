#pragma once
// The core of a body-fitted hex mesh (doc/hexmesh.md, "Body-fitted mesh"): the overlay
// mesh's hexes inside the solid, repaired so that their boundary is a closed 2-manifold
// quad surface, the hex set the buffer layer is then pillowed around.
//
// Manifold means, for every vertex v and edge e of the core's boundary:
//  - the core hexes around v are one class of "shares a face containing v", and so are
//    the other hexes around v (two core parts meeting only at v, or a pinch of the
//    outside, are not manifold);
//  - the core hexes around an edge e are one class of "shares a face containing e" (two
//    core hexes diagonally across e, the others not, is not manifold).
// A vertex on the mesh's box is not checked on the outside (the outside continues beyond
// the box). Each defect is repaired by adding the hexes around it that are not in the
// core, or by removing those that are, whichever changes the volume less (Sculpt's
// choice); after `add_only_after` rounds only by adding, which can only grow the core, so
// the repair ends (at worst with the whole mesh, whose boundary is the box).
// Deterministic: defects are visited in ascending vertex order, each one re-checked
// before it is repaired. O(#V + #H) per round.
#include <cstdint>
#include <vector>

#include "hexmesh/hex_mesh.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::hexmesh {

struct CoreReport {
  Index given = 0;           ///< hexes flagged on entry
  Index notches = 0;         ///< hexes fill_notches added before (set by its caller)
  Index hexes = 0;           ///< in the repaired core
  Index added = 0;           ///< hexes added by the repair
  Index removed = 0;         ///< hexes removed by it
  Index vertex_defects = 0;  ///< non-manifold vertices repaired
  Index edge_defects = 0;    ///< non-manifold edges repaired
  int rounds = 0;            ///< passes over the boundary, the last one finding nothing
  bool add_only = false;     ///< the repair had to switch to adding only
};

/// The non-manifold vertices of the core `in_core` (#H flags) of `mesh`, ascending: a
/// vertex counts when a defect of the vertex itself or of one of its edges (see above)
/// is there. For tests and reports.
std::vector<Index> nonmanifold_core_vertices(const HexMesh& mesh,
                                             const std::vector<std::uint8_t>& in_core);

/// Fills the core's notches one hex deep in place and returns how many hexes it added: a
/// hex outside the core whose neighbours across two opposite faces are both in it joins
/// when the segment between those two neighbours' centroids crosses no triangle of
/// `surface` (a staircase's one-cell step on a bent grid; a gap or slot of the solid
/// between the two stays open). In rounds on the state at each round's start, ascending,
/// until none is found: deterministic. Without it the buffer layer is pinched into the
/// notch and its hexes fold when projected (two plates' side faces).
Index fill_notches(const HexMesh& mesh, const spatial::TriangleBVH& surface,
                   std::vector<std::uint8_t>& in_core);

/// Repairs `in_core` (#H flags) in place as described above.
CoreReport repair_core(const HexMesh& mesh, std::vector<std::uint8_t>& in_core,
                       int add_only_after = 8);

}  // namespace octometric::hexmesh
