#pragma once
// Skeleton cells (Tchon §2.3, §3.3): the maximal interior cells of the chessboard
// distance transform, and their separation angles for pruning.
//
// Maximal: δ_i > max_{j ∈ N_v(i)} (δ_j − δ⁰_j − δ⁰_i) — the cube of half-size δ_i centred
// on i is not inside the cube of any neighbour (exterior neighbours never contain it).
//
// Separation angle (doc/skeleton.md): at each of the cell's 8 corners, the vector to the
// closest surface point; on each of its 12 edges, the angle between its two corners'
// vectors; the cell's angle is the *largest* of its edge angles. The paper says the
// smallest; on a slab that prunes the mid-surface itself (an edge lying on one side of
// the mid-plane sees 0°). With the largest, a cell whose edges cross the medial surface
// sees the full angle between the two walls: 180° in a slab, 180° − α at the bisector of
// an α wedge (kept below 60°), 90° on the sheets running into the 90° edges of a box
// (pruned at the default 120°), and small angles on noise branches at stair steps.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "octree/build_octree.hpp"
#include "skeleton/cell_graph.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::skeleton {

/// Nodes of `graph` that are maximal interior cells, ascending.
std::vector<Index> maximal_cells(const octree::Octree& octree, const CellGraph& graph,
                                 const std::vector<std::int64_t>& delta);

/// What the corners of one skeleton cell see.
struct CellWitness {
  double angle = 0;                ///< separation angle (radians), the largest edge angle
  double chord = 0;                ///< foot-point chord across the widest edge (see below)
  double max_corner_distance = 0;  ///< largest corner-to-surface distance
  double centre_distance = 0;      ///< centre-to-surface distance
};

/// Witnesses of the leaves `cells` (leaf ids): closest points at the cells' corners (each
/// distinct corner queried once, in parallel) and centres.
/// chord: on the edge (a, b) of the largest angle, with foot points p_a, p_b and unit
/// vectors u_a, u_b from the corners to them, (p_a − p_b) · (u_a − u_b) / |u_a − u_b| —
/// the wall-to-wall distance measured across the medial surface (exactly t in a slab of
/// thickness t, wherever the edge sits); 0 when the angle is 0.
std::vector<CellWitness> witness_cells(const octree::Octree& octree,
                                       const spatial::TriangleBVH& bvh,
                                       const std::vector<Index>& cells);

/// The medial-ball estimate of the thickness at a kept cell (ThicknessFrom::euclidean):
/// max(2 · max(corner distances, centre distance), chord). Both terms are lower bounds of
/// the diameter of a maximal ball within the cell's reach: twice a distance is the
/// diameter of an inscribed ball, and the chord is exact across flat walls; the larger wins.
inline double euclidean_thickness(const CellWitness& w) {
  const double ball =
      2 * (w.max_corner_distance > w.centre_distance ? w.max_corner_distance : w.centre_distance);
  return ball > w.chord ? ball : w.chord;
}

}  // namespace octometric::skeleton
