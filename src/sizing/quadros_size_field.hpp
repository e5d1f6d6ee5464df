#pragma once
// Quadros's skeleton-based sizing end to end (Quadros et al., IMR 2004, §7–9;
// doc/design.md §6): the source points of the types turned on (source_points.hpp), their
// interpolation on the octree's leaf centres by Eqs. 12–13 (interpolate_sources.hpp), and
// the α-Lipschitz smoothing over the face pairs (lipschitz.hpp). An isotropic size per
// leaf, to be combined with the geometric metric by intersection (the minimum).
// Deterministic: the result does not depend on thread count or on vertex/triangle order
// (beyond the positions of the sources).
#include <array>
#include <vector>

#include "curvature/vertex_curvature.hpp"
#include "octree/build_octree.hpp"
#include "sizing/interpolate_sources.hpp"
#include "sizing/lattice.hpp"
#include "sizing/lipschitz.hpp"
#include "sizing/quadros_options.hpp"
#include "sizing/source_points.hpp"
#include "skeleton/build_skeleton.hpp"
#include "surface/features.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::sizing {

/// What the sources are read from: the octree and skeleton stages' results and the surface
/// stage's prepared mesh with its feature edges and the patch-split mesh with its
/// per-vertex curvature.
struct QuadrosGeometry {
  const octree::Octree& octree;
  const skeleton::Skeleton& skeleton;
  const surface::TriangleMesh& mesh;            ///< prepared surface (the features' vertices)
  const surface::FeatureEdges& features;        ///< of `mesh`
  const surface::TriangleMesh& split;           ///< patch-split mesh
  const curvature::VertexCurvature& curvature;  ///< per vertex of `split`
};

struct QuadrosReport {
  std::array<Index, kSourceTypes> sources{};  ///< per type (0 for a type turned off)
  Index curves = 0;                           ///< feature curves (when curve sources are on)
  SizeBounds bounds;                          ///< d_min, d_max in force
  InterpolationReport interpolation;
  LipschitzReport lipschitz;
  double min_size = 0, max_size = 0;  ///< over the solid leaves, after smoothing
  double lattice_s = 0, sources_s = 0, interpolate_s = 0, lipschitz_s = 0, total_s = 0;
};

/// The smoothing schedule of `options`.
FilterSchedule filter_schedule(const QuadrosOptions& options);

/// Per leaf of `geometry.octree`: the size (solid leaves, in [d_min, d_max], α-Lipschitz on
/// every solid face pair) or +infinity (exterior leaves). `lattice`, make_lattice of the
/// same octree, saves building it (null: built). Validates `options` (BadOption).
std::vector<double> quadros_size_field(const QuadrosGeometry& geometry,
                                       const QuadrosOptions& options, QuadrosReport& report,
                                       const Lattice* lattice = nullptr);

}  // namespace octometric::sizing
