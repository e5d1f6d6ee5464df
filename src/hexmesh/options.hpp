#pragma once
// Options of the overlay hex stage (Tchon §5; doc/design.md §8): the Cartesian grid,
// the conformal refinement (hexmesh/refine.hpp) and the spring relocation in the metric
// (hexmesh/relocate.hpp). Keys `hex.<name>` (dashes for underscores; `refine` is
// `hex.refine`).
#include <string>

#include "core/types.hpp"
#include "metric/field.hpp"

namespace octometric::hexmesh {

/// Which hexes count as inside the solid (winding number > 1/2 at the tested points).
enum class InsideTest {
  centroid,  ///< the mean of the 8 corners (the paper's "interior elements")
  corners,   ///< all 8 corners: only hexes wholly inside a convex part
};
const char* to_string(InsideTest t);  ///< "centroid", "corners"
/// Inverse of to_string; throws BadOption naming the key for anything else.
InsideTest parse_inside_test(const std::string& text);

/// How the relocation finds Eq. 5's fixed point (hexmesh/relocate.hpp).
enum class Solver {
  picard,  ///< frozen stiffnesses, the three weighted-Laplacian systems solved by CG, repeated
  jacobi,  ///< the paper's sweep: x_i ← x_i + ω (k-weighted mean of the neighbours − x_i)
};
const char* to_string(Solver s);  ///< "picard", "jacobi"
/// Inverse of to_string; throws BadOption naming the key for anything else.
Solver parse_solver(const std::string& text);

const char* to_string(metric::Interpolation how);  ///< "cell", "log-euclidean"
/// Inverse of to_string; throws BadOption naming the key for anything else.
metric::Interpolation parse_interpolation(const std::string& text);

/// The grid of Tchon §5 (100 × 100 × 100), used when neither grid nor refine is set.
inline constexpr Index kDefaultGrid = 100;
/// Largest cells per axis (edge ids of a cube grid stay within a 32-bit Index).
inline constexpr Index kMaxGrid = 800;

struct Options {
  // --- the overlay grid
  /// N: the grid has N × N × N hexes over the (padded) bounding box, N cells per axis
  /// whatever the box's proportions. 0: not set — `octometric run` then stops at the
  /// metric unless refine > 0, and the grid is coarse_grid when refining, kDefaultGrid
  /// (Tchon's 100) otherwise (grid_cells()).
  Index grid = 0;
  /// Cells per axis from the field instead (grid_cells_from_field, overlay_grid.hpp):
  /// along each axis the grid_quantile of the metric lengths of lines through the
  /// solid's box, so that relocation can give the edges metric length about 1. Not with
  /// grid > 0 nor with refine > 0 (the refinement starts from coarse_grid).
  bool grid_from_field = false;
  /// Quantile of the lines' metric lengths, in (0, 1]: 1 sizes the grid for the densest
  /// line.
  double grid_quantile = 0.9;
  /// With the grid sized by the field (ignored otherwise): this many times, relocate the
  /// grid, re-size each axis from its relocated inside edges (resized_axes,
  /// overlay_grid.hpp: about 5 % of them above √2) and start again from the uniform grid
  /// with those cells (0: off; the passes stop early once the cells stay the same). The
  /// field's quantile is per line, blind to where relocation gathers the vertices; one
  /// pass corrects it per axis (doc/hexmesh.md). In [0, 4].
  int axis_passes = 0;
  /// N of the starting grid when refining (refine > 0) with grid = 0 (the paper's
  /// dinosaur: 5 × 5 × 5, refined, diced, relocated).
  Index coarse_grid = 5;
  /// About this many hexes inside the solid (0: off). The field is scaled, M ← s² M, before
  /// the stage meshes it: s = (target / N*)^(1/3), N* = ∫ sqrt(det M) the hexes it predicts
  /// (metric/predicted_elements.hpp), then, when the grid is sized by the field, corrected
  /// until the grid's estimated inside count is the target (budget_scale, budget.hpp). It
  /// acts through the field-sized grid and the refinement: with grid = 0 and refine = 0 it
  /// implies grid_from_field; with a fixed grid it needs refine > 0 (validate()).
  Index target_elements = 0;
  /// Padding of the bounding box on every side, in grid cells: the solid spans
  /// N − 2·margin cells per axis. 1 keeps the surface strictly inside with one layer of
  /// outside hexes and keeps a box-shaped solid's faces half a cell from every centroid.
  double margin = 1;

