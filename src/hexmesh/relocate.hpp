#pragma once
// Spring relocation of a hex mesh in a metric field (Tchon §5, Eq. 5–6):
//   x_i ← x_i + ω Σ_j k_ij (x_j − x_i) / Σ_j k_ij,   k_ij = l^M_ij / |x_j − x_i|,
// j over the vertices sharing an edge with i, l^M_ij the metric length of Eq. 6 by the
// trapezoidal rule (metric/tensor.hpp) with M from the field. At equilibrium the metric
// lengths of each vertex's edges are equidistributed, so vertices gather where M asks
// for small sizes. Jacobi iteration: every new position is computed from the previous
// iteration's positions; in parallel and bit-identical for any thread count (each
// vertex sums its neighbours in ascending id order over a CSR adjacency built once).
// Vertices on the grid's box faces slide on them (the displacement along a face's axis
// is zeroed), box-edge vertices slide on their lines, corners stay.
// Where k_ij changes with x_i faster than Eq. 5 at ω can follow (a vertex between two
// leaves of very different metrics), the vertex rocks back and forth and the largest
// move never falls: so each vertex has its own ω, halved (down to ω/64) whenever its move
// turns back against its previous one and regrown by 1/4 per iteration (up to ω) while
// it does not — per vertex, so still deterministic and thread-count independent. With
// it the water-jacket cases converge, where without it they rocked (the iteration counts
// are in doc/benchmarks.md, "Figures moved from headers").
// Convergence still needs a graded metric: the ungraded one jumps from h_inf outside to
// the boundary sizes within one leaf (metric.gradation, doc/metric.md).
// Per iteration: #V metric queries (+ #E·(length_intervals − 1)), O(#E) arithmetic.
// Memory: about 200 bytes per vertex (positions twice, metrics, adjacency, edge
// stiffness) for a grid.
#include <cstdint>
#include <vector>

#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/options.hpp"
#include "metric/field.hpp"

namespace octometric::hexmesh {

struct RelocationReport {
  int iterations = 0;            ///< updates of all the vertices done
  bool converged = false;        ///< the last one moved no vertex by more than tolerance
  double max_relative_move = 0;  ///< largest Eq. 5 move / (mean |x_j − x_i|) of the last one
  std::vector<double> history;   ///< max_relative_move of each iteration
  double seconds = 0;            ///< total, adjacency build included
  double setup_seconds = 0;      ///< edges and adjacency
  double query_seconds = 0;      ///< in MetricField queries (the whole edge pass with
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
