// coarsen_surface: a fine closed surface coarsened to a target length stays closed,
// manifold and of the same genus, keeps its vertices on the input, keeps sharp corners,
// and its edges come near the target.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "shapes/shapes.hpp"
#include "tetmesh/coarsen_surface.hpp"

using namespace octometric;

namespace {

struct EdgeFigures {
  bool closed_manifold = true;  ///< every edge in exactly two triangles, opposite ways
  Index vertices = 0, edges = 0, faces = 0;
  double median = 0;
};

EdgeFigures edge_figures(const surface::TriangleMesh& m) {
  std::map<std::pair<Index, Index>, int> directed;
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) ++directed[{m.F(f, c), m.F(f, (c + 1) % 3)}];
  EdgeFigures e;
  std::vector<double> len;
  for (const auto& [k, n] : directed) {
    const auto back = directed.find({k.second, k.first});
    if (n != 1 || back == directed.end() || back->second != 1) e.closed_manifold = false;
    if (k.first < k.second) len.push_back((m.V.row(k.first) - m.V.row(k.second)).norm());
  }
  std::sort(len.begin(), len.end());
  e.edges = Index(len.size());
  e.faces = m.num_triangles();
  e.vertices = m.num_vertices();
  e.median = len.empty() ? 0 : len[len.size() / 2];
  return e;
}

}  // namespace

TEST_CASE("coarsen_surface: a fine torus to a constant length") {
  const auto torus = shapes::torus(3.0, 1.0, 120, 48);  // edges about 0.13–0.2
  const double h = 0.5;
  tetmesh::CoarsenReport report;
  const auto coarse =
      tetmesh::coarsen_surface(torus, std::vector<double>(size_t(torus.V.rows()), h), {}, &report);
  const EdgeFigures e = edge_figures(coarse);
  CHECK(report.collapses > 0);
  CHECK(report.locked_vertices == 0);
  CHECK(e.closed_manifold);
  CHECK(e.vertices - e.edges + e.faces == 0);  // genus 1
  CHECK(coarse.num_triangles() < torus.num_triangles() / 4);
  CHECK(e.median > 0.8 * h);
  CHECK(e.median < 1.25 * h);
  // Every vertex is an input vertex: on the torus.
  for (Index v = 0; v < coarse.num_vertices(); ++v) {
    const Vec3 p = coarse.V.row(v);
    const double rho = std::hypot(p.x(), p.y());
    CHECK(std::hypot(rho - 3.0, p.z()) == Approx(1.0).epsilon(1e-9));
  }
}

TEST_CASE("coarsen_surface: a box keeps its corners and edges, coarsens its faces") {
  const auto box = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 20);
  tetmesh::CoarsenReport report;
  const auto coarse =
      tetmesh::coarsen_surface(box, std::vector<double>(size_t(box.V.rows()), 0.25), {}, &report);
  const EdgeFigures e = edge_figures(coarse);
  CHECK(e.closed_manifold);
  CHECK(e.vertices - e.edges + e.faces == 2);    // genus 0
  CHECK(report.locked_vertices == 12 * 19 + 8);  // the 12 box edges' vertices
  CHECK(coarse.num_triangles() < box.num_triangles() / 4);
  // The sharp edges stay: every corner and every box-edge vertex is kept.
  Index on_edges = 0;
  for (Index v = 0; v < coarse.num_vertices(); ++v) {
    int at_bound = 0;
    for (int a = 0; a < 3; ++a) at_bound += coarse.V(v, a) == 0 || coarse.V(v, a) == 1;
    on_edges += at_bound >= 2;
  }
  CHECK(on_edges == 12 * 19 + 8);
  // Volume unchanged (flat faces stay flat).
  double volume = 0;
  for (Index f = 0; f < coarse.num_triangles(); ++f)
    volume +=
        Vec3(coarse.V.row(coarse.F(f, 0)))
            .dot(Vec3(coarse.V.row(coarse.F(f, 1))).cross(Vec3(coarse.V.row(coarse.F(f, 2))))) /
        6;
  CHECK(volume == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("coarsen_surface: nothing to do when the surface is coarser than the target") {
  const auto sphere = shapes::icosphere(1.0, 2);
  tetmesh::CoarsenReport report;
  const auto same = tetmesh::coarsen_surface(
      sphere, std::vector<double>(size_t(sphere.V.rows()), 0.01), {}, &report);
  CHECK(report.collapses == 0);
  CHECK(same.V == sphere.V);
  CHECK(same.F == sphere.F);
}
