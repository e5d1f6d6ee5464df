// The hex budget's options and first guess (hexmesh/budget.hpp): target-elements is
// validated with the grid options, implies the field-sized grid, and the cells per axis
// budget_scale counts on are those grid_cells_from_field gives the scaled field.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "hexmesh/budget.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "octree/octant.hpp"
#include "unit_box.hpp"

using namespace octometric;
using namespace octometric::hexmesh;
using metric::Metric;

using octometric::testing::unit_box;

namespace {

// Level 4 over the padded unit cube, sizes varying along x and y, exterior labelled.
metric::MetricField varying_field() {
  const auto frame = octree::Frame::around(unit_box(), 0.05);
  std::vector<octree::Octant> leaves;
  std::vector<Metric> metrics;
  std::vector<metric::Provenance> provenance;
  const int level = 4;
  for (std::uint64_t k = 0; k < (std::uint64_t(1) << (3 * level)); ++k) {
    leaves.push_back(octree::from_morton_key(k << (3 * (octree::kMaxLevel - level)), level));
    const Vec3 c = frame.cell_centre(leaves.back());
    metrics.push_back(Metric::from_sizes(Mat3::Identity(), 0.05 + 0.1 * std::abs(c.x()),
                                         0.04 + 0.05 * std::abs(c.y()), 0.08));
    const bool in = (c.array() >= 0).all() && (c.array() <= 1).all();
    provenance.push_back(in ? metric::Provenance::thickness : metric::Provenance::exterior);
  }
  return metric::MetricField(frame, octree::LinearOctree(std::move(leaves)), std::move(metrics),
                             10.0, std::move(provenance));
}

}  // namespace

TEST_CASE("hexmesh: target-elements — validated, implies the field-sized grid, not a fixed one") {
  Options o;
  CHECK(o.target_elements == 0);
  CHECK(!o.grid_sized_by_field());
  o.target_elements = 1000;
  CHECK_NOTHROW(o.validate());
  CHECK(o.requested());
  CHECK(o.grid_sized_by_field());
  o.grid = 20;  // a fixed grid would not change: refused, naming both keys
  try {
    o.validate();
    FAIL("no error");
  } catch (const BadOption& e) {
    CHECK_THAT(e.what(), Catch::Contains("--hex.target-elements") && Catch::Contains("--hex.grid"));
  }
  o.refine = 1;  // a fixed starting grid, refined: the target acts through the refinement
  CHECK_NOTHROW(o.validate());
  CHECK(!o.grid_sized_by_field());
  Options negative;
  negative.target_elements = -3;
  CHECK_THROWS_WITH(negative.validate(), Catch::Contains("--hex.target-elements = -3"));
}

TEST_CASE("hexmesh: budget — the grid counted on is the scaled field's, the estimate near target") {
  const metric::MetricField field = varying_field();
  Options o;
  o.target_elements = 20000;
  const auto lengths = grid_line_lengths(field, unit_box(), o.grid_quantile);
  for (const double s : {0.5, 1.0, 1.7, 3.1})
    CHECK(grid_cells_at(lengths, s, o) == grid_cells_from_field(field.scaled_lengths(s), unit_box(),
                                                                o.grid_quantile, o.margin,
                                                                kMaxGrid));
  metric::PredictedElements predicted;
  predicted.count = 1.0 / (0.1 * 0.065 * 0.08);  // about: N* of the unit cube
  predicted.volume = 1;
  const BudgetScale b = budget_scale(field, unit_box(), predicted, o);
  CHECK(b.share > 0);
  CHECK(b.share < 1);
  CHECK(b.estimate == Approx(double(o.target_elements)).epsilon(0.05));
  const auto n = grid_cells_at(lengths, b.scale, o);
  CHECK(b.estimate == Approx(b.share * double(n[0] * n[1] * n[2])));
  // Without the field-sized grid (refining): (target / N*)^(1/3) alone.
  o.refine = 1;
  const BudgetScale r = budget_scale(field, unit_box(), predicted, o);
  CHECK(r.scale == Approx(std::cbrt(20000 / predicted.count)));
  CHECK(r.estimate == 0);
}
