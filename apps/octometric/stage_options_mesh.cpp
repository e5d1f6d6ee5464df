// The options of the two meshing stages: the overlay hex mesh and the TetGen mesh.
#include "option_values.hpp"
#include "stage_options.hpp"

namespace octometric::app {
namespace {

// How many cells the overlay grid has: given, or from the field (and a budget).
void add_hex_grid_options(po::options_description& d, hexmesh::Options& o) {
  d.add_options()("hex.grid", value_of(o.grid),
                  "N of the N x N x N overlay grid over the padded bounding box (0: not set; "
                  "then the coarse grid when refining, else 100)");
  d.add_options()("hex.grid-from-field", flag_of(o.grid_from_field),
                  "cells per axis from the field: the hex.grid-quantile of the metric lengths of "
                  "lines through the solid's box");
  d.add_options()("hex.grid-quantile", value_of(o.grid_quantile),
                  "quantile of the lines' metric lengths for hex.grid-from-field, in (0, 1]");
  d.add_options()(
      "hex.axis-passes", value_of(o.axis_passes),
      "with the grid sized by the field (ignored otherwise): relocate, re-size each axis from its "
      "relocated inside edges (about 5% of them above sqrt 2) and start again, this "
      "many times (0: off), in [0, 4]");
  d.add_options()("hex.target-elements", value_of(o.target_elements),
                  "about N hexes inside the solid (0: off): the field is scaled (M <- s^2 M) to "
                  "predict N and the grid it sizes is corrected to N; acts through the "
                  "field-sized grid (implied when hex.grid is not set) or hex.refine, so not "
                  "with a fixed hex.grid alone");
}

// Where the grid starts when refining, and the box it covers.
void add_hex_box_options(po::options_description& d, hexmesh::Options& o) {
  d.add_options()("hex.coarse-grid", value_of(o.coarse_grid),
                  "N of the starting grid when refining with hex.grid = 0 (the paper's 5 x 5 x 5)");
  d.add_options()("hex.margin", value_of(o.margin),
                  "padding of the bounding box on every side, in grid cells");
}

// The pillowing rounds where the metric asks for smaller hexes.
void add_hex_refinement_options(po::options_description& d, hexmesh::Options& o) {
  d.add_options()("hex.refine", value_of(o.refine),
                  "shrink-and-connect (pillowing) rounds where the metric asks for smaller "
                  "hexes, then hex.dice splits in 8 (0: no refinement)");
  d.add_options()("hex.refine-threshold", value_of(o.refine_threshold),
                  "a hex is refined when its longest metric length exceeds this");
  d.add_options()("hex.shrink-fraction", value_of(o.shrink_fraction),
                  "how far pillowing moves each copied vertex into the shrink set, in (0, 1)");
}

// What follows the rounds: the dicing, and the budget of the whole refinement.
void add_hex_dicing_options(po::options_description& d, hexmesh::Options& o) {
  d.add_options()("hex.dice", value_of(o.dice),
                  "splits of every hex in 8 after the refinement rounds (with hex.refine > 0)");
  d.add_options()("hex.max-hexes", value_of(o.max_hexes),
                  "hex budget of the refinement; exceeding it stops with exit code 4");
}

// The spring relocation of the vertices (Eq. 5) and when it stops.
void add_hex_relocation_options(po::options_description& d, hexmesh::Options& o) {
  d.add_options()("hex.solver", choice_of(o.solver, hexmesh::to_string, hexmesh::parse_solver),
                  "how the spring relocation (Eq. 5) is solved: picard (frozen stiffnesses, "
                  "the linear systems solved exactly, repeated) or jacobi (the paper's sweep)");
  d.add_options()("hex.relax", value_of(o.relax),
                  "ω of the jacobi solver's sweep (Eq. 5), in (0, 1]");
  d.add_options()("hex.tolerance", value_of(o.tolerance),
                  "relocation stops when Eq. 5 moves no vertex by more than this fraction of "
                  "its mean edge length");
  d.add_options()("hex.max-iterations", value_of(o.max_iterations),
                  "cap on the relocation iterations: picard's solves or jacobi's sweeps (0: no "
                  "relocation)");
  d.add_options()("hex.levels", value_of(o.levels),
                  "picard on the overlay grid: lattices of the nested start, the grid "
                  "included, each with half the cells per axis of the next (0: as many as keep "
                  "8 cells per axis; 1: the grid alone)");
  d.add_options()("hex.quality-floor", value_of(o.quality_floor),
                  "picard: no step takes a hex's smallest scaled Jacobian below this (or below "
                  "its value before the step, if lower; 0: only no hex folds), in [0, 1)");
  d.add_options()("hex.fold-guard", flag_of(o.fold_guard),
                  "picard: cut the steps that would fold a hex or take it below "
                  "hex.quality-floor, and even the springs there (false: Eq. 5's own "
                  "iteration, folds only counted)");
  d.add_options()("hex.multigrid", flag_of(o.multigrid),
                  "picard on the overlay grid: precondition its linear systems by a multigrid "
                  "cycle on the grid's lattice (false: by their diagonal)");
}

// How the metric is looked up and lengths measured (Eq. 6), and which hexes are inside.
void add_hex_measurement_options(po::options_description& d, hexmesh::Options& o) {
  d.add_options()("hex.interpolation",
                  choice_of(o.interpolation, hexmesh::to_string, hexmesh::parse_interpolation),
                  "metric lookup at vertices and centroids: cell (constant per leaf) or "
                  "log-euclidean (trilinear in log M)");
  d.add_options()("hex.length-intervals", value_of(o.length_intervals),
                  "trapezoidal intervals per edge for the metric length (Eq. 6)");
  d.add_options()("hex.inside", choice_of(o.inside, hexmesh::to_string, hexmesh::parse_inside_test),
                  "a hex is inside the solid by its centroid or by all 8 corners (centroid, "
                  "corners)");
}

// The body-fitted mesh built from the inside hexes.
void add_hex_fit_options(po::options_description& d, hexmesh::Options& o) {
  d.add_options()("hex.fit", flag_of(o.fit),
                  "build the body-fitted hex mesh (hex_mesh.vtu, .msh, .exo): the inside hexes "
                  "as a manifold core, a pillowed buffer layer projected onto the surface with "
                  "its sharp features, untangled and optimised to the metric");
  d.add_options()("hex.fit-buffer-fraction", value_of(o.fit_buffer_fraction),
                  "how far the buffer layer's inner vertices move into the core, in (0, 1)");
  d.add_options()("hex.fit-max-iterations", value_of(o.fit_max_iterations),
                  "cap on the iterations of each optimisation phase of the body-fitted mesh");
  d.add_options()("hex.fit-quality-goal", value_of(o.fit_quality_goal),
                  "the last polishes of the body-fitted mesh raise every hex whose worst scaled "
                  "Jacobian is below this (in goals stepped by 0.2 from 0.3), in (0, 1)");
  d.add_options()("hex.fit-quality-rounds", value_of(o.fit_quality_rounds),
                  "guarded rounds on the hexes still below scaled Jacobian 0.3 after the "
                  "polishes: features released or boundary vertices freed around them, each "
                  "round kept only if the worst hex rose (0: none), in [0, 20]");
}

// TetGen's quality bound and the sizes it meshes at.
void add_tet_quality_options(po::options_description& d, tetmesh::Options& o) {
  d.add_options()("tet.radius-edge", value_of(o.radius_edge),
                  "radius-edge bound of TetGen's refinement: circumradius / shortest edge, >= 1");
  d.add_options()("tet.size-factor", value_of(o.size_factor),
                  "calibration: TetGen splits tets whose circumradius exceeds this x the size, so "
                  "that edges come out at the field's size");
  d.add_options()("tet.uniform", flag_of(o.uniform),
                  "mesh at the field's smallest size over the solid everywhere (the uniform "
                  "comparison)");
}

// The surface coarsening before TetGen, and the tet budget.
void add_tet_coarsening_options(po::options_description& d, tetmesh::Options& o) {
  d.add_options()("tet.coarsen", value_of(o.coarsen),
                  "coarsen the surface to the wanted sizes before TetGen (true/false)");
  d.add_options()("tet.coarsen-angle", degrees_of(o.coarsen_angle),
                  "largest turn of a triangle's normal in one coarsening collapse, degrees");
  d.add_options()("tet.max-elements", value_of(o.max_elements),
                  "tet budget; exceeding it (or its estimate) stops with exit code 4");
}

}  // namespace

void add_hex_options(po::options_description& d, hexmesh::Options& o) {
  add_hex_grid_options(d, o);
  add_hex_box_options(d, o);
  add_hex_refinement_options(d, o);
  add_hex_dicing_options(d, o);
  add_hex_relocation_options(d, o);
  add_hex_measurement_options(d, o);
  add_hex_fit_options(d, o);
}

void add_tet_options(po::options_description& d, tetmesh::Options& o) {
  add_tet_quality_options(d, o);
  add_tet_coarsening_options(d, o);
}

}  // namespace octometric::app
