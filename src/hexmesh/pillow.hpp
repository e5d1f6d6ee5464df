#pragma once
// Pillowing (Mitchell & Tautges, "Pillowing doublets: refining a mesh to ensure that
// faces share at most one edge", 4th IMR, 1995), the "shrink and connect" step of Tchon,
// Dompierre & Camarero ("Conformal refinement of all-quadrilateral and all-hexahedral
// meshes according to an anisotropic metric", 11th IMR, 2002); doc/design.md §8.
//
// The quads between the shrink set S and the rest of the mesh, and S's quads on the grid's
// box, form S's surface. Each surface vertex gets a copy moved into S, S's hexes are
// reconnected to the copies, and every surface quad gets one new hex joining its four
// vertices to their four copies: one new layer (a closed dual sheet) around each part of
// S, the mesh still conformal and all-hex.
//
// Copies, one per "fan": at a surface vertex v, the hexes of S around v fall into fans,
// the classes of "shares a face containing v". Hexes of one fan must share v's copy (their
// common faces stay inside S); hexes of different fans touch at v only along edges or at
// v itself, and each fan gets its own copy, so S's parts that touch only along an edge or
// at a vertex are pillowed apart, each one a manifold layer.
//
// Where the copy goes: `fraction` of the way from v toward the mean of the centroids of
// its fan's hexes (an isolated cube keeps a core (1 − fraction) its size; a flat part of
// the surface moves fraction × h/2 inward). On a Cartesian grid this lies on the inner
// side of every surface quad of the fan along each axis the fan's quads are normal to
// (the fan's columns through v holding both of their hexes cancel out, the others all
// point inward), so the hexes stay valid, with one exception: a fan whose quads at v
// face opposite ways along one axis (an S-shaped fan on a staircase, where no single copy
// is inside all of it). That, and on distorted meshes a layer thinner than its quad's
// warp, shows as a changed hex with a corner's scaled Jacobian ≤ 0; the vertices whose
// copies made it are then closed (every hex around them joins S) when all those hexes
// may grow S (`growable`, default all), else opened (S's hexes around them leave S for
// good), and the set is planned again. Closing only adds and opening removes for good,
// so this ends, with a conformal mesh whose changed hexes are all valid (at worst S
// empty); PillowReport counts both. On a grid closing always suffices (tested on random
// sets); a digital ball or box needs none.
//
// Sizes: mesh #V by 3, #H by 8; shrink_set #H flags. Result: rows 0..#H-1 are the same
// hexes (S's reconnected), then one layer hex per surface quad in build_faces order; the
// vertices 0..#V-1 unchanged, then the copies in order of (first S hex, corner) of their
// fan. Copies have on_box = 0 (they are moved off the box); a layer hex has the level of
// the S hex it borders. Deterministic. O(#H log #H) once, then O(#V + #H) per planning
// pass (one unless closing or opening was needed).
// Preconditions: a conformal mesh (check_conformity), positively oriented hexes.
#include <vector>

#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

struct PillowReport {
  Index given = 0;           ///< hexes flagged by the caller
  Index shrink_hexes = 0;    ///< hexes of the set pillowed (given + closed − opened)
  Index closed_hexes = 0;    ///< hexes added to the set by closing
  Index opened_hexes = 0;    ///< hexes taken out of it by opening
  Index surface_quads = 0;   ///< = new hexes
  Index new_vertices = 0;    ///< copies
  Index split_vertices = 0;  ///< surface vertices with more than one copy (several fans)
  /// Vertices whose copies leave a changed hex folded (only without repair; else 0).
  Index inverted_vertices = 0;
  std::vector<char> shrink_set;  ///< #H (before pillowing): the set pillowed
};

/// Pillows `mesh` around `shrink_set` (#H flags, nonzero = in S), copies moved by
/// `fraction` ∈ (0, 1) (see above); `growable` (#H flags, or null for all): the hexes
/// closing may add. An empty set changes nothing. Throws BadOption for a fraction out of
/// range. Without `repair` the set is pillowed as given, neither closed nor opened, and the
/// folded hexes are left to the caller (the body-fitted mesh's untangling).
PillowReport pillow(HexMesh& mesh, const std::vector<char>& shrink_set, double fraction,
                    const std::vector<char>* growable = nullptr, bool repair = true);

}  // namespace octometric::hexmesh
