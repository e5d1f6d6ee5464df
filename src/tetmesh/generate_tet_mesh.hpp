#pragma once
// A quality tetrahedral mesh of a closed surface with TetGen 1.5 (Si, "TetGen, a
// Delaunay-based quality tetrahedral mesh generator", ACM TOMS 41(2), 2015): the triangles
// as a PLC (-p), Delaunay refinement (-q) in which a tet is split at its circumcentre while
//   R > radius_edge × l_min   or   R > size_factor × size(centroid)
// (R its circumradius, l_min its shortest edge), decided by TetGen's tetunsuitable hook
// calling `size` — the field itself, no background mesh.
//
// Why not -m with a background mesh (bgmin): TetGen 1.5 locates every new point in the
// background by a walk from a nearby tet and, when the walk fails (a non-convex
// background such as the octree's tets over the solid) or stalls (the flat tets of a
// Delaunay mesh of octree corners), by a scan of every background tet: minutes for the
// water-jacket cases. The hook queries the field in O(log #leaves) per check.
//
// The size criterion is on the circumradius (as TetGen's own -m): a regular tet of edge l
// has R = 0.61 l, and Delaunay refinement leaves tets well below the bound, so edges come
// out near size × size_factor / 0.61 × (a measured constant): options.size_factor
// calibrates it (options.hpp).
#include "surface/triangle_mesh.hpp"
#include "tetmesh/options.hpp"
#include "tetmesh/tet_mesh.hpp"

namespace octometric::tetmesh {

struct TetgenReport {
  Index input_points = 0;
  Index input_facets = 0;
  long steiner_cap = -1;  ///< TetGen's -S: the most points it may add
  long size_queries = 0;  ///< calls of `size`
  double seconds = 0;
};

/// `boundary`: closed, oriented, self-intersection free (#V by 3, #F by 3). The tets of
/// the solid it bounds, positively oriented; `size` is called from this thread only
/// (TetGen is sequential). Throws BadOption (options.validate), ResourceLimit (TetGen's
/// point cap, a quarter of options.max_elements, reached, or more tets than
/// max_elements), BadInput when TetGen rejects the surface (self-intersection, features
/// below its tolerance), NumericalFailure for its other failures. `report` (optional)
/// gets the figures.
TetMesh generate_tet_mesh(const surface::TriangleMesh& boundary, const SizeFunction& size,
                          const Options& options, TetgenReport* report = nullptr);

}  // namespace octometric::tetmesh
