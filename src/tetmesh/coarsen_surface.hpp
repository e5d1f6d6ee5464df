#pragma once
// Coarsening of a closed surface to wanted edge lengths before TetGen: TetGen keeps every
// input vertex and only ever adds points, so a surface triangulated finer than the field
// (STL files usually are) would leave every edge near the boundary short. Greedy
// half-edge collapses (a vertex merged into a neighbour: the vertices stay a subset of
// the input's, the surface inscribed in it), shortest edges relative to their target
// first, as in the collapse step of isotropic remeshing (Botsch & Kobbelt, "A remeshing
// approach to multiresolution modeling", SGP 2004: collapse below 4/5 of the target
// unless an edge above 4/3 would appear).
#include <vector>

#include "core/angles.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::tetmesh {

struct CoarsenOptions {
  double collapse_below = 0.8;       ///< collapse an edge shorter than this × its target
  double longest_after = 4.0 / 3.0;  ///< ... unless an edge longer than this × target appears
  /// ... or a triangle's normal turns by more than this (radians): bounds how far the
  /// coarse surface departs from the input.
  double max_normal_turn = to_radians(25);
  /// Vertices on an edge whose dihedral angle (between normals, radians) exceeds this
  /// stay: sharp features and corners are kept.
  double feature_angle = to_radians(40);
  /// ... or a triangle with a smallest angle (radians) below this appears (unless it was
  /// already below it before the collapse).
  double min_angle = to_radians(15);
};

struct CoarsenReport {
  Index collapses = 0;
  Index passes = 0;
  Index locked_vertices = 0;  ///< on sharp features
};

/// `mesh`: closed, manifold, oriented; `target` the wanted edge length at each vertex
/// (#V, > 0; an edge's target is the mean of its ends'). The coarsened mesh stays closed,
/// manifold and oriented, with the same genus. O(#F log #F) per pass, a few passes.
surface::TriangleMesh coarsen_surface(const surface::TriangleMesh& mesh,
                                      const std::vector<double>& target,
                                      const CoarsenOptions& options = {},
                                      CoarsenReport* report = nullptr);

}  // namespace octometric::tetmesh
