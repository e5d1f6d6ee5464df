// generate_tet_mesh on solids built in code with sizes given as functions: valid tets that fill the
// solid exactly, edge lengths at the wanted sizes (the calibration of options.size_factor),
// TetGen's quality bounds, and its failures mapped to octometric's errors.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "shapes/shapes.hpp"
#include "tetmesh/generate_tet_mesh.hpp"
#include "tetmesh/mesh_stats.hpp"

using namespace octometric;

namespace {

// Volume enclosed by a closed, outward-oriented triangle mesh (divergence theorem).
double enclosed_volume(const surface::TriangleMesh& m) {
  double v = 0;
  for (Index f = 0; f < m.num_triangles(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

struct Meshed {
  tetmesh::TetMesh mesh;
  tetmesh::TetStats stats;
  tetmesh::TetgenReport report;
};

Meshed mesh_and_measure(const surface::TriangleMesh& solid, const tetmesh::SizeFunction& size,
                        const tetmesh::Options& options = {}) {
  Meshed m;
  m.mesh = tetmesh::generate_tet_mesh(solid, size, options, &m.report);
  const Edges E = tetmesh::unique_edges(m.mesh.T);
  std::vector<double> target(size_t(E.rows()));
  for (Index e = 0; e < E.rows(); ++e)
    target[size_t(e)] = size(0.5 * (m.mesh.V.row(E(e, 0)) + m.mesh.V.row(E(e, 1))).transpose());
  m.stats = tetmesh::tet_stats(m.mesh, E, target);
  return m;
}

void print(const char* what, const Meshed& m) {
  const auto& s = m.stats;
  WARN(what << ": " << s.tets << " tets, " << s.nodes << " nodes; edge ratio median "
            << s.edge_ratio.median << " p10 " << s.edge_ratio.p10 << " p90 " << s.edge_ratio.p90
            << ", in [0.5,2] " << s.ratio_within_half_double << "; min dihedral "
            << s.min_dihedral_deg.min << " deg, radius-edge max " << s.radius_edge.max
            << ", mean ratio min " << s.mean_ratio.min << " mean " << s.mean_ratio.mean << "; "
            << m.report.seconds << " s");
}

}  // namespace

TEST_CASE("generate_tet_mesh: a box at a constant size") {
  const auto solid = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 4);
  const double h = 0.1;
  const auto size = [h](const Vec3&) { return h; };
  const Meshed m = mesh_and_measure(solid, size);
  print("box h = 0.1", m);
  const auto& s = m.stats;
  CHECK(s.non_positive == 0);
  for (Index t = 0; t < m.mesh.T.rows(); ++t) {
    const auto q = tetmesh::tet_quality(m.mesh.V.row(m.mesh.T(t, 0)), m.mesh.V.row(m.mesh.T(t, 1)),
                                        m.mesh.V.row(m.mesh.T(t, 2)), m.mesh.V.row(m.mesh.T(t, 3)));
    REQUIRE(q.volume > 0);
  }
  CHECK(s.volume == Approx(1.0).epsilon(1e-9));
  CHECK(s.edge_ratio.median >= 0.8);
  CHECK(s.edge_ratio.median <= 1.25);
  CHECK(s.ratio_within_half_double >= 0.9);
  // Every node inside the box or on it.
  CHECK(m.mesh.V.minCoeff() >= -1e-12);
  CHECK(m.mesh.V.maxCoeff() <= 1 + 1e-12);
  CHECK(s.mean_ratio.min > 0);
  CHECK(s.mean_ratio.mean > 0.6);
}

TEST_CASE("generate_tet_mesh: a sphere, the volume of the polyhedron") {
  const auto solid = shapes::icosphere(1.0, 3);
  const double h = 0.15;
  const auto size = [h](const Vec3&) { return h; };
  const Meshed m = mesh_and_measure(solid, size);
  print("sphere h = 0.15", m);
  CHECK(m.stats.non_positive == 0);
  CHECK(m.stats.volume == Approx(enclosed_volume(solid)).epsilon(1e-9));
  CHECK(m.stats.edge_ratio.median >= 0.8);
  CHECK(m.stats.edge_ratio.median <= 1.25);
  CHECK(m.stats.ratio_within_half_double >= 0.9);
}

TEST_CASE("generate_tet_mesh: sizes graded along x") {
  const auto solid = shapes::box(Vec3(0, 0, 0), Vec3(2, 1, 1), 4);
  const auto size = [](const Vec3& p) { return 0.05 + 0.1 * p.x(); };
  const Meshed m = mesh_and_measure(solid, size);
  print("box graded 0.05 + 0.1 x", m);
  CHECK(m.stats.non_positive == 0);
  CHECK(m.stats.volume == Approx(2.0).epsilon(1e-9));
  CHECK(m.stats.edge_ratio.median >= 0.8);
  CHECK(m.stats.edge_ratio.median <= 1.25);
  CHECK(m.stats.ratio_within_half_double >= 0.9);
}

TEST_CASE("generate_tet_mesh: the point cap and bad options become octometric errors") {
  tetmesh::Options o;
  const auto size = [](const Vec3&) { return 0.05; };
  SECTION("the point cap") {
    o.max_elements = 4000;  // a cap of 1000 points; the box at 0.05 needs about 8000 nodes
    CHECK_THROWS_AS(tetmesh::generate_tet_mesh(shapes::box(Vec3::Zero(), Vec3::Ones(), 2), size, o),
                    ResourceLimit);
  }
  SECTION("a bad option") {
    o.radius_edge = 0.5;
    CHECK_THROWS_AS(tetmesh::generate_tet_mesh(shapes::box(Vec3::Zero(), Vec3::Ones(), 2), size, o),
                    BadOption);
  }
}
