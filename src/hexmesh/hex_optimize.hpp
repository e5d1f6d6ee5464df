#pragma once
// Untangling and target-matrix optimisation of a hex mesh with constrained vertices: the
// fourth step of the body-fitted mesher (core + pillowed buffer whose outer vertices were
// projected onto the surface). Three phases, each a Gauss–Seidel sweep by vertex colour:
//  1. untangle — simultaneous untangling and smoothing (Escobar et al. 2003; for hexes
//     Ruiz-Gironés et al.): the TMOP energy below with det T replaced by the regularised
//     h_δ(σ) = (σ + sqrt(σ² + 4δ²))/2 > 0, δ = sqrt(ε(ε − σ_min)) from the worst sample
//     det σ_min of the mesh (ε = untangle_margin), recomputed every sweep so that δ
//     shrinks as the mesh untangles. Chosen over Σ max(0, ε − det) because it is smooth
//     (Newton applies), pulls inverted samples through zero instead of parking them at ε,
//     and tends to the phase-2 energy as δ → 0, so phase 2 starts from a mesh already
//     shaped by the same energy. Ends when no hex is inverted. Its steps first keep every
//     valid hex valid; where that rule stalls with hexes still inverted (a fold that can
//     only be undone by passing a neighbour through zero) the phase goes on with
//     Escobar's own acceptance, energy decrease only (relaxed_untangling), on the vertices
//     within two rings of hexes of the inverted ones, and ends at the positions with the
//     fewest inverted hexes it reached.
//  2. smooth — the same energy with δ = 0 (a barrier at det T = 0) on the valid hexes
//     (any still inverted keep a δ > 0, so that their vertices can still move):
//       μ(T) = |T|²_F / (3 det(T)^(2/3)) − 1 + size_weight · ((det T + 1/det T)/2 − 1)
//     per sample: the 8 corners and the centre of every hex (Knupp's shape metric and an
//     inverse-symmetric size metric, Dobrev et al.'s TMOP; both 0 iff T is a rotation).
//  3. worst — on the vertices of hexes whose min scaled Jacobian is below quality_goal, a
//     few local max–min steps of the smallest corner scaled Jacobian around the vertex
//     (up the gradient of a soft-min), taken only if that smallest value rises and no hex
//     around the vertex loses quality below min(its own, the new smallest, quality_goal).
// μ is tmop_energy (hexmesh/tmop_energy.hpp) of T = W⁻¹ A, A the sample's Jacobian (at a
// corner its three edge vectors in the order of quality.hpp, at the centre the trilinear
// map's) and W the hex's target: T measures A in the target's space, so T is a rotation
// iff the hex is the target's cube whichever of the hex's local axes runs along which
// physical direction (TMOP's A W⁻¹ would put W in the hex's reference frame instead, and
// that frame turns from corner to corner).
// A vertex step: the analytic gradient of its local energy (the 5 samples per hex it
// moves), the 3×3 Hessian by central differences of it, both restricted to the tangent
// space of its constraint (from differences of the projector); Newton, or steepest descent
// scaled by the curvature when the Hessian is not positive definite; halving line search;
// moved constrained vertices projected. A step is taken only if the local energy decreases
// and no hex around the vertex that was valid (9 sample dets > 0) becomes inverted (but
// see phase 1). A phase stops when the energy's decrease over a sweep is below tolerance
// times the energy (or times a floor of 1e-4 per sample: an energy tending to its minimum
// 0 keeps losing a fixed fraction per sweep), or after max_iterations.
// Parallel: vertices sharing a hex get different colours (greedy, by id); the vertices of
// one colour move in parallel and read no position another of them writes, so results are
// bit-identical for any thread count.
// Cost per sweep and movable vertex: about 10–20 local-energy evaluations (9 for gradient
// and Hessian, the rest line search), each 5 samples per incident hex. Memory: O(#V + #H).
#include <cstdint>
#include <vector>

#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

/// How a vertex may move.
enum class VertexRole : std::uint8_t {
  free,     ///< anywhere in 3D
  surface,  ///< on its surface: moved in its tangent plane, then projected
  curve,    ///< on its feature curve: moved along its tangent, then projected
  fixed,    ///< never
};

