#pragma once
// The equilibrium of Tchon Eq. 5 with the stiffnesses frozen: for each axis a, the
// weighted graph Laplacian system
//     Σ_j k_ij (y_j − y_i) = 0   for every vertex i free along a,
// y_i held at x_i along the axes i may not leave (a box face's vertices slide on it).
// Because the box faces are axis-aligned the three axes decouple; each system is SPD
// (every connected part of the free vertices touches a held one) and is solved by
// conjugate gradients with the diagonal Σ_j k_ij as preconditioner, the three axes in
// lockstep over one pass of the adjacency, from y = x. Every sum has one order whatever
// the thread count (dot products over fixed chunks, added in chunk order), so the result
// is bit-identical for any number of threads.
// Cost per CG iteration: three passes over the #V rows and one over the 2·#E adjacency
// slots; memory: five Vec3 vectors and one double per vertex.
#include <vector>

#include "hexmesh/lattice.hpp"
#include "hexmesh/spring_system.hpp"

namespace octometric::hexmesh {

struct FrozenSolveReport {
  int iterations = 0;      ///< CG iterations done
  bool converged = false;  ///< the residual test below was met
  double residual = 0;     ///< its value at the end
};

/// Solves the frozen-stiffness systems for y (in place; y = x on entry: the start and
/// the held coordinates) until max_i |r_i| / (D_i h_i) ≤ tolerance, with r_i the
/// residual vector Σ_j k_ij (y_j − y_i) on the free axes, D_i = Σ_j k_ij and h_i =
/// mean_length[i] (the Jacobi step of Eq. 5 at ω = 1, relative to the vertex's edges:
/// the measure hexmesh::equilibrium_residual takes), or max_iterations. Vertices with
/// D_i = 0 or h_i = 0 are held. With `lattice` (the cells of a mesh that is a lattice,
/// lattice.hpp) the preconditioner is a multigrid V-cycle (lattice_multigrid.hpp) instead
/// of the diagonal.
FrozenSolveReport solve_frozen_springs(const Adjacency& adj, const std::vector<double>& stiffness,
                                       const std::vector<std::uint8_t>& free_axes,
                                       const std::vector<double>& mean_length, double tolerance,
                                       int max_iterations, std::vector<Vec3>& y,
                                       const Cells* lattice = nullptr);

}  // namespace octometric::hexmesh
