#pragma once
// A conforming tetrahedral mesh of a linear octree's leaves — the background mesh the
// exports for simplex meshers (Gmsh, MMG, TetGen) carry the field on.
//
// Rule: every leaf face is cut into "face units", the faces of the smaller leaf on either
// side (a face with four finer neighbours gives four units — the tree must be
// face-balanced); each unit is a square whose edges hold every octree corner lying on
// them (hanging nodes; an edge may carry several, since only faces are balanced). Each
// unit is triangulated, and each leaf joins the triangles on its boundary to its centre. The
// triangulation of a unit depends only on the unit and the set of octree corners, so the
// two leaves on either side of it see the same triangles: the mesh is conforming, with
// no hanging nodes, and covers the kept leaves exactly.
//
// A unit with no hanging node is cut by its diagonal through its minimum corner into two
// triangles (the same cut from both sides); one with hanging nodes is fanned from its
// centre. A leaf with no finer neighbour and no hanging node so gives 12 tets.
//
// Nodes: the octree corners, then the units' centres, then the leaves' centres, each group
// in sorted order of their index-space coordinates; tets leaf by leaf, positively
// oriented. Deterministic, independent of the thread count. O(n log n) for n leaves.
#include <array>
#include <vector>

#include "core/types.hpp"
#include "octree/frame.hpp"
#include "octree/linear_octree.hpp"

namespace octometric::octree {

struct TetMesh {
  std::vector<Vec3> nodes;                 ///< world positions
  std::vector<std::array<Index, 4>> tets;  ///< node ids, positive volume
  std::vector<Index> tet_leaf;             ///< the leaf each tet lies in
  Index corner_nodes = 0;                  ///< nodes [0, corner_nodes) are octree corners
};

/// The tets of the leaves with keep[i] != 0 (all leaves when `keep` is empty). The node
/// set is built from all leaves, so the tets of a subset conform to those of the rest.
TetMesh tetrahedralise(const LinearOctree& tree, const Frame& frame,
                       const std::vector<char>& keep = {});

/// Six tets per kept leaf (the Kuhn split along the diagonal from its minimum to its maximum
/// corner), nodes the kept leaves' corners. Covers the kept leaves exactly but does not
/// conform across faces to finer leaves: for piecewise-constant views (a tensor per leaf),
/// where conformity does not matter, at a quarter of the tets.
TetMesh kuhn_tetrahedralise(const LinearOctree& tree, const Frame& frame,
                            const std::vector<char>& keep = {});

}  // namespace octometric::octree
