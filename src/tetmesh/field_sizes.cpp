#include "tetmesh/field_sizes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.hpp"

namespace octometric::tetmesh {

FieldSizes field_sizes(const metric::MetricField& field, const Box3& region, bool uniform) {
  const octree::LinearOctree& tree = field.tree();
  const octree::Frame& frame = field.frame();
  const metric::Metric outside = metric::Metric::identity_scaled(field.h_inf());
  FieldSizes f;
  f.min_size = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> kept;  // volume, h_min
  for (Index i = 0; i < tree.size(); ++i) {
    const Box3 cell = frame.cell_box(tree.leaf(i));
    if ((cell.min.array() > region.max.array()).any() ||
        (cell.max.array() < region.min.array()).any())
      continue;
    const metric::Metric& m = field.metrics()[size_t(i)];
    if (std::equal(m.m.begin(), m.m.end(), outside.m.begin())) continue;
    const double h = m.h_min();
    const double edge = frame.cell_size(tree.leaf(i).level);
    kept.emplace_back(edge * edge * edge, h);
    f.min_size = std::min(f.min_size, h);
  }
  if (kept.empty())
    throw BadInput("the field has no interior or boundary cell over the solid's bounding box");
  f.leaves = Index(kept.size());
  for (const auto& [volume, h] : kept) {
    const double l = uniform ? f.min_size : h;
    f.estimated_elements += volume * 6 * std::sqrt(2.0) / (l * l * l);
  }
  return f;
}

}  // namespace octometric::tetmesh