  // --- the refinement (refine.hpp): `refine` rounds of shrink-and-connect, then `dice`
  /// Shrink-and-connect rounds (nested shrink sets); 0: no refinement at all (no dicing
  /// either).
  int refine = 0;
  /// A hex is marked when its longest metric length exceeds this ("edges well above 1
  /// in the metric").
  double refine_threshold = 2;
  /// pillow()'s fraction, in (0, 1): how far each copy moves toward its fan's centroids
  /// (0.5: a layer a quarter of the hex thick on flat parts of the surface).
  double shrink_fraction = 0.5;
  /// Splits of every hex in 8 after the rounds (each multiplies #H by 8); only when
  /// refine > 0.
  int dice = 1;
  /// ResourceLimit instead of a refinement step that would make more hexes than this.
  Index max_hexes = 50'000'000;

  // --- the relocation (relocate.hpp, Eq. 5–6)
  Solver solver = Solver::picard;
  /// ω of Eq. 5 (the Jacobi solver only), in (0, 1].
  double relax = 0.5;
  /// Relocation stops when Eq. 5's move of every vertex is within this fraction of its
  /// mean incident edge length (Picard: the damped step towards the frozen solution,
  /// before the no-fold cut; Jacobi: the damped move of the last iteration).
  double tolerance = 1e-3;
  /// Cap on the relocation iterations: Picard's frozen solves, or Jacobi's sweeps (0: no
  /// relocation).
  int max_iterations = 500;
  /// Picard on the overlay grid: lattices of the nested start, the grid included (0: as
  /// many as keep 8 cells on every axis, halving the cells per axis; 1: the grid alone).
  int levels = 0;
  /// Picard: no step takes a hex's smallest scaled Jacobian below min(this, its value
  /// before the step) (0: only no hex folds), in [0, 1).
  double quality_floor = 0.1;
  /// Picard: cut the steps that would fold a hex (or take it below quality_floor) and
  /// even the springs there (spring_blend.hpp); false: every step whole, the iteration of
  /// Eq. 5 itself (converges on grids finer than the field asks, where the cut steps
  /// stall; folds are not prevented, only counted at the end).
  bool fold_guard = true;
  /// Picard on the overlay grid: the frozen systems preconditioned by a multigrid V-cycle
  /// on the lattice (lattice_multigrid.hpp); false, or any other mesh: the diagonal.
  bool multigrid = true;
  /// How M is looked up at vertices and centroids (Tchon: "interpolated on the
  /// background octree"), for the refinement, the relocation and the statistics.
  metric::Interpolation interpolation = metric::Interpolation::log_euclidean;
  /// Trapezoidal intervals per edge for Eq. 6: 1 uses the two endpoints' metrics (the
  /// paper's "simple trapezoidal rule"); k > 1 adds k − 1 metric queries per edge.
  int length_intervals = 1;

  // --- the interior
  InsideTest inside = InsideTest::centroid;

  // --- the body-fitted mesh (body_fit.hpp)
  /// After the relocation, build the body-fitted mesh from the inside hexes: core, buffer
  /// layer, projection onto the surface, untangling and optimisation.
  bool fit = false;
  /// pillow()'s fraction for the buffer layer, in (0, 1).
  double fit_buffer_fraction = 0.5;
  /// Cap on each optimisation phase's iterations (untangling, then smoothing).
  int fit_max_iterations = 200;
  /// The last polish raises every hex whose worst scaled Jacobian is below it, in (0, 1).
  double fit_quality_goal = 0.65;
  /// Guarded rounds that trade features and surface for the worst hex (body_fit.hpp), in [0, 20].
  int fit_quality_rounds = 3;

  /// The hex stage was asked for (grid, grid_from_field, refine or target_elements set):
  /// `octometric run` goes on to it.
  bool requested() const {
    return grid > 0 || grid_from_field || refine > 0 || target_elements > 0;
  }
  /// The grid's cells per axis come from the field: grid_from_field, or target_elements
  /// without a fixed grid (never when refining, which starts from a fixed grid).
  bool grid_sized_by_field() const {
    return refine == 0 && (grid_from_field || (target_elements > 0 && grid == 0));
  }
  /// N of the grid the stage starts from: grid if set, else coarse_grid when refining,
  /// else kDefaultGrid.
  Index grid_cells() const { return grid > 0 ? grid : refine > 0 ? coarse_grid : kDefaultGrid; }

  /// Throws BadOption naming the key (`--hex.<name>`) of an out-of-range value.
  void validate() const;
};

}  // namespace octometric::hexmesh
