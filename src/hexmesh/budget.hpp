#pragma once
// The first guess of the field's scale for a hex budget (hex.target-elements; doc/hexmesh.md,
// "Predicted hex count and a budget"); the driver then corrects it by the inside counts
// the hex stage gives (pipeline/driver.cpp).
#include <array>

#include "core/types.hpp"
#include "hexmesh/options.hpp"
#include "metric/field.hpp"
#include "metric/predicted_elements.hpp"

namespace octometric::hexmesh {

struct BudgetScale {
  double scale = 1;     ///< s of M ← s² M (metric lengths × s)
  double share = 0;     ///< of the grid's cells expected inside (0: not sized by the field)
  double estimate = 0;  ///< inside hexes expected of the grid at `scale` (0: none)
};

/// Cells per axis of the field-sized grid (grid_cells_from_field) when the lines'
/// quantile metric lengths are `lengths` × s.
std::array<Index, 3> grid_cells_at(const std::array<double, 3>& lengths, double s,
                                   const Options& o);

/// s for about o.target_elements hexes inside: s₀ = (target / N*)^(1/3) makes the field
/// predict the target (N* scales by s³). When the grid is sized by the field
/// (o.grid_sized_by_field()), the grid's cells are counted instead: of the grid over the
/// padded box, the share expected inside is the solid's share of the box's metric volume
/// N* / ∫_box sqrt(det M) (relocation equidistributes the metric lengths, so cells tend
/// to equal metric volume; the share does not change with s), or its share of the
/// box's volume without relocation (max_iterations = 0); s is then stepped by
/// (target / estimate)^(1/3) until the estimate is within 1 % (at most 8 steps; the cells
/// per axis are whole numbers). Needs o.target_elements > 0 and predicted.count > 0
/// (InternalError otherwise).
BudgetScale budget_scale(const metric::MetricField& field, const Box3& solid,
                         const metric::PredictedElements& predicted, const Options& o);

}  // namespace octometric::hexmesh
