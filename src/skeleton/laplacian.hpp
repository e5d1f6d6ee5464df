#pragma once
// The weighted face-neighbour Laplacian of Tchon's Eqs. 2 and 4 on the solid's leaves,
// with some nodes fixed (Dirichlet):
//   Σ_{j ∈ N_f(i)} (u_j − u_i) / l_ij = 0 at every free node i,  l_ij = |c_i − c_j|,
// assembled once as a symmetric positive-definite system A u = b over the free nodes
// (couplings to fixed nodes go to b), and solved for any number of right-hand sides
// with one incomplete Cholesky factor: the thickness τ (one field) and the six metric
// components (Eq. 4) use it. The paper's Eq. 2 / 4 is the Jacobi iteration of the
// same system, kept for tests and the benchmark.
//
// Convergence is measured in the unknown's own units: the largest correction one more
// Jacobi sweep would make, max_i |r_i| / A_ii / scale_i with r = b − Au. (‖r‖ / ‖b‖ is a
// poor measure here: b lives only on the rows next to fixed nodes, while fine cells
// carry weights 1 / l hundreds of times larger, so 1e-10 in that norm asks for ~1e-13
// in the fine rows.)
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "octree/build_octree.hpp"
#include "skeleton/cell_graph.hpp"

namespace octometric::skeleton {

struct Laplacian {
  std::vector<Index> unknown;  ///< per node: row, or -1 for a fixed node
  std::vector<Index> node;     ///< per row: its node
  Index rows = 0;
  std::vector<std::int64_t> offsets;        ///< CSR of couplings to free nodes (rows + 1)
  std::vector<Index> column;                ///< rows of free face neighbours
  std::vector<double> weight;               ///< 1 / l_ij
  std::vector<std::int64_t> fixed_offsets;  ///< CSR of couplings to fixed nodes (rows + 1)
  std::vector<Index> fixed_node;            ///< fixed face neighbours (node ids)
  std::vector<double> fixed_weight;         ///< 1 / l_ij
  std::vector<double> diagonal;             ///< Σ_j 1 / l_ij over every face neighbour
};

/// Assembles the Laplacian of `graph`'s nodes with `fixed[n]` nodes held. A free node
/// must reach a fixed one through face neighbours (else the system is singular).
Laplacian assemble_laplacian(const octree::Octree& octree, const CellGraph& graph,
                             const std::vector<char>& fixed);

/// b per row for the fixed nodes' values (per node; only the fixed entries are read).
Eigen::VectorXd laplacian_rhs(const Laplacian& laplacian, const std::vector<double>& value);

/// A first guess per row: breadth-first from the fixed nodes over free face neighbours,
/// each row taking the weighted mean of its already-reached neighbours' values (fixed
/// neighbours first). Rows no fixed node reaches get `fallback`.
Eigen::VectorXd laplacian_start(const Laplacian& laplacian, const std::vector<double>& value,
                                double fallback);

struct SolveReport {
  int iterations = 0;
  double residual = 0;     ///< max_i |r_i| / A_ii / scale_i at the end
  double l2_residual = 0;  ///< ‖b − Au‖ / ‖b‖ at the end, for reference
  bool converged = false;
};

/// Conjugate gradients preconditioned by an incomplete Cholesky factor of A (Eigen's,
/// natural ordering: the Morton order of the leaves), computed once per solver. Products
/// run in parallel and sums in fixed blocks, so results do not depend on the thread count.
class LaplacianSolver {
 public:
  /// Throws NumericalFailure if the factorisation fails.
  explicit LaplacianSolver(const Laplacian& laplacian);
  ~LaplacianSolver();
  /// Solves A u = b from `u` (the start, overwritten) until the measure above, with the
  /// per-row `scale`, is at most `tolerance`. Throws NumericalFailure if it does not
  /// converge.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& u, const Eigen::VectorXd& scale,
             double tolerance, SolveReport& report) const;

 private:
  struct Factor;
  const Laplacian& laplacian_;
  std::unique_ptr<Factor> factor_;
};

/// The paper's iteration (Jacobi sweeps of Eq. 2 / 4, in parallel) from `u` until the
/// measure is at most `tolerance` or `max_sweeps` sweeps. For tests and the benchmark.
void iterate_laplacian(const Laplacian& laplacian, const Eigen::VectorXd& b, Eigen::VectorXd& u,
                       const Eigen::VectorXd& scale, double tolerance, int max_sweeps,
                       SolveReport& report);

}  // namespace octometric::skeleton
