#pragma once
// Options of the TetGen stage (`octometric tet`): TetGen's quality bounds, the calibration
// of the sizes handed to TetGen, uniform mode and the element budget. Keys `tet.<name>`
// (dashes for underscores).
#include "core/angles.hpp"
#include "core/types.hpp"

namespace octometric::tetmesh {

/// The size calibration (generate_tet_mesh.hpp): TetGen is asked for circumradius <=
/// kDefaultSizeFactor × size; 0.8 puts the median edge / size near 1 on the test shapes
/// and the shipped cases (measured: doc/benchmarks.md, "Figures moved from headers").
/// √6/4 ≈ 0.61, the regular tet's R / l, would be the value if every tet were regular and
/// stopped exactly at the bound; Delaunay refinement leaves most tets below it.
inline constexpr double kDefaultSizeFactor = 0.8;

struct Options {
  /// Radius-edge ratio bound of the refinement (circumradius / shortest edge; a regular
  /// tet has 0.61): Delaunay refinement terminates in theory for bounds >= 2, in practice
  /// above about 1.1. Tets at the surface may stay above it (TetGen does not insert points
  /// that would encroach on the surface or on a vertex's size ball).
  double radius_edge = 1.5;
  /// TetGen splits a tet whose circumradius exceeds this × the size at its centroid; the
  /// default (kDefaultSizeFactor) makes edge lengths come out at the size.
  double size_factor = kDefaultSizeFactor;
  /// Mesh at the field's smallest size over the solid everywhere instead of following it
  /// (the uniform mesh the adapted one is compared with).
  bool uniform = false;
  /// Coarsen the surface to the wanted sizes first (coarsen_surface.hpp): TetGen keeps
  /// every input vertex, so a surface finer than the field leaves short edges.
  bool coarsen = true;
  /// How far a coarsening collapse may turn a triangle's normal (radians; 25°).
  double coarsen_angle = to_radians(25);
  /// ResourceLimit instead of a mesh with more tets than this (estimated from the field
  /// before TetGen runs, and TetGen's Steiner points are capped accordingly).
  Index max_elements = 20'000'000;

  /// Throws BadOption naming the key (`--tet.<name>`) of an out-of-range value.
  void validate() const;
};

}  // namespace octometric::tetmesh