/// Puts a moved surface or curve vertex back on its constraint. Called concurrently from
/// several threads: project must be thread-safe and deterministic.
class VertexProjector {
 public:
  virtual ~VertexProjector() = default;
  /// The point of vertex's surface (or curve) nearest to p.
  virtual Vec3 project(Index vertex, const Vec3& p) const = 0;
  /// Orthonormal directions of vertex's surface (dims = 2) or curve (1) near p, in the
  /// leading columns (the others zero). This default takes the leading eigenvectors of the
  /// symmetrised central-difference Jacobian of project() with probes ± step (which
  /// approximates the orthogonal projector onto the tangent): 6 projections.
  virtual Mat3 tangents(Index vertex, const Vec3& p, int dims, double step) const;
};

struct OptimizeOptions {
  int max_iterations = 200;       ///< sweeps per phase at most
  double tolerance = 1e-4;        ///< stop a phase below this relative energy decrease per sweep
  double untangle_margin = 1e-2;  ///< ε of phase 1's δ = sqrt(ε(ε − σ_min)), σ = det T
  double size_weight = 0.5;       ///< weight of the size term in μ (0: shape only)
  double quality_goal = 0.3;      ///< phase 3 works on hexes with min scaled Jacobian below
  /// When phase 1 stalls with hexes inverted, continue it accepting any step that lowers
  /// the regularised energy (valid hexes may fold on the way); false: stop there.
  bool relaxed_untangling = true;
  int worst_iterations = 30;      ///< sweeps of phase 3 at most (0: no phase 3)
  int line_search_halvings = 12;  ///< step halvings before a vertex gives up its step

  void validate() const;  ///< throws BadOption naming the field
};

struct OptimizeReport {
  int untangle_iterations = 0;  ///< sweeps of phase 1
  int smooth_iterations = 0;    ///< sweeps of phase 2
  int relaxed_iterations = 0;   ///< of which with the relaxed rule (relaxed_untangling)
  int worst_iterations = 0;     ///< sweeps of phase 3
  Index inverted_before = 0;    ///< hexes with a sample det ≤ 0 at the start
  Index inverted_after = 0;     ///< and at the end
  double min_sj_before = 0;     ///< min over hexes of min_scaled_jacobian (quality.hpp)
  double min_sj_smoothed = 0;   ///< after phase 2 (phase 3 starts from it)
  double min_sj_after = 0;
  double mean_sj_after = 0;         ///< mean over hexes of min_scaled_jacobian
  double energy_before = 0;         ///< Σ μ over all samples at the start of phase 2 (its δ)
  double energy_after = 0;          ///< and at its end
  std::int64_t vertex_updates = 0;  ///< vertex steps tried, all phases (for updates / s)
  std::int64_t vertex_moves = 0;    ///< of which taken
  double seconds = 0;
  /// Phase 2 met its tolerance and no hex is left inverted.
  bool converged = false;
  std::vector<Index> still_inverted;  ///< hexes inverted at the end, ascending
};

/// Moves mesh.V in place (vertices with role fixed keep their coordinates bit for bit).
/// role: #V entries. projector: required when a vertex is surface or curve. target: #H
/// ideal corner Jacobians W_h (columns the ideal hex's edge vectors, e.g. M^(−1/2) for a
/// metric M: the ideal hex is then a unit cube in M), det W_h > 0; empty: W_h = ℓ_h I with
/// ℓ_h the hex's mean edge length at the start (shape, and the hex's own size).
/// Throws BadOption for options or sizes out of range, BadInput for a non-positive det W.
OptimizeReport optimize_hexes(HexMesh& mesh, const std::vector<VertexRole>& role,
                              const VertexProjector* projector, const std::vector<Mat3>& target,
                              const OptimizeOptions& options);

/// The last polish of a mesh optimize_hexes has finished with: phase 3 alone, then joint
/// max–min steps, hex by hex (the worst first, ties by id, one at a time: deterministic),
/// of all the movable corners of each hex still below quality_goal: up the soft-min of the
/// corner scaled Jacobians of the hexes around them, each corner in its constraint's
/// tangent space, taken when their smallest value rises and no hex around falls below
/// min(its own, the new smallest, quality_goal) nor inverts. Rounds until no hex rises or
/// worst_iterations. Where the one-vertex steps stall because every corner's move alone
/// lowers a neighbour, moving the corners together can still raise the hex. Never lowers
/// the mesh's smallest scaled Jacobian. Reports min_sj_before / after, vertex_updates
/// (steps tried: one per vertex or per hex) and vertex_moves.
OptimizeReport polish_worst_hexes(HexMesh& mesh, const std::vector<VertexRole>& role,
                                  const VertexProjector* projector, const OptimizeOptions& options);

}  // namespace octometric::hexmesh
