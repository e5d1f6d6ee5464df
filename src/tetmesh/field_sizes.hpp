#pragma once
// What the field asks of a tet mesh of the solid, read off its octree leaves before any
// meshing: the smallest size over the solid (the uniform mesh's size) and the number of
// tets to expect (the element budget's check).
#include "metric/field.hpp"

namespace octometric::tetmesh {

struct FieldSizes {
  Index leaves = 0;     ///< leaves over `region` that are not exterior cells
  double min_size = 0;  ///< smallest h_min of their (cell) metrics
  /// Σ leaf volume / (h³ / 6√2) over them, h = their h_min (min_size when uniform): the
  /// count of regular tets of those edges. Boundary leaves count whole (an overestimate
  /// by their share of the volume) while a Delaunay mesh has more tets than regular ones
  /// would (an underestimate).
  double estimated_elements = 0;
};

/// Over the leaves of `field` that overlap `region` (the solid's bounding box) and are not
/// exterior cells (metric I / h_inf², the field's value outside the solid). BadInput when
/// there is none. O(#leaves).
FieldSizes field_sizes(const metric::MetricField& field, const Box3& region, bool uniform);

}  // namespace octometric::tetmesh
