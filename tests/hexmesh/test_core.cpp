// The core of the body-fitted mesh: the non-manifold places of a hex set on a grid are
// found (two hexes across an edge, two at a vertex, a pinched outside), repaired by the
// cheaper of adding and removing, and the repaired set of any random start is manifold.
#include <catch2/catch.hpp>
#include <random>

#include "hexmesh/core.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "shapes/shapes.hpp"
#include "spatial/triangle_bvh.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

namespace {

HexMesh grid(Index n) {
  return overlay_grid(Box3{Vec3::Zero(), Vec3::Constant(double(n))}, n);
}

// The hex of cell (i, j, k) of an n³ grid (overlay_grid numbers cells x fastest).
Index cell(Index n, Index i, Index j, Index k) {
  return (k * n + j) * n + i;
}

std::vector<std::uint8_t> set_of(const HexMesh& mesh, std::initializer_list<Index> hexes) {
  std::vector<std::uint8_t> in(size_t(mesh.hexes()), 0);
  for (Index h : hexes) in[size_t(h)] = 1;
  return in;
}

Index count(const std::vector<std::uint8_t>& in) {
  return Index(std::count(in.begin(), in.end(), std::uint8_t(1)));
}

}  // namespace

TEST_CASE("core: a ball-like block is manifold and the repair leaves it alone") {
  const HexMesh mesh = grid(6);
  std::vector<std::uint8_t> in(size_t(mesh.hexes()), 0);
  for (Index k = 1; k < 5; ++k)
    for (Index j = 1; j < 5; ++j)
      for (Index i = 1; i < 5; ++i) in[size_t(cell(6, i, j, k))] = 1;
  in[size_t(cell(6, 2, 2, 0))] = 1;  // a bump on one face: still manifold
  CHECK(nonmanifold_core_vertices(mesh, in).empty());
  const auto before = in;
  const CoreReport r = repair_core(mesh, in);
  CHECK(in == before);
  CHECK(r.added + r.removed == 0);
  CHECK(r.rounds == 1);
}

TEST_CASE("core: two hexes across an edge are repaired by adding the two that close it") {
  const HexMesh mesh = grid(4);
  auto in = set_of(mesh, {cell(4, 1, 1, 1), cell(4, 2, 2, 1)});
  // The shared edge's two ends are the defects.
  CHECK(nonmanifold_core_vertices(mesh, in).size() == 2);
  const CoreReport r = repair_core(mesh, in);
  // Adding (2 hexes) and removing (2) change the volume alike: adding wins the tie.
  CHECK(r.edge_defects == 1);
  CHECK(r.added == 2);
  CHECK(r.removed == 0);
  CHECK(count(in) == 4);
  CHECK(in[size_t(cell(4, 2, 1, 1))] == 1);
  CHECK(in[size_t(cell(4, 1, 2, 1))] == 1);
  CHECK(nonmanifold_core_vertices(mesh, in).empty());
}

TEST_CASE("core: a block touching another only at a vertex loses the smaller side") {
  const HexMesh mesh = grid(5);
  std::vector<std::uint8_t> in(size_t(mesh.hexes()), 0);
  for (Index k = 0; k < 2; ++k)
    for (Index j = 0; j < 2; ++j)
      for (Index i = 0; i < 2; ++i) in[size_t(cell(5, i, j, k))] = 1;  // a 2³ block
  in[size_t(cell(5, 2, 2, 2))] = 1;  // one hex at the block's corner vertex (2, 2, 2)
  CHECK(nonmanifold_core_vertices(mesh, in) ==
        std::vector<Index>{(2 * 6 + 2) * 6 + 2});  // vertex ids: x fastest on 6³ points
  const CoreReport r = repair_core(mesh, in);
  // Around the vertex: 2 core hexes, 6 others; removing 2 changes the volume less.
  CHECK(r.vertex_defects == 1);
  CHECK(r.removed == 2);
  CHECK(r.added == 0);
  CHECK(count(in) == 7);
  CHECK(nonmanifold_core_vertices(mesh, in).empty());
}

