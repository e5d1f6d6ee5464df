#pragma once
// The sharp feature curves and corners of a prepared surface (surface/features.hpp) as
// polylines a body-fitted mesh can capture: a corner is a surface vertex whose number of
// feature edges is not 2; a curve is a maximal chain of feature edges between corners,
// or a closed loop of them without a corner (then its first and last vertex coincide).
#include <vector>

#include "surface/features.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::hexmesh {

struct FeatureCurve {
  std::vector<Vec3> points;  ///< the polyline, ≥ 2 points; closed when first == last
  Index first_corner = -1;   ///< index into FeatureSet::corners, or -1 (a closed loop)
  Index last_corner = -1;
  /// The surface patches on its two sides (surface::segment_patches), lower first; −1
  /// when not known.
  Index patches[2] = {-1, -1};
  bool closed() const { return first_corner < 0; }
  double length() const;
  /// The point of the polyline closest to p (the lowest segment on a tie).
  Vec3 closest_point(const Vec3& p) const;
  /// The point at arc length s along it (clamped to [0, length()]).
  Vec3 point_at(double s) const;
};

struct FeatureSet {
  std::vector<Vec3> corners;
  std::vector<FeatureCurve> curves;
};

/// Deterministic: corners in ascending surface-vertex order, curves in order of their
/// lowest feature edge. With `patches`, each curve's two sides. O(#V + #F + #E).
FeatureSet feature_set(const surface::TriangleMesh& mesh, const surface::FeatureEdges& features,
                       const surface::Patches* patches = nullptr);

}  // namespace octometric::hexmesh
