#include "hexmesh/budget.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "hexmesh/overlay_grid.hpp"

namespace octometric::hexmesh {

// grid_cells_from_field's rounding and clamp on the scaled lengths.
std::array<Index, 3> grid_cells_at(const std::array<double, 3>& lengths, double s,
                                   const Options& o) {
  const Index low = Index(std::ceil(2 * o.margin)) + 2;
  std::array<Index, 3> n{};
  for (int a = 0; a < 3; ++a)
    n[size_t(a)] = Index(std::clamp(std::ceil(s * lengths[size_t(a)] * (1 - 1e-12)) + 2 * o.margin,
                                    double(low), double(std::max(low, kMaxGrid))));
  return n;
}

// s₀ from N*, then steps on the grid's expected inside count (each O(1)).
BudgetScale budget_scale(const metric::MetricField& field, const Box3& solid,
                         const metric::PredictedElements& predicted, const Options& o) {
  if (!(o.target_elements > 0 && predicted.count > 0))
    throw InternalError("budget_scale: target " + std::to_string(o.target_elements) +
                        ", predicted " + std::to_string(predicted.count));
  const double target = double(o.target_elements);
  BudgetScale b;
  b.scale = std::cbrt(target / predicted.count);
  if (!o.grid_sized_by_field()) return b;
  const std::array<double, 3> lengths = grid_line_lengths(field, solid, o.grid_quantile);
  const auto cells = [&](double s) {
    const auto n = grid_cells_at(lengths, s, o);
    return double(n[0]) * double(n[1]) * double(n[2]);
  };
  const Box3 box = padded_box(solid, grid_cells_at(lengths, b.scale, o), o.margin);
  b.share = o.max_iterations > 0 ? predicted.count / metric::metric_volume(field, box)
                                 : predicted.volume / box.extent().prod();
  b.estimate = b.share * cells(b.scale);
  for (int step = 0; step < 8 && std::abs(b.estimate / target - 1) > 0.01; ++step) {
    const double s = b.scale * std::cbrt(target / b.estimate);
    const double e = b.share * cells(s);
    if (e == b.estimate) break;  // clamped at the grid's bounds: no step changes it
    b.scale = s;
    b.estimate = e;
  }
  return b;
}

}  // namespace octometric::hexmesh
