// The evened springs of the Picard relocation (hexmesh/spring_blend.hpp): α = 0 leaves
// every stiffness as it is, α = 1 gives the geometric mean, α in between the weighted
// geometric mean; raise_blend raises cut vertices, grows a fully evened cut vertex's
// neighbours, and spreads α with a drop of 1/4 per ring.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "hexmesh/build_edges.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/spring_blend.hpp"
#include "unit_box.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

namespace {

// A path 0 − 1 − 2 − … − (n − 1) as edges and adjacency.
struct Path {
  Edges edges;
  Adjacency adj;
};
Path path(Index n) {
  Path p;
  p.edges.resize(n - 1, 2);
  for (Index e = 0; e + 1 < n; ++e) p.edges.row(e) << e, e + 1;
  p.adj = vertex_adjacency(p.edges, n);
  return p;
}

}  // namespace

TEST_CASE("spring_blend: blended stiffness is the weighted geometric mean") {
  const Path p = path(4);
  const std::vector<double> k = {1.0, 4.0, 16.0};  // geometric mean 4
  SECTION("α = 0 everywhere changes nothing") {
    CHECK(blended_stiffness(p.edges, k, std::vector<double>(4, 0.0)) == k);
  }
  SECTION("α = 1 everywhere gives the geometric mean on every edge") {
    for (const double ke : blended_stiffness(p.edges, k, std::vector<double>(4, 1.0)))
      CHECK(ke == Approx(4.0).epsilon(1e-14));
  }
  SECTION("each edge takes the larger α of its ends") {
    const std::vector<double> out = blended_stiffness(p.edges, k, {0.5, 0.0, 0.0, 0.0});
    CHECK(out[0] == Approx(2.0).epsilon(1e-14));  // 1^(1/2) 4^(1/2)
    CHECK(out[1] == 4.0);
    CHECK(out[2] == 16.0);
  }
  SECTION("a zero stiffness (a degenerate edge) stays zero and is left out of the mean") {
    const std::vector<double> out =
        blended_stiffness(p.edges, {0.0, 4.0, 16.0}, std::vector<double>(4, 1.0));
    CHECK(out[0] == 0.0);
    CHECK(out[1] == Approx(8.0).epsilon(1e-14));
  }
}

TEST_CASE("spring_blend: raise_blend raises, grows and spreads α") {
  const Path p = path(7);
  std::vector<std::uint8_t> cut(7, 0);
  std::vector<double> alpha(7, 0.0);
  cut[3] = 1;
  SECTION("one cut: the vertex by 1/8, nobody else") {
    raise_blend(p.adj, cut, alpha);
    CHECK(alpha == std::vector<double>{0, 0, 0, kBlendStep, 0, 0, 0});
  }
  SECTION("cut until fully evened, then the neighbours grow, and α falls off by 1/4 a ring") {
    for (int i = 0; i < 8; ++i) raise_blend(p.adj, cut, alpha);
    CHECK(alpha[3] == 1.0);
    CHECK(alpha[2] == 0.75);
    CHECK(alpha[1] == 0.375);        // the spread moves one ring per call: 3/4 one call earlier
    CHECK(alpha[0] == 0.0);          // 1/4 two calls earlier
    raise_blend(p.adj, cut, alpha);  // 3 is at 1 and still cut: 2 and 4 rise by 1/8
    CHECK(alpha[2] == 0.875);
    CHECK(alpha[4] == 0.875);
    CHECK(alpha[3] == 1.0);
  }
  SECTION("no cut: α never falls") {
    alpha = {0, 0, 0.5, 1, 0.5, 0, 0};
    raise_blend(p.adj, std::vector<std::uint8_t>(7, 0), alpha);
    CHECK(alpha == std::vector<double>{0, 0.25, 0.75, 1, 0.75, 0.25, 0});
  }
}

TEST_CASE("spring_blend: on a grid, the same α with 1 and 2 threads") {
  const HexMesh mesh = overlay_grid(octometric::testing::unit_box(), 6);
  const Edges edges = build_edges(mesh);
  const Adjacency adj = vertex_adjacency(edges, mesh.vertices());
  std::vector<std::uint8_t> cut(size_t(mesh.vertices()), 0);
  for (size_t v = 0; v < cut.size(); v += 37) cut[v] = 1;
  std::vector<double> a1(cut.size(), 0.0), a2 = a1;
  omp_set_num_threads(1);
  for (int i = 0; i < 12; ++i) raise_blend(adj, cut, a1);
  omp_set_num_threads(2);
  for (int i = 0; i < 12; ++i) raise_blend(adj, cut, a2);
  CHECK(a1 == a2);
}
