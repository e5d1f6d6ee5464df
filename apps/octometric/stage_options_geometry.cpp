// The options of the stages that read the surface and build the octree and its skeleton.
#include "option_values.hpp"
#include "stage_options.hpp"

namespace octometric::app {
namespace {

// What the cleaning welds and drops as degenerate.
void add_surface_cleaning_options(po::options_description& d, surface::Options& o) {
  d.add_options()("surface.weld-tolerance", value_of(o.weld_tolerance),
                  "weld distance, relative to the bounding-box diagonal");
  d.add_options()("surface.area-tolerance", value_of(o.area_tolerance),
                  "triangles with area below (tol * diagonal)^2 are degenerate");
}

// The sharp features and the orientation of the cleaned surface.
void add_surface_shape_options(po::options_description& d, surface::Options& o) {
  d.add_options()("surface.feature-angle", degrees_of(o.feature_angle),
                  "dihedral angle (degrees) above which an edge is a sharp feature");
  d.add_options()("surface.orient", value_of(o.orient),
                  "orient components consistently and outward (true/false)");
}

// The range of the cell sizes, in world units.
void add_octree_size_options(po::options_description& d, octree::Options& o) {
  d.add_options()("octree.h-min", value_of(o.h_min),
                  "smallest cell size, world units (0: bounding-box diagonal / 512)");
  d.add_options()("octree.h-max", value_of(o.h_max),
                  "largest cell size, world units (0: diagonal / 8)");
}

// What a cell is refined by (curvature, separation of the surface) and how deep.
void add_octree_refinement_options(po::options_description& d, octree::Options& o) {
  d.add_options()("octree.curvature-angle", degrees_of(o.curvature_angle),
                  "θ of the curvature target h = θ / |κ|, degrees");
  d.add_options()("octree.max-level", value_of(o.max_level),
                  "deepest level allowed (0: from h-min)");
  d.add_options()("octree.separation", value_of(o.separation),
                  "refine by the separation criterion (true/false)");
}

// The budget of the tree and the padding of its root cube.
void add_octree_limit_options(po::options_description& d, octree::Options& o) {
  d.add_options()("octree.max-leaves", value_of(o.max_leaves),
                  "leaf budget (0: from the machine's memory); exceeding it stops with exit "
                  "code 4");
  d.add_options()("octree.padding", value_of(o.padding),
                  "root cube padding on each side, fraction of the largest extent");
}

}  // namespace

void add_surface_options(po::options_description& d, surface::Options& o) {
  add_surface_cleaning_options(d, o);
  add_surface_shape_options(d, o);
}

void add_curvature_options(po::options_description& d, curvature::Options& o) {
  d.add_options()("curvature.smoothing-rings", value_of(o.smoothing_rings),
                  "rings of neighbours over which curvature tensors are averaged (0-8)");
}

void add_octree_options(po::options_description& d, octree::Options& o) {
  add_octree_size_options(d, o);
  add_octree_refinement_options(d, o);
  add_octree_limit_options(d, o);
}

void add_skeleton_options(po::options_description& d, skeleton::Options& o) {
  d.add_options()("skeleton.prune-angle", degrees_of(o.prune_angle),
                  "skeleton cells whose separation angle is below this are pruned, degrees");
  d.add_options()("skeleton.thickness-from",
                  choice_of(o.thickness_from, skeleton::to_string, skeleton::parse_thickness_from),
                  "thickness at skeleton cells: chessboard (2δ), centre (2 × distance from the "
                  "cell centre) or euclidean (medial-ball estimate from the corners)");
  d.add_options()("skeleton.solver-tolerance", value_of(o.solver_tolerance),
                  "the thickness solve stops when one more sweep would change no τ by more than "
                  "this fraction of the largest τ held on the skeleton");
}

}  // namespace octometric::app
