#pragma once
// Thickness τ (Tchon §4.2, Eq. 2): Dirichlet values on the kept skeleton cells, and at
// every other interior and boundary cell the weighted mean of its face neighbours,
//   Σ_{j ∈ N_f(i)} (τ_j − τ_i) / l_ij = 0,   l_ij = |c_i − c_j| between cell centres.
// Eq. 2 is the Jacobi iteration of this linear system; it is solved here with conjugate
// gradients (the matrix is symmetric positive definite once each face-connected
// component holds a Dirichlet cell), preconditioned by an incomplete Cholesky factor and
// started from the value of the nearest Dirichlet cell. Exterior cells take no part:
// the solid's outer faces are insulated (zero flux).
//
// A component with no kept skeleton cell takes its maximal cells as Dirichlet cells
// (pruning removed all of them, e.g. a part made only of corner branches); one with no
// maximal cell either (every cell a boundary cell: thinner than the cells) takes
// τ = 2 · its largest δ, uniform.
#include <cstdint>
#include <vector>

#include "octree/build_octree.hpp"
#include "skeleton/cell_graph.hpp"

namespace octometric::skeleton {

struct ThicknessSystem {
  std::vector<Index> unknown;  ///< per node: row of the system, or -1 for a fixed node
  std::vector<double> fixed;   ///< per node: the fixed value (Dirichlet or fallback)
  Index rows = 0;
  std::vector<std::int64_t> offsets;  ///< CSR of the off-diagonal couplings (rows + 1)
  std::vector<Index> column;          ///< row ids of unknown face neighbours
  std::vector<double> weight;         ///< 1 / l_ij
  std::vector<double> diagonal;       ///< Σ_j 1 / l_ij over every face neighbour
  std::vector<double> rhs;            ///< Σ over fixed face neighbours of τ_j / l_ij
  std::vector<double> start;          ///< first guess: the nearest fixed nodes' value
  Index components = 0;               ///< face-connected components of the nodes
  Index reinstated_components = 0;    ///< components whose maximal cells became Dirichlet
  Index uniform_components = 0;       ///< components without a maximal cell
};

/// Assembles the system. `dirichlet[n]`: τ at node n if it is a kept skeleton cell, NaN
/// otherwise; `maximal_value[n]`: τ at node n if it is a maximal cell (kept or not), NaN
/// otherwise; `delta_world`: δ per node in world units.
ThicknessSystem assemble_thickness(const octree::Octree& octree, const CellGraph& graph,
                                   const std::vector<double>& dirichlet,
                                   const std::vector<double>& maximal_value,
                                   const std::vector<double>& delta_world);

/// Convergence is measured in τ's own units: the largest correction one more sweep of
/// Eq. 2 would make, relative to the largest τ, max_i |r_i| / A_ii / max_i |τ_i| with
/// r = b − Aτ. (‖r‖ / ‖b‖ is a poor measure here: b lives only on the few rows next to
/// Dirichlet cells, while fine cells carry weights 1 / l hundreds of times larger, so
/// a relative 2-norm of 1e-10 asks for τ to ~1e-13 in the fine rows.)
struct SolveReport {
  int iterations = 0;
  double residual = 0;     ///< the measure above at the end
  double l2_residual = 0;  ///< ‖b − Aτ‖ / ‖b‖ at the end, for reference
  bool converged = false;
};

/// τ per node: the system solved by conjugate gradients preconditioned by an incomplete
/// Cholesky factor (Eigen's), with parallel products and fixed-order sums (the result
/// does not depend on the thread count), until the residual measure is at most
/// `tolerance`. Throws NumericalFailure if it does not converge.
std::vector<double> solve_thickness(const CellGraph& graph, const ThicknessSystem& system,
                                    double tolerance, SolveReport& report);

/// τ per node by the paper's iteration (Eq. 2, Jacobi sweeps in parallel), from the same
/// start, until the residual measure is at most `tolerance` or `max_sweeps` sweeps.
/// For tests and the benchmark.
std::vector<double> iterate_thickness(const CellGraph& graph, const ThicknessSystem& system,
                                      double tolerance, int max_sweeps, SolveReport& report);

}  // namespace octometric::skeleton
