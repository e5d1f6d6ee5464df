#pragma once
// The body-fitted all-hex mesh from the relocated overlay mesh (doc/hexmesh.md,
// "Body-fitted mesh"), one step per file:
//  1. the core (core.hpp): the hexes inside, repaired to a 2-manifold boundary;
//  2. the buffer layer: the core as a mesh of its own, pillowed (pillow.hpp) with every
//     hex in the shrink set, so one layer of hexes lies under its whole boundary;
//  3. projection (boundary_fit.hpp): the boundary onto the surface, sharp corners and
//     curves captured; each copy of the buffer layer moves with its original, so the
//     layer keeps its thickness (a core boundary vertex outside the solid takes the
//     layer inward with it);
//  4. untangling and optimisation (hex_optimize.hpp) with the metric as the target: each
//     hex's ideal is the box along its own axes (before the projection) whose sides have
//     metric length 1 in M at its centroid, W = Q diag(1 / sqrt(q_kᵀ M q_k)). Not
//     M^(−1/2): a unit cube of the metric in another orientation than M's axes is a
//     sheared hex, and asking for it lowers the scaled Jacobian where the grid's
//     axes and the metric's differ. Validity before features: when hexes stay inverted
//     or nearly flat (min scaled Jacobian < 0.05), the curve and corner vertices of
//     those hexes and of the hexes sharing a vertex with them become plain surface
//     vertices (their curves no longer count as captured) and the optimisation runs
//     again around them (3 rings of hexes; the rest held), 6 times at most; hexes still inverted
//     after that (when none is, those below 0.05), when they are few (at most 8 or 0.1 % of
//     the hexes), have their boundary vertices set free (off the surface, the last resort;
//     when all of them are free already, those of the hexes sharing a vertex with them),
//     three times at most, a round kept only if it leaves fewer inverted, or as few and
//     fewer below 0.05. Then polish_worst_hexes: joint max–min steps of the corners of
//     the hexes still below 0.3, then below goals stepped up to quality_goal. Last,
//     quality before features, guarded: around the hexes still below 0.3, features are
//     released (or, with none left there, the boundary vertices of a few freed), the
//     vertices near them optimised again and the mesh polished; a round is kept only when
//     the worst hex rose, quality_rounds at most.
#include <cstdint>
#include <vector>

#include "hexmesh/boundary_fit.hpp"
#include "hexmesh/core.hpp"
#include "hexmesh/hex_optimize.hpp"
#include "hexmesh/pillow.hpp"
#include "metric/field.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::hexmesh {

struct FitOptions {
  /// pillow()'s fraction for the buffer layer, in (0, 1).
  double buffer_fraction = 0.5;
  OptimizeOptions optimize;
  /// After the polish at optimize.quality_goal, more polishes raise the hexes below goals
  /// stepped up to this one (when higher). A polish never lowers the mesh's worst hex, so
  /// the optimisation's own goal stays low and the path to a valid mesh does not change.
  double quality_goal = 0.65;
  /// Guarded rounds on the hexes still below 0.3 after the polishes, at most (0: none).
  int quality_rounds = 3;
  /// Metric lookups of the targets.
  metric::Interpolation interpolation = metric::Interpolation::log_euclidean;
};

struct BodyFit {
  HexMesh mesh;                         ///< the body-fitted mesh (on_box all 0)
  std::vector<int> layer;               ///< #H: 0 core, 1 buffer
  std::vector<double> scaled_jacobian;  ///< #H: each hex's smallest corner value
  CoreReport core;
  PillowReport buffer;
  BoundaryFit boundary;
  OptimizeReport optimize;
  OptimizeReport polish;   ///< the polishes after the validity rounds, as one
  int quality_rounds = 0;  ///< guarded rounds on the hexes still poor after them, kept
  double core_s = 0, buffer_s = 0, projection_s = 0, optimize_s = 0;
};

/// Steps 1–4 on the relocated overlay `mesh` whose inside hexes are `inside` (#H);
/// `patches` (may be null) keep surface vertices to their patches (boundary_fit.hpp).
/// Throws BadInput when no hex is inside.
BodyFit fit_body(const HexMesh& mesh, const std::vector<std::uint8_t>& inside,
                 const metric::MetricField& field, const spatial::TriangleBVH& bvh,
                 const FeatureSet& features, const PatchSurfaces* patches,
                 const FitOptions& options);

/// Each hex's ideal corner (columns: its three edges): the box along its axes (the polar
/// rotation of its centre Jacobian) with sides of metric length 1 at its centroid.
std::vector<Mat3> metric_targets(const HexMesh& mesh, const metric::MetricField& field,
                                 metric::Interpolation how);

}  // namespace octometric::hexmesh
