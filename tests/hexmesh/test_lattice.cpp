// The overlay grid as a lattice (hexmesh/lattice.hpp): recognised only with the grid's
// exact topology, the levels of the nested start, trilinear resampling (exact on linear
// functions and at shared lattice points), and box vertices snapped onto their faces.
#include <catch2/catch.hpp>

#include "hexmesh/dice.hpp"
#include "hexmesh/lattice.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "unit_box.hpp"

using namespace octometric;
using namespace octometric::hexmesh;
using octometric::testing::unit_box;

namespace {

std::vector<Vec3> positions(const HexMesh& m) {
  std::vector<Vec3> x(size_t(m.vertices()));
  for (Index v = 0; v < m.vertices(); ++v) x[size_t(v)] = m.V.row(v).transpose();
  return x;
}

double largest_gap(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double gap = 0;
  for (size_t i = 0; i < a.size(); ++i) gap = std::max(gap, (a[i] - b[i]).norm());
  return gap;
}

}  // namespace

TEST_CASE("hexmesh: lattice_cells recognises the overlay grid and nothing else") {
  const HexMesh grid = overlay_grid(unit_box(), 4, 3, 5);
  CHECK(lattice_cells(grid) == Cells{4, 3, 5});
  CHECK(lattice_cells(overlay_grid(unit_box(), 1)) == Cells{1, 1, 1});
  HexMesh diced = grid;
  dice(diced);
  CHECK_FALSE(lattice_cells(diced).has_value());
  HexMesh swapped = grid;  // same counts, one hex's corners out of the lattice's order
  std::swap(swapped.H(3, 0), swapped.H(3, 1));
  CHECK_FALSE(lattice_cells(swapped).has_value());
  HexMesh unmarked = grid;  // a vertex off its box face
  unmarked.on_box[0] = 0;
  CHECK_FALSE(lattice_cells(unmarked).has_value());
}

TEST_CASE("hexmesh: lattice_levels halves the cells per axis down to the minimum") {
  using Levels = std::vector<Cells>;
  CHECK(lattice_levels({100, 100, 100}, 0, 8) ==
        Levels{{13, 13, 13}, {25, 25, 25}, {50, 50, 50}, {100, 100, 100}});
  CHECK(lattice_levels({50, 35, 63}, 0, 8) == Levels{{13, 9, 16}, {25, 18, 32}, {50, 35, 63}});
  CHECK(lattice_levels({100, 100, 100}, 2, 8) == Levels{{50, 50, 50}, {100, 100, 100}});
  CHECK(lattice_levels({100, 100, 100}, 1, 8) == Levels{{100, 100, 100}});
  CHECK(lattice_levels({14, 40, 40}, 0, 8) == Levels{{14, 40, 40}});  // 7 < 8 cells
  CHECK(lattice_levels({15, 40, 40}, 0, 8) == Levels{{8, 20, 20}, {15, 40, 40}});
}

TEST_CASE("hexmesh: resample_lattice is trilinear") {
  const Box3 box{Vec3(-1, 0, 2), Vec3(3, 1, 2.5)};
  const Cells fine{12, 7, 9}, coarse{6, 4, 5};
  const HexMesh f = overlay_grid(box, fine[0], fine[1], fine[2]);
  const HexMesh c = overlay_grid(box, coarse[0], coarse[1], coarse[2]);
  // The grid's positions are linear in the index: resampled, those of the other grid.
  CHECK(largest_gap(resample_lattice(positions(f), fine, coarse), positions(c)) < 1e-12);
  CHECK(largest_gap(resample_lattice(positions(c), coarse, fine), positions(f)) < 1e-12);
  // Nested lattices (12 = 2 × 6 along x, ...) share points: values there are kept exactly.
  const Cells nested{6, 7, 3};
  const Cells twice{12, 14, 6};
  std::vector<double> values(size_t(7 * 8 * 4));
  for (size_t i = 0; i < values.size(); ++i) values[i] = std::sin(double(i) * 0.7);
  const auto there = resample_lattice(values, nested, twice);
  CHECK(resample_lattice(there, twice, nested) == values);
  // A value between two lattice points is their mean.
  CHECK(there[1] == Approx(0.5 * (values[0] + values[1])));
  // Box vertices end exactly on their faces after a snap.
  std::vector<Vec3> x = resample_lattice(positions(f), fine, coarse);
  x[0] += Vec3(1e-15, -1e-15, 1e-15);
  snap_to_box(c, x);
  CHECK(x[0] == box.min);
  CHECK(x.back() == box.max);
}
