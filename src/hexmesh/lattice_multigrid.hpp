#pragma once
// A multigrid preconditioner for the frozen-spring systems (frozen_springs.hpp) on a
// lattice (the overlay grid, lattice.hpp). Its edges run along the three axes only, so
// aggregating 2 × 2 × 2 blocks of vertices (piecewise-constant interpolation, the
// Galerkin product PᵀAP) gives again a lattice whose edges run along the axes: the
// coarse operator is a weighted graph Laplacian of the same shape, with the weight of a
// coarse edge the sum of the fine edges between its two blocks. The three axes' systems
// differ only by their held vertices, so every weight and diagonal holds one value per
// system (a Vec3) and the three are preconditioned in lockstep.
// One application is a V-cycle: a damped Jacobi sweep before and after the coarse
// correction (the same sweep, so the cycle is symmetric), an exact dense Cholesky solve
// on the coarsest lattice (at most kCoarsestVertices vertices). Every output value is
// one vertex's sum in a fixed order: bit-identical for any thread count.
// Setup O(#V), memory about 120 bytes per fine vertex; one cycle about four passes over
// the fine lattice.
#include <Eigen/Cholesky>
#include <array>
#include <vector>

#include "hexmesh/lattice.hpp"
#include "hexmesh/spring_system.hpp"

namespace octometric::hexmesh {

class LatticeMultigrid {
 public:
  /// The hierarchy for the systems on the lattice of `cells` whose edges `adj` lists
  /// with `stiffness`: vertex i solved along axis a where mask[i][a] = 1, its diagonal
  /// diagonal[i] = Σ_j k_ij (the held neighbours' springs included, as in the systems).
  LatticeMultigrid(const Cells& cells, const Adjacency& adj, const std::vector<double>& stiffness,
                   const std::vector<Vec3>& mask, const std::vector<double>& diagonal);

  /// z = B r, one V-cycle from z = 0 (B symmetric positive definite on the solved axes,
  /// 0 on the others).
  void apply(const std::vector<Vec3>& r, std::vector<Vec3>& z) const;

  /// Lattices in the hierarchy, the fine one included.
  int levels() const { return int(levels_.size()); }

  struct Level {
    std::array<Index, 3> n{};                 ///< vertices per axis
    std::array<std::vector<Vec3>, 3> weight;  ///< [b][v]: edge v → v + e_b, per system
    std::vector<Vec3> diagonal;               ///< per system; 1 where not solved
    std::vector<Vec3> mask;                   ///< 1 on the solved systems
  };

 private:
  void cycle(size_t level, const std::vector<Vec3>& r, std::vector<Vec3>& x) const;
  void coarsest_solve(const std::vector<Vec3>& r, std::vector<Vec3>& x) const;

  std::vector<Level> levels_;
  /// Per level, the cycle's vectors (kept: a cycle allocates nothing).
  struct Work {
    std::vector<Vec3> residual, rhs, solution;
  };
  mutable std::vector<Work> work_;
  /// Per system, the coarsest lattice's solved vertices and its dense Cholesky factor.
  std::array<std::vector<Index>, 3> coarsest_rows_;
  std::array<Eigen::LLT<Eigen::MatrixXd>, 3> coarsest_factor_;
};

}  // namespace octometric::hexmesh
