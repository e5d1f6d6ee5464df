#pragma once
// Spring relocation of a hex mesh in a metric field (Tchon §5, Eq. 5–6):
//   x_i ← x_i + ω Σ_j k_ij (x_j − x_i) / Σ_j k_ij,   k_ij = l^M_ij / |x_j − x_i|,
// j over the vertices sharing an edge with i, l^M_ij the metric length of Eq. 6 by the
// trapezoidal rule (metric/tensor.hpp) with M from the field. At equilibrium the metric
// lengths of each vertex's edges are equidistributed, so vertices gather where M asks
// for small sizes. Two solvers of that fixed point (options.solver), both in parallel and
// bit-identical for any thread count (each vertex sums its neighbours in ascending id
// order over a CSR adjacency built once; dot products over fixed chunks):
//  - picard (default): freeze the k_ij at the current positions, solve the resulting
//    weighted-Laplacian systems exactly (hexmesh/frozen_springs.hpp: one per axis, by
//    conjugate gradients), step each vertex towards that solution by its own factor
//    (halved when its displacement turns back: a vertex on a kink of the metric is
//    bisected onto it) and only as far as no hex that was valid folds (options.fold_guard;
//    off, every step is taken whole: Eq. 5's own iteration); repeat until no
//    vertex's step exceeds the tolerance. Tens to a hundred solves where Jacobi needs
//    thousands of sweeps (doc/hexmesh.md, "Solving Eq. 5").
//    On the overlay grid (a lattice) it starts from the equilibrium of the lattice with
//    half the cells per axis, itself started from the next coarser (options.levels,
//    hexmesh/lattice.hpp): the stiffness is the metric's density along an edge, so the
//    coarse equilibrium samples the fine one's map where the coarse lattice resolves the
//    metric, and the fine iteration starts near it instead of at the uniform grid.
//    There the conjugate gradients
//    are also preconditioned by a multigrid cycle on the lattice (options.multigrid,
//    hexmesh/lattice_multigrid.hpp) instead of the diagonal.
//  - jacobi: Tchon's sweep, every new position from the previous iteration's positions.
//    Where k_ij changes with x_i faster than Eq. 5 at ω can follow, the vertex rocks back
//    and forth: each vertex has its own ω, halved (down to ω/64) whenever its move turns
//    back against its previous one and regrown by 1/4 per iteration (up to ω) while it
//    does not.
// Vertices on the grid's box faces slide on them (the displacement along a face's axis
// is zeroed), box-edge vertices slide on their lines, corners stay.
// Convergence needs a graded metric: the ungraded one jumps from h_inf outside to the
// boundary sizes within one leaf (metric.gradation, doc/metric.md).
// Per iteration: #V metric queries (+ #E·(length_intervals − 1)), O(#E) arithmetic
// (Picard: times the CG iterations of the solve).
// Memory: about 200 bytes per vertex (positions twice, metrics, adjacency, edge
// stiffness) for a grid; Picard adds the CG vectors and step state, about 250 more.
#include <array>
#include <cstdint>
#include <vector>

#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/options.hpp"
#include "metric/field.hpp"

namespace octometric::hexmesh {

/// One lattice of the Picard solver's nested start (the last: the mesh itself).
struct LevelReport {
  std::array<Index, 3> cells{};        ///< cells per axis
  int solves = 0;                      ///< frozen solves on it
  std::int64_t linear_iterations = 0;  ///< their CG iterations
  bool converged = false;              ///< to its tolerance (coarse: 10 × hex.tolerance)
  double max_relative_move = 0;        ///< of its last solve
  double seconds = 0;
};

struct RelocationReport {
  Solver solver = Solver::picard;  ///< options.solver
  int iterations = 0;              ///< updates of all the vertices done (Picard: frozen solves)
  bool converged = false;          ///< the stopping test below was met
  /// The largest move / (mean |x_j − x_i|) of the last iteration.
  double max_relative_move = 0;
  std::vector<double> history;  ///< max_relative_move of each iteration
  /// Picard: equilibrium_residual before the last solve (spring_system.hpp).
  double equilibrium_residual = 0;
  std::int64_t linear_iterations = 0;  ///< Picard: CG iterations over all solves
  std::int64_t step_halvings = 0;      ///< Picard: rounds of halving steps that would fold a hex
  std::int64_t held_vertices = 0;      ///< Picard: vertex steps given up (held) to keep hexes valid
  /// Picard: vertices whose springs were evened out at the end (α > 0, spring_blend.hpp).
  Index blended_vertices = 0;
  /// Picard on a lattice with options.levels ≠ 1: the coarser lattices solved first,
  /// coarsest first, then the mesh's own (iterations, history and the counts above are the
  /// mesh's; linear_iterations, metric_queries and the times include the coarse levels).
  std::vector<LevelReport> levels;
  double seconds = 0;        ///< total, adjacency build included
  double setup_seconds = 0;  ///< edges and adjacency
  double query_seconds = 0;  ///< in MetricField queries (the whole edge pass with
                             ///< length_intervals > 1, which queries there)
  std::int64_t metric_queries = 0;
  std::int64_t vertex_updates = 0;    ///< #V × iterations
  std::int64_t degenerate_edges = 0;  ///< edge evaluations with zero or non-finite length
                                      ///< or metric length: k = 0 (no pull)
  std::int64_t frozen_updates = 0;    ///< vertex updates skipped: Σ k = 0 or non-finite
};

/// Moves mesh.V in place by Eq. 5 with options.relax (ω), until the largest move of an
/// iteration relative to the vertex's mean incident edge length is ≤ options.tolerance,
/// or options.max_iterations iterations. Metric at each vertex looked up once per
/// iteration (options.interpolation); options.length_intervals trapezoid intervals.
/// Preconditions: mesh.on_box has #V entries, box vertices lie on their faces (they stay
/// exactly there). Throws BadOption for invalid options, InternalError for a mesh that
/// breaks them, ResourceLimit beyond 2^31 − 1 edges.
RelocationReport relocate(HexMesh& mesh, const metric::MetricField& field, const Options& options);

}  // namespace octometric::hexmesh