TEST_CASE("core: a pinched outside (two outside hexes meeting at a vertex) is a defect") {
  const HexMesh mesh = grid(4);
  std::vector<std::uint8_t> in(size_t(mesh.hexes()), 1);
  // Around the inner vertex (2, 2, 2): everything in but the cells (1,1,1) and (2,2,2).
  in[size_t(cell(4, 1, 1, 1))] = 0;
  in[size_t(cell(4, 2, 2, 2))] = 0;
  CHECK(nonmanifold_core_vertices(mesh, in) == std::vector<Index>{(2 * 5 + 2) * 5 + 2});
  const CoreReport r = repair_core(mesh, in);
  CHECK(r.added == 2);  // 2 outside hexes against 6 inside: filled
  CHECK(count(in) == 64);
}

TEST_CASE("core: the repair of random sets ends manifold, deterministically") {
  const HexMesh mesh = grid(8);
  for (unsigned seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution coin(0.45);
    std::vector<std::uint8_t> in(size_t(mesh.hexes()));
    for (auto& f : in) f = coin(rng) ? 1 : 0;
    auto again = in;
    const CoreReport r = repair_core(mesh, in);
    CHECK(nonmanifold_core_vertices(mesh, in).empty());
    CHECK(r.hexes == count(in));
    CHECK(r.given + r.added - r.removed == r.hexes);
    repair_core(mesh, again);
    CHECK(again == in);
  }
}

TEST_CASE("core: with adding only from the start the set only grows") {
  const HexMesh mesh = grid(8);
  std::mt19937 rng(7);
  std::bernoulli_distribution coin(0.3);
  std::vector<std::uint8_t> in(size_t(mesh.hexes()));
  for (auto& f : in) f = coin(rng) ? 1 : 0;
  const auto before = in;
  const CoreReport r = repair_core(mesh, in, 0);
  CHECK(r.add_only);
  CHECK(r.removed == 0);
  for (size_t h = 0; h < in.size(); ++h)
    if (before[h]) CHECK(in[h] == 1);
  CHECK(nonmanifold_core_vertices(mesh, in).empty());
}

TEST_CASE("core: a notch one hex deep is filled, a gap of the solid between two hexes is not") {
  const HexMesh mesh = grid(6);
  SECTION("a notch in a block inside a box") {
    const auto surface = shapes::box(Vec3::Constant(0.5), Vec3::Constant(5.5), 2);
    const spatial::TriangleBVH box(surface);  // keeps a reference to the mesh
    std::vector<std::uint8_t> in(size_t(mesh.hexes()), 0);
    for (Index k = 1; k < 5; ++k)
      for (Index j = 1; j < 5; ++j)
        for (Index i = 1; i < 5; ++i) in[size_t(cell(6, i, j, k))] = 1;
    in[size_t(cell(6, 1, 2, 2))] = 0;  // core on both sides in y and in z
    CHECK(fill_notches(mesh, box, in) == 1);
    CHECK(in[size_t(cell(6, 1, 2, 2))] == 1);
    CHECK(count(in) == 64);
    CHECK(fill_notches(mesh, box, in) == 0);
  }
  SECTION("two plates across a gap: the gap's layer stays outside") {
    // Lower plate z in [0.5, 2.9], upper [3.1, 5.5]; the layer k = 3 (z in [3, 4]) stands
    // for the gap's hexes: between core hexes below and above, but the segment joining
    // those crosses the surface twice.
    const auto plates =
        shapes::concatenate(shapes::box(Vec3(0.5, 0.5, 0.5), Vec3(5.5, 5.5, 2.9), 2),
                            shapes::box(Vec3(0.5, 0.5, 3.1), Vec3(5.5, 5.5, 5.5), 2));
    const spatial::TriangleBVH surface(plates);
    std::vector<std::uint8_t> in(size_t(mesh.hexes()), 0);
    for (Index k : {1, 2, 4})
      for (Index j = 1; j < 5; ++j)
        for (Index i = 1; i < 5; ++i) in[size_t(cell(6, i, j, k))] = 1;
    const auto before = in;
    CHECK(fill_notches(mesh, surface, in) == 0);
    CHECK(in == before);
  }
}
