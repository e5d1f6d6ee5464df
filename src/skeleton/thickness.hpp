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
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "octree/build_octree.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/laplacian.hpp"

namespace octometric::skeleton {

struct ThicknessSystem {
  Laplacian laplacian;              ///< free: the nodes without a fixed value
  std::vector<double> fixed;        ///< per node: the fixed value (Dirichlet or fallback), or NaN
  Index rows = 0;                   ///< free nodes
  Eigen::VectorXd rhs;              ///< per row
  Eigen::VectorXd start;            ///< per row: the nearest fixed nodes' value
  double scale = 1;                 ///< the largest fixed τ: the unit of the convergence measure
  Index components = 0;             ///< face-connected components of the nodes
  Index reinstated_components = 0;  ///< components whose maximal cells became Dirichlet
  Index uniform_components = 0;     ///< components without a maximal cell
};

/// Assembles the system. `dirichlet[n]`: τ at node n if it is a kept skeleton cell, NaN
/// otherwise; `maximal_value[n]`: τ at node n if it is a maximal cell (kept or not), NaN
/// otherwise; `delta_world`: δ per node in world units.
ThicknessSystem assemble_thickness(const octree::Octree& octree, const CellGraph& graph,
                                   const std::vector<double>& dirichlet,
                                   const std::vector<double>& maximal_value,
                                   const std::vector<double>& delta_world);

/// τ per node, by LaplacianSolver until no τ would move by more than `tolerance` × the
/// largest τ in one more sweep of Eq. 2. Throws NumericalFailure if it does not converge.
std::vector<double> solve_thickness(const CellGraph& graph, const ThicknessSystem& system,
                                    double tolerance, SolveReport& report);

/// τ per node by the paper's iteration (Eq. 2, Jacobi sweeps in parallel), from the same
/// start, until the same measure is at most `tolerance` or `max_sweeps` sweeps.
/// For tests and the benchmark.
std::vector<double> iterate_thickness(const CellGraph& graph, const ThicknessSystem& system,
                                      double tolerance, int max_sweeps, SolveReport& report);

}  // namespace octometric::skeleton
