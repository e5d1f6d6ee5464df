#include <array>
#include <catch2/catch.hpp>
#include <vector>

#include "core/compact_vertices.hpp"
#include "core/error.hpp"

using namespace octometric;

TEST_CASE("compact_vertices keeps the used vertices in ascending order") {
  // Two triangles over vertices 1, 3, 4, 6 of 8.
  const std::vector<std::array<Index, 3>> tri = {{6, 1, 3}, {3, 4, 6}};
  const VertexCompaction c = compact_vertices(
      8, Index(tri.size()), 3, [&](Index t, int k) { return tri[size_t(t)][size_t(k)]; });
  CHECK(c.kept == 4);
  CHECK(c.old2new == std::vector<Index>{-1, 0, -1, 1, 2, -1, 3, -1});
}

TEST_CASE("compact_vertices over a subset of the elements") {
  const std::vector<std::array<Index, 2>> edges = {{0, 1}, {2, 3}, {3, 4}};
  const std::vector<Index> kept = {0, 2};  // the middle edge dropped: vertex 2 unused
  const VertexCompaction c = compact_vertices(5, Index(kept.size()), 2, [&](Index e, int k) {
    return edges[size_t(kept[size_t(e)])][size_t(k)];
  });
  CHECK(c.kept == 4);
  CHECK(c.old2new == std::vector<Index>{0, 1, -1, 2, 3});
}

TEST_CASE("compact_vertices: no elements, and an index out of range") {
  const VertexCompaction none = compact_vertices(3, 0, 4, [](Index, int) { return Index(0); });
  CHECK(none.kept == 0);
  CHECK(none.old2new == std::vector<Index>{-1, -1, -1});
  CHECK_THROWS_AS(compact_vertices(3, 1, 1, [](Index, int) { return Index(3); }), InternalError);
  CHECK_THROWS_AS(compact_vertices(3, 1, 1, [](Index, int) { return Index(-1); }), InternalError);
}
